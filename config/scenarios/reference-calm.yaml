# Reference scenario without disturbances (thesis 5.6.1): 120 s from rest, thruster angle
# alpha = pi/5 (36 deg), thrust 30 N for t < 50 s, then 0 N.
name: reference-calm
duration_s: 120.0
rate_hz: 2000.0          # truth sample rate (the STIM300's); RK4 at rk4_rate_hz, default 200 Hz
seed: 1
initial:                 # thesis 5.6.1: initial state zero
  position_n_m: [0.0, 0.0, 0.0]
  attitude_deg: [0.0, 0.0, 0.0]          # roll, pitch, yaw
  velocity_b_m_per_s: [0.0, 0.0, 0.0]
  angular_velocity_b_deg_per_s: [0.0, 0.0, 0.0]
inputs:
  - t_start_s: 0.0
    thrust_N: 30.0
    thruster_angle_deg: 36.0
  - t_start_s: 50.0
    thrust_N: 0.0
    thruster_angle_deg: 36.0
current_n_m_per_s: [0.0, 0.0, 0.0]
