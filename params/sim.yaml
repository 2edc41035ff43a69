# Parameters of the bearing_sim node (ROS 2 parameter file; any node name matches `/**`).
#   bearing_sim --ros-args --params-file params/sim.yaml [-p name:=value ...]
# Parameters marked "start-up only" are refused when set on a running node.
# The values below are the node's defaults except defect_um (node default 0.0 = healthy;
# this file sets a 5 um defect).
/**:
  ros__parameters:
    bearing: "SKF-6205"          # catalog id (params/bearings.yaml); start-up only
    rpm: 1797.0                  # shaft speed [r/min], 0..20000; first level of the profile
    rpm_end: 900.0               # end of the ramp / second step level [r/min], 0..20000
    profile: "constant"          # speed profile: constant | ramp (rpm -> rpm_end over profile_period_s) | steps (alternate every profile_period_s) | run_up_coast_down (rpm -> rpm_end -> rpm, each leg profile_period_s, repeating); the model's shaft angle is the integral of the speed (5 ms chunks)
    profile_period_s: 10.0       # ramp duration, step length or run-up leg [s], 0.01..1e6
    load_n: 50.0                 # radial load [N], 1e-3..1e6
    defect_um: 5.0               # defect amplitude Ra at t = 0 [um], 0..500; 0 = healthy (the node's default)
    defect_site: "inner_race"    # where the defect is: inner_race (the article's model) | ball (on one ball: it strikes a race twice per spin turn, 2 x BSF, and the cage carries it round, FTF); start-only
    defect_growth_um_per_s: 0.0  # defect growth [um/s], 0..100; 0 = fixed size
    sample_rate: 25600.0         # output sample rate [Hz], 1000..200000; start-up only
    batch_size: 2560             # samples per VibrationBatch, 64..16384 (2560 = 0.1 s, 10 KB)
    seed: 1                      # sensor-noise seed, >= 0; start-up only
    noise_rms_m_s2: 2.0          # white sensor noise RMS [m/s^2], 0..1e4; start-up only
    housing: true                # housing pedestal + 4 kHz resonance (sensor signal); start-up only
    frame_id: "de_accel"         # header.frame_id of the vibration batches (the sensor)
    speed_rate_hz: 10.0          # ShaftSpeed publishing rate [Hz], 0.1..1000
    tacho_pulses_per_rev: 1      # TachometerPulses on `tacho` (one message per batch, pulses at the model's shaft angle k / N), 0..1024; 0 = no tachometer
    cage_slip_jitter: 0.01       # RMS deviation of the cage speed from its kinematic value (fraction), 0..0.1; the slip is an Ornstein-Uhlenbeck process drawn every 5 ms (seeded from seed): real balls slip, so a defect's impacts jitter by about 1 % and stay in after cepstral pre-whitening; 0 = perfectly periodic impacts, which pre-whitening removes with the discrete tones
    cage_slip_correlation_s: 0.05 # correlation time of the cage slip's deviation [s], 0.001..100
