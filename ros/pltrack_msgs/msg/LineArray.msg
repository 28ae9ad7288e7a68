# The lines with an ID at one check tick of pltrack (every 20 ms of event
# time); header.stamp is the tick's time, in the events' clock.
Header header
Line[] lines
