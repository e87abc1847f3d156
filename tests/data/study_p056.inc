# packing 0.56 of the fake study deck (study_fake.in)
variable phi equal 0.56
