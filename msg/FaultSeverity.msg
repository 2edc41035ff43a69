# The diagnosis of one bearing at one hop: which fault family the evidence accumulated
# over the recent hops shows (latched with hysteresis: raised after alarm_raise_hops,
# cleared after alarm_clear_hops), how sure the monitor is, and how severe it is.
#
# header.stamp is the time of the end of the latest analysed window; header.frame_id is
# the vibration channel the diagnosis was computed from.
std_msgs/Header header

# Level constants for `level` (the same meaning as diagnostic_msgs/DiagnosticStatus).
uint8 OK=0
uint8 WARN=1
uint8 ERROR=2

# Identifier of the monitored bearing, e.g. its catalog designation "SKF-6205" or a
# plant tag.
string bearing_id

# Shaft speed used for the analysis [rev/min].
float64 shaft_rpm

# Kinematic fault frequencies at shaft_rpm [Hz]: ball pass frequency inner race,
# ball pass frequency outer race, ball spin frequency, fundamental train (cage)
# frequency.
float64 bpfi_hz
float64 bpfo_hz
float64 bsf_hz
float64 ftf_hz

# The spectral lines the defect model expects, in every report whatever the verdict:
# 1..3 x BPFI and their +-1, +-2 x f_r sidebands at shaft_rpm. The four arrays have the
# same length and index k describes one line.
# Line name, e.g. "BPFI", "2xBPFI", "BPFI-1xFR" (a sideband).
string[] expected_line_names
# Line frequency [Hz].
float64[] expected_line_hz
# Amplitude the model predicts at that line in the acceleration spectrum [m/s^2], at the
# current speed and load, for equivalent_defect_um when one is estimated, else for the
# monitor's reference defect (parameter warn_defect_um); NaN until the model's
# prediction for this speed and load is ready.
float64[] expected_line_amplitude
# Amplitude measured at that line in the acceleration spectrum of the window [m/s^2]
# (at the inner race's fitted slip).
float64[] measured_line_amplitude

# Fault family: "none", "inner_race", "outer_race", "ball" or "cage".
string fault

# Confidence in `fault`, 0 (no evidence) .. 1 (certain) [1].
float64 confidence

# Severity index, 0 (healthy) .. 1 (end of life) [1]; maps onto `level` through the
# monitor's warn/error thresholds.
float64 severity_index

# OK, WARN or ERROR (constants above).
uint8 level

# Equivalent defect size: the defect amplitude Ra of the model's inner-race waviness
# that reproduces the measured line amplitudes [um], from the same diagnosis as `fault`
# (the long block's once it names a fault, as `bearing diagnose` computes it on the same
# samples); NaN when not known (no fault found, or no estimate for this verdict).
# Absolute only when `calibrated` is true, otherwise relative.
float64 equivalent_defect_um

# True when the model has been calibrated to this machine (transfer path, load), so that
# amplitudes and equivalent_defect_um are absolute; false means relative values only.
bool calibrated

# Overall vibration velocity, RMS over the ISO 10816 band 10 Hz .. 1 kHz [mm/s].
float64 velocity_rms_mm_s

# ISO 10816-3 evaluation zone of velocity_rms_mm_s: "A", "B", "C" or "D".
string iso_zone
