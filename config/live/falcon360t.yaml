# asvnav run: the onboard configuration of the Brig Falcon 360T (docs/live.md). Paths are
# relative to this file; `--device NAME=URI`, `--output FORMAT=URI[@RATE_HZ]` and `--record DIR`
# on the command line override or add to what is here.
vessel_file: ../vessels/falcon360t.yaml
stim300_file: ../sensors/stim300.yaml
gnss_file: ../sensors/mb-two.yaml
filter_file: ../filter/default.yaml
estimator: ins                      # the navigation estimator: ins or ekf (docs/filter.md)
devices:
  # assumed: the USB serial adapters of the vessel computer (thesis app. C: STIM300 at
  # 921600 Bd over RS-422, the Trimble MB-Two at 115200 Bd)
  stim300: serial:/dev/ttyUSB0?baud=921600
  gnss: serial:/dev/ttyUSB1?baud=115200
outputs: []
# The multibeam transducer from the CG in {b} [m] (x forward, y starboard, z down); the CG
# until the transducer's position is surveyed.
monitoring_point_b_m: [0.0, 0.0, 0.0]
# Heave (docs/outputs.md, "Heave"): the high-pass corner, the crossover of the accelerometers
# and the EKF's height, the time constant of the gyros' attitude's pull to the EKF's [s].
heave:
  corner_period_s: 100.0
  crossover_period_s: 40.0
  attitude_time_constant_s: 30.0
record_dir: ""
# Check and set the STIM300 in service mode before reading it (datagram, sample rate, gyro
# unit and low-pass filters of stim300.yaml; docs/live.md).
stim300_init: false
