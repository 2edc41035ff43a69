# Tachometer (once-per-turn or N-per-turn) pulses of one shaft over a stretch of time.
#
# header.stamp is the time the pulse times are counted from (the start of the stretch);
# header.frame_id names the shaft. A receiver turns pulse intervals into speed:
# speed [rev/s] = 1 / (pulses_per_revolution x interval).
std_msgs/Header header

# Pulses per shaft revolution; >= 1.
uint32 pulses_per_revolution

# Pulse times after header.stamp [s], increasing; empty when no pulse fell in the stretch.
float64[] pulse_times_s
