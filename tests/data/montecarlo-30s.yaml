# The reference scenario of thesis 5.6.1 shortened to 30 s (thrust cut at 20 s instead of
# 50 s), for the Monte Carlo CLI tests (tests/apps/montecarlo_cli_test.cpp).
name: reference-calm-30s
duration_s: 30.0
rate_hz: 2000.0
seed: 7
initial:
  position_n_m: [0.0, 0.0, 0.0]
  attitude_deg: [0.0, 0.0, 0.0]
  velocity_b_m_per_s: [0.0, 0.0, 0.0]
  angular_velocity_b_deg_per_s: [0.0, 0.0, 0.0]
inputs:
  - t_start_s: 0.0
    thrust_N: 30.0
    thruster_angle_deg: 36.0
  - t_start_s: 20.0
    thrust_N: 0.0
    thruster_angle_deg: 36.0
current_n_m_per_s: [0.0, 0.0, 0.0]
