uint16 x
uint16 y
time ts
bool polarity
