# packing 0.064 of the fake study deck
variable phi equal 0.064
