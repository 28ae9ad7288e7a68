# One tracked line at a check tick: the columns of pltrack's tracks CSV.
uint8 INITIALIZING=0
uint8 HIBERNATED=1
uint8 ACTIVE=2
int64 id        # stable track ID
uint8 state     # INITIALIZING, HIBERNATED or ACTIVE
float64 x       # midpoint, px
float64 y
float64 theta   # direction from the image x axis, rad, (-pi/2, pi/2]
float64 length  # px
float64 vx      # px/s (0 while HIBERNATED)
float64 vy
uint64 events   # the line's events
