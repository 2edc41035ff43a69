# A magnitude spectrum the monitor computed, with the lines it marks in it, for plots
# and dashboards. Bin k is at start_hz + k * step_hz.
#
# header.stamp is the time of the end of the analysed window; header.frame_id is the
# vibration channel.
std_msgs/Header header

# Kind constants for `kind`.
# RAW: amplitude spectrum of the acceleration signal.
uint8 RAW=0
# ENVELOPE: amplitude spectrum of the envelope of the band-passed signal.
uint8 ENVELOPE=1
# MODEL: spectrum the physical model predicts for the diagnosed fault.
uint8 MODEL=2

# RAW, ENVELOPE or MODEL (constants above).
uint8 kind

# Frequency of the first bin [Hz].
float64 start_hz

# Bin spacing [Hz]; > 0.
float64 step_hz

# Amplitude per bin [m/s^2] (peak amplitude of a sinusoid at that bin). At most
# ~32 k bins per message.
float32[] magnitudes

# Marked lines (fault frequencies and harmonics); the two arrays have the same length.
# Line name, e.g. "BPFI", "2xBPFI", "FR".
string[] line_names
# Line frequency [Hz].
float64[] line_hz
