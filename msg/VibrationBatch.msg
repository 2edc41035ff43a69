# A contiguous batch of vibration samples from one accelerometer channel.
#
# header.stamp is the acquisition time of samples[0]; sample k was taken at
# header.stamp + k / sample_rate. header.frame_id names the sensor (the channel),
# e.g. "de_accel" for a drive-end accelerometer.
std_msgs/Header header

# Sampling rate of the batch [Hz]; > 0.
float64 sample_rate

# Physical unit of samples: "m/s^2" (SI, preferred) or "g" (1 g = 9.80665 m/s^2).
string unit

# The samples, oldest first, in `unit`. Keep batches to a few thousand samples
# (well under 256 KB per message; see docs/ros-notes.md).
float32[] samples
