# One trend point of one bearing (a vibration channel), published every trend_interval_s:
# its condition indicators, their healthy baseline, the health index, the alarm stage
# (latched with hysteresis) and the remaining useful life with its bounds.
# The method and the meaning of each number: docs/trends.md. Unknown values are NaN
# (before the baseline is learned: baseline_*, health_index; a RUL bound the model does
# not reach within a year: rul_high_s).
#
# header.stamp is the time of the end of the window the point was computed from;
# header.frame_id is the vibration channel.
std_msgs/Header header

# Stage constants for `alarm_stage`.
uint8 OK=0
uint8 ALERT=1
uint8 DANGER=2

# Identifier of the monitored bearing, e.g. its catalog designation "PRONOSTIA" or a
# plant tag.
string bearing_id

# Shaft speed of the window [rev/min].
float64 shaft_rpm

# Condition indicators of the window, in the order of indicator_names: "rms",
# "block_peak", "crest_factor", "kurtosis", "velocity_rms", "high_frequency_rms",
# "demodulation_rms". Units: accelerations [m/s^2], velocity [m/s], crest factor and
# kurtosis [1] (plain kurtosis: 3 for Gaussian noise). The RMS, peak, kurtosis and band
# levels are shock-trimmed means over 10 blocks of the window (docs/trends.md).
string[] indicator_names
float64[] indicator_values
# The window's largest |a - mean| [m/s^2] (what the failure threshold is set on).
float64 peak_m_s2

# Each indicator's healthy baseline, same order: its level (median) and its relative
# scatter (1.4826 x MAD of the natural logarithm, >= 0.05) [1]. NaN until learned.
float64[] baseline_level
float64[] baseline_log_scatter
# True once the baseline has stopped learning (after baseline_max_points healthy points).
bool baseline_frozen

# Health index: the second-largest robust z-score of the indicators
# [robust standard deviations]; 0 = the baseline's median, >= 4 raises an alert. NaN
# until the baseline is learned.
float64 health_index

# OK, ALERT or DANGER (constants above).
uint8 alarm_stage

# Remaining useful life to the failure threshold [s]: the 20 % quantile of the time to
# threshold (late costs more than early), and the 5 % and 95 % quantiles. NaN where the
# model does not reach the threshold within a year at that probability.
float64 rul_s
float64 rul_low_s
float64 rul_high_s

# The failure threshold on the window peak [m/s^2] (20 g = 196.133 m/s^2 on PRONOSTIA).
float64 failure_peak_m_s2
