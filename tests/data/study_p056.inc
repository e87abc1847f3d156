# packing 0.056 of the fake study deck
variable phi equal 0.056
