# packing 0.074 of the fake study deck
variable phi equal 0.074
