# Estimator options of `asvnav filter --config` and `asvnav montecarlo --filter`: the built-in
# defaults, written out (tests/io/filter_defaults_test.cpp checks that they agree). Every key is
# optional; absent keys keep the values derived from the sensor files (measurement noise, bias
# random walks, initial bias sigmas, inclinometer colored noise, lever arms: docs/filter.md,
# "Noise from the sensor files"; gravity: WGS84 normal gravity at the GNSS origin), so this file
# leaves them out. Units in key names, else SI. The keys, their ranges and meanings are the
# table of filter/options.cpp; config.used.yaml lists every key with its meaning.
ekf:
  Ts_s: 0.005                          # 200 Hz (thesis 5.1)
  inclinometer_specific_force: true    # false: thesis eq. 5.13 (roll, pitch = attitude)
  midpoint_kinematics: true            # false: thesis eq. 5.6's Euler step for eta
  process_noise:
    pos_m_per_sqrt_s: 0.002            # discretisation error of eta = J nu (north, east)
    pos_down_m_per_sqrt_s: 0.00002     # down: the heave channel is modelled
    att_rad_per_sqrt_s: 0.000005
    vel_m_s_per_sqrt_s: 0.0002         # ... and of nu = nu + Ts nu_dot
    rate_rad_s_per_sqrt_s: 0.0005
    accel_disturbance_m_s2: 0.002      # white part of the nu_dot rows, per step (heave: wave-scaled)
    ang_accel_disturbance_rad_s2: 0.005
    heave_reference_rw_m_per_sqrt_s: 0.00005  # the water level (draught, tide): moves the hull with it
  # The vessel model's acceleration error (waves, model mismatch) as first-order Gauss-Markov
  # states per axis (docs/filter.md, "Why model-error and equilibrium states").
  model_error:
    accel_sigma_m_s2: 0.03             # surge, sway
    heave_sigma_m_s2: 0.01
    accel_time_s: 20.0
    roll_pitch_sigma_rad_s2: 1.0
    roll_pitch_time_s: 10.0
    yaw_sigma_rad_s2: 0.1
    yaw_time_s: 20.0
  # The Coriolis terms of thesis eq. 3.1 and the water current as two random-walk states in
  # {n}; the damping acts on the velocity through the water (docs/filter.md, "Water current
  # and Coriolis terms").
  coriolis: true
  water_current:
    enabled: true
    rw_m_s_per_sqrt_s: 0.002
    init_sigma_m_s: 0.5
    init_north_m_s: 0.0
    init_east_m_s: 0.0
    start_bank:                        # a bank of EKFs over the current's prior for its first seconds
      enabled: true
      duration_s: 2.0
  # Sea-state-adaptive wave noise (docs/filter.md, "Adaptive wave noise"): the densities above
  # are for rough water; the variances of the position, velocity and roll/pitch/heave model
  # error noise are scaled by the estimated roll/pitch model-error variance (mean of e^2 + P_ee
  # over window_s) over full_fraction times its configured value, within [min_scale, 1]; 1 until
  # one window of data has come after a start.
  adaptive_wave_noise:
    enabled: true
    window_s: 10.0
    min_scale: 0.0002
    full_fraction: 0.18                # 5 % quantile of chi-square(4) / 4: a 10 s estimate's spread
  gating:
    probability_imu: 0.999999999
    probability_inclinometer: 0.9999
    probability_gnss: 0.9999
    reacquire_after: 10                # consecutive rejections before re-acquisition
  timing:
    dead_reckoning_after_s: 1.0
    buffer_s: 1.0                      # late measurements up to this age are applied in order
    max_prediction_gap_s: 2.0
complementary:
  kp_roll_pitch_s: 1.0                 # thesis eq. 4.8
  kp_heading_s: 5.0
# The strapdown INS (`--estimator ins`; docs/filter.md, "The strapdown INS"). Its noise, gates,
# timing, lever arms and initial sigmas are the `ekf` section's; these keys are its own.
ins:
  # the gyro's error per unit z rate (scale on z, misalignment into x and y; STIM300 datasheet:
  # 1 mrad and 500 ppm as bounds of a uniform spread, sigma 1 mrad / sqrt(3))
  init_sigma_gyro_z_column: 0.00058
  # the gyro's cross-axis errors of the x and y rates (y into x, x into y, x and y into z; the
  # same 1 mrad / sqrt(3))
  init_sigma_gyro_cross_axis: 0.00058
  use_inclinometer: true
  # true: against the accelerometer's angles (the non-gravitational part cancels; observes the
  # accelerometer bias); false: against gravity plus the centripetal acceleration
  inclinometer_from_accelerometer: true
  inclinometer_interval_s: 0.02        # the inclinometer at most once per this interval
  inclinometer_acceleration_sigma_m_s2: 0.3  # what the centripetal model leaves out
  # The vessel model's surge and sway velocity through the water as aiding: the model's velocity,
  # the current and the model's acceleration bias are states (docs/filter.md, "Vessel-model
  # aiding").
  model_aiding:
    enabled: true
    interval_s: 1.0                    # one measurement per interval (its error is correlated)
    velocity_sigma_m_s: 0.05           # vessel less model at one measurement (waves)
    accel_noise_m_s_per_sqrt_s: 0.02   # the model's white acceleration noise
    init_sigma_accel_bias_m_s2: 0.05   # payload 130-600 kg, drag within 20 % at survey speed
    accel_bias_rw_m_s2_per_sqrt_s: 0.0002
    max_input_age_s: 1.0               # no thruster input for this long: the model stops
    # The hull's parameter uncertainty, 1 sigma: the change of the error it makes between two
    # model measurements is added to the acceleration bias's covariance.
    mass_sigma_kg: 234.0               # RMS of 225 kg + a payload of 130-600 kg against 400 kg
    added_mass_sigma_rel: 0.29         # +-50 % uniform
    damping_sigma_rel: 0.2             # app. B gives no standard errors
    thrust_sigma_rel: 0.058            # +-10 % uniform
  # The GNSS receiver's correlated position error as three Gauss-Markov states (docs/filter.md,
  # "Correlated GNSS error"); zero sigmas: white fixes only, the states left out.
  # config/filter/near-structures.yaml sets them for surveys near bridges and quays.
  gnss_correlated_error:
    sigma_horizontal_m: 0.0            # at RTK fixed, 1 sigma
    sigma_vertical_m: 0.0
    time_constant_s: 30.0
  # asvnav smooth: a node of the backward pass (and a smoothed epoch) per interval, about
  # 12.2 kB of the forward pass on disk per node
  smoother:
    node_interval_s: 0.1
