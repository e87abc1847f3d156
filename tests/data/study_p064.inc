# packing 0.64 of the fake study deck (study_fake.in)
variable phi equal 0.64
