# packing 0.74 of the fake study deck (study_fake.in)
variable phi equal 0.74
