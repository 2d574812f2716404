# Evaluation options of `asvnav montecarlo --config` (all optional; these are the defaults).
evaluation:
  rate_hz: 10.0               # evaluation epochs per second (errors sampled at t = k / rate)
  convergence_time_s: 10.0    # statistics pool epochs with t >= this (thesis 5.6.2: x, y settle in 10-20 s)
  consistency_confidence: 0.95
  estimators: [ekf, ins]      # evaluated (ekf, ins, smoothed; ekf among them); smoothed is opt-in
  verdict_estimator: ins      # the full estimator whose figures decide the requirements (one of estimators)
survey:                       # THU geometry, thesis eq. 1.1-1.3
  depth_m: 24.0               # Limfjord maximum depth (thesis 1.4)
  swath_angle_deg: 120.0      # total swath angle of the multibeam (assumed: DESIGN.md; the thesis gives none)
requirements:                 # thesis 1.4
  thu95_m: 1.0                # B
  tilt_error_p95_deg: 0.3438  # C (roll and pitch)
  heading_error_p95_deg: 0.25 # D
