# Defaults of the bearing defect model. src/model/params.rs compiles this file in:
# it is the single source of every default. SI units, the unit is in each key name.
#
# OURS marks values the article does not give (our copy has no Table 1, no rotor mass,
# no damping, no defect wavelength): they are our documented choices, not the article's.

config:
  # full: inner race x, y plus one radial DOF per ball (2 + Nb DOF, the article's model);
  # reduced: 2 DOF, massless balls, one series stiffness per ball.
  model: full
  operating_point:
    rpm: 900.0              # the article's defect-size study
    radial_load_n: 50.0     # the article's test load, along +y
  rotor:
    mass_kg: 1.0            # OURS: inner race + shaft share; puts the contact modes at ~0.5-2 kHz
    damping_n_s_m: 400.0    # OURS: c / (2 m omega) = 3 % of critical on a 1 kHz contact mode (5 % at 640 Hz)
    imbalance_kg_m: 1.0e-5  # OURS: m_u e = 10 g mm (a well balanced small rotor)
  ball_damping_n_s_m: 20.0  # OURS: c_b / (2 m_b omega) = 4 % (20 kHz) to 1.3 % (60 kHz) of critical on the ball radial modes (m_b = 2.06 g, 5/16 in ball)
  diametral_clearance_m: null   # null: the bearing's catalog value
  defect: null              # healthy; `bearing simulate --defect-um` fills in defect_defaults
  housing: null             # off; `housing_defaults` below when switched on
  integrator: null          # null: the model's default, integrator_defaults below
  output:
    sample_rate_hz: 20000.0
    duration_s: 1.0
    transient_s: 0.05       # discarded start (from the static equilibrium; 10 decay times 2 m_r / c_r = 5 ms)
    contact_loads: false    # also record the contact loads (bearing simulate --csv does)
  sensor_noise:
    rms_m_s2: 0.0           # white noise added to the housing sensor signal
    seed: 1

# The integrator of each model when config.integrator is null. Methods: rk4 (fixed
# `step_s`), dopri5 (Dormand-Prince 5(4)) and rk43 (RK4 with an embedded 3rd-order
# estimate), both adaptive: per component |e_i| <= atol_i + rtol |y_i|, atol_i =
# atol_position_m for positions and atol_position_m x 2 pi x (the highest mode
# frequency of that DOF) for velocities. Each passes the convergence tests
# (tests/model_convergence.rs: 10x tighter and fine fixed-step RK4 agree within 1 % on
# 1xBPFI) with margin: measured 0.1-0.25 % (full) and 0.2-0.45 % (reduced); the figure
# moves with ulp-level changes (the defect's contact losses). ARCHITECTURE.md says why
# the two models use different methods.
integrator_defaults:
  full:
    # The ball modes (20-60 kHz, 1-4 % damped) hold the step near 1e-5 s: RK4 is stable
    # to h omega = 2.9 at 4 evaluations a step, DOPRI5 to 2.4 at 6.
    method: rk43
    rtol: 3.0e-6
    atol_position_m: 3.0e-11
    max_step_s: 2.0e-4
  reduced:
    # No ball modes: the step follows accuracy (~1e-4 s), where 5th order pays; the
    # output accelerations come free from DOPRI5's continuous extension.
    method: dopri5
    rtol: 1.0e-6
    atol_position_m: 1.0e-11
    max_step_s: 2.0e-4

# The defect `bearing simulate --defect-um RA` builds (the amplitude comes from the option).
defect_defaults:
  profile: sine             # the article's form; `depression` is sin^2 (material loss only)
  amplitude_m: 4.6764e-6    # the article's Ra2
  waves: 3                  # OURS (the article gives no Nw)
  extent:
    span_fraction: 0.5      # OURS: span = half the ball spacing (the article gives no lambda)
  start_angle_rad: -1.5707963267948966   # OURS: starts opposite the load zone (-y)

# Sawalhi & Randall style housing: a pedestal (x, y) on a spring to ground and a lightly
# damped high-frequency resonator on the pedestal (y, the sensor axis), driven one way by
# the force the balls put on the outer race. All OURS.
housing_defaults:
  pedestal_mass_kg: 5.0
  pedestal_frequency_hz: 600.0
  pedestal_damping_ratio: 0.1
  resonator_mass_kg: 0.05
  resonator_frequency_hz: 4000.0
  resonator_damping_ratio: 0.05
