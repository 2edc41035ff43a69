# Parameters of the bearing_monitor node (ROS 2 parameter file; any node name matches `/**`).
#   bearing_monitor --ros-args --params-file params/monitor.yaml [-p name:=value ...]
# Every value is validated at start-up (a bad one: clear error, exit 1) and on each set
# over the parameter services (a bad one is refused with the reason).
# "start-up only": read when the node sets up its endpoints and workers (at start, or at a
# managed node's configure/activate); a set on a running node is validated and accepted
# (the monitor does not refuse it, unlike bearing_sim) but changes nothing until then.
/**:
  ros__parameters:
    bearing: "SKF-6205"             # catalog id of the monitored bearing (params/bearings.yaml)
    # bearing_geometry: the bearing given in full, replacing the catalog geometry of `bearing`:
    #   [balls, ball_diameter_m, pitch_diameter_m, contact_angle_deg], e.g. [9, 7.94e-3, 39.04e-3, 0.0].
    #   Default (not set): the catalog geometry. (An empty YAML list has no ROS type, so leave it out.)
    window_s: 1.0                   # shortest analysis window [s], 0 < x <= 60 (>= 2048 samples needed)
    window_max_s: 2.0               # longest analysis window [s], 0 < x <= 60: window_s is lengthened (to whole hops,
                                    # at most this) until BPFO and BPFI each lie 3 bins from the nearest shaft harmonic
                                    # at nominal_rpm (else 1800 r/min); SKF-6203: 0.053 f_r from them -> 2 s; SKF-6205,
                                    # MFPT, DFM-85 keep window_s; window_max_s <= window_s: always window_s
    hop_s: 0.5                      # time between analyses [s], 0 < x <= 60
    #   The k-th channel of an analysis thread has its first hop (after a start or a gap)
    #   delayed by frac(k x 0.618) of a hop, so that channels fed by one clock do not all
    #   fall due on the same batch (their queueing was most of the hop latency).
    reliable: false                 # inputs: false = best effort (REP-2003 sensor data), true = reliable; start-up only
    input_queue_depth: 64           # input history depth (keep last), >= the channels sharing `vibration`, 1..10000; start-up only
    vibration_input: "vibration_batch"  # vibration_batch (topic `vibration`) | imu (sensor_msgs/Imu on `imu`); start-up only
    imu_axis: "z"                   # x | y | z: linear_acceleration axis read from Imu
    imu_batch_size: 256             # Imu samples per batch (rate estimated from the stamps), 16..65536
    # speed_input, start-up only; every speed is checked (NaN, negative, absurd, jumps) and
    # a window's speed is the mean of its profile:
    #   shaft_speed: ShaftSpeed on `shaft_speed`, linear between the samples' stamps (stamp 0: held)
    #   float64:     std_msgs/Float64 on `shaft_speed` in speed_unit, held until the next
    #   joint_state: sensor_msgs/JointState on `joint_states`, |velocity| [rad/s] of speed_joint
    #   tacho:       TachometerPulses on `tacho`, pulse times -> speed (as tachorpm: missed
    #                and spurious pulses repaired), each window's profile from its pulses
    #   estimate:    no speed topic: each window's speed from its own vibration (needs nominal_rpm)
    speed_input: "shaft_speed"
    speed_unit: "rpm"               # unit of a Float64 speed: rpm | rad/s | Hz
    speed_joint: ""                 # JointState joint whose velocity is the shaft speed; "" = the first with a velocity
    nominal_rpm: 0.0                # nameplate speed [r/min]: > 0 estimates the speed from the vibration on every hop
                                    # (shaft harmonics of the last 2 s, mains lines excluded, or of the squared
                                    # envelope where the raw spectrum has no clear one; none before 2 s have
                                    # arrived; once three estimates agree on a ramp, also searched around the
                                    # ramp's prediction and read on the newest window, and the window's speed
                                    # profile follows that slope), published on `speed_estimate` (ShaftSpeed)
                                    # and in /diagnostics next to the measured speed; 0 = no estimate; 0..1e5
    speed_search_fraction: 0.15     # estimate searched within nominal_rpm x (1 +- this) on every hop (and around a
                                    # ramp's prediction x (1 +- this)); 0 < x < 0.5
    order_tracking: "auto"          # auto | always | off: analyse a window resampled to constant shaft angle (in orders)
                                    # when its speed varies by more than order_tracking_speed_change (auto) or always;
                                    # the evidence of such hops is not restarted by speed changes
    order_tracking_speed_change: 0.02  # (max - min) / mean speed within a window above which `auto` tracks orders, 0 < x <= 1
    load_n: 50.0                    # radial load for the model prediction [N], 0 < x <= 1e6
    use_model: true                 # predict the defect curve with the model (worker thread); false = kinematics only
    model_speed_bin_rpm: 30.0       # speed bin of the prediction cache [r/min], 0 < x <= 1e4
    model_load_bin_n: 25.0          # load bin of the prediction cache [N], 0 < x <= 1e6
    diagnostics_rate_hz: 1.0        # /diagnostics rate [Hz], 0 < x <= 100
    stale_timeout_s: 2.0            # no vibration or speed for this long: STALE [s], 0 < x <= 3600
    spectrum_max_bins: 4096         # most bins per DiagnosticSpectrum (peak-hold decimation), 64..32768
    publish_spectrum: true          # publish `spectrum` (raw and envelope)
    max_batch_samples: 65536        # larger VibrationBatch messages are dropped (and named in /diagnostics), 16..1048576
    max_channels: 64                # most vibration channels (frame ids); batches of further frames are dropped, 1..1024
    evidence_time_s: 30.0           # forgetting time of the evidence accumulated over hops (envelope spectra in shaft orders) [s], 0..3600; 0 = each window alone
    evidence_speed_jump: 0.03       # relative speed change between hops that restarts the evidence, 0 < x <= 0.1
    evidence_load_jump: 0.2         # relative load_n change that restarts the evidence, 0 < x <= 10
    long_block_s: 10.0              # the long block [s], 0 (none) ..= 60: a channel's newest samples of one steady speed,
                                    # diagnosed as `bearing diagnose` diagnoses a record (same call, same settings);
                                    # once a diagnosis of the current block is in, the alarm follows its verdict and
                                    # severity (before: the evidence's). First at 2 x window_s, again each time the
                                    # block doubled, then every long_block_interval_s; restarted by a gap, a speed
                                    # change over order_tracking_speed_change, an evidence restart or a hop in orders.
                                    # Memory: 8 bytes x rate x long_block_s per channel (2 MB at 25.6 kHz).
    long_block_interval_s: 10.0     # new samples between two diagnoses of a full long block [s], 0 < x <= 600
                                    # (analyze() on 10 s at 25.6 kHz: ~250 ms of CPU; 5 s gave the same dev-set board)
    alarm_raise_hops: 3             # consecutive hops before a fault (or a higher level) is raised, 1..1000
    alarm_clear_hops: 6             # consecutive hops before a fault is cleared (or a level lowered), 1..1000
    warn_defect_um: 5.0             # defect size [um] of the model's expected lines when no equivalent defect is estimated, 0 < x <= 1e4
    analysis_threads: 0             # hop-analysis worker threads, 0 = one per core; channels are spread over them, each channel's hops in order on one; 0..256; start-up only
    lifecycle: false                # true: a managed node (starts unconfigured; lifecycle_msgs services ~/change_state, ~/get_state, ...; inactive = no subscriptions, no output); start-up only
    # Trends (docs/trends.md): every trend_interval_s of data time a channel's hop window gives a
    # trend point (indicators, baseline, health index, alarm stage ok/alert/danger, RUL with
    # bounds), published as ConditionTrend on `condition_trend`; stage and RUL are also keys of
    # the channel's /diagnostics status (alert: WARN, danger: ERROR). The engine's counts are in
    # points (baseline usable after 30 points, frozen after 180; stages raised after 3, cleared
    # after 30): at 10 s, 5 min, 30 min, 30 s and 5 min.
    trend_interval_s: 10.0          # data time between two trend points of a channel [s], 0 < x <= 86400
    trend_db: "$ROS_HOME/bearing_monitor/trends.sqlite"
                                    # the trend store (SQLite): every point and each channel's engine state, so a
                                    # monitor killed and restarted resumes its baselines, stages and histories.
                                    # "$ROS_HOME" is the environment's ROS_HOME, else ~/.ros; "~/" is $HOME/; the
                                    # folder is created if missing; "" = no store (trends in memory only). Channels
                                    # are stored as <namespace>/<frame_id>: monitors may share one file. A store that
                                    # cannot be opened or written is a WARN in /diagnostics, never a stop. Start-up only.
    trend_failure_peak_g: 20.0      # failure threshold on a window's peak [g]: the RUL is the time to it (20 g: the
                                    # PRONOSTIA rig's end of test), 0 < x <= 1e4
    trend_prior_life_s: 8500.0      # the population's median life [s]: the RUL while nothing degrades, and the age
                                    # (the channel's age in the trend) from which a sustained departure is a danger
                                    # (8500 s: PRONOSTIA's accelerated lives at 1800 r/min, 4000 N; a plant sets its
                                    # bearings' median life, e.g. 5 x L10 hours x 3600), 60..1e10
