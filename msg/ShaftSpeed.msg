# Rotational speed of the shaft that carries the monitored bearing's inner race.
#
# header.stamp is the time the speed was measured; header.frame_id names the shaft.
std_msgs/Header header

# Shaft speed [rev/min]; >= 0 (a stopped shaft is 0).
float64 rpm
