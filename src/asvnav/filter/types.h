#pragma once
// What the estimators consume and produce. These are the filter's own plain types: the filter
// never sees bytes or the sensors layer (DESIGN.md, layer rules); nav/pipeline converts the
// sensors' samples into these.
#include <Eigen/Core>

#include <cstdint>
#include <limits>

#include "asvnav/core/fix_quality.h"
#include "asvnav/core/time.h"
#include "asvnav/core/types.h"
#include "asvnav/filter/state.h"

namespace asvnav::filter {

using asvnav::kNaN;

/// One 200 Hz IMU sample (the mean of ten 2 kHz STIM300 samples), time of validity t_ns.
struct ImuMeasurement {
  TimeNs t_ns = 0;
  Vector3d gyro_rad_s = Vector3d::Zero(); ///< angular rate in {b} [rad/s]
  Vector3d accel_m_s2 = Vector3d::Zero(); ///< specific force in {b} [m/s^2]
};

/// Roll and pitch from the inclinometer [rad].
struct InclinometerMeasurement {
  TimeNs t_ns = 0;
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
};

/// One GNSS epoch. Each part is optional; a NaN part counts as "invalid" and is rejected.
struct GnssMeasurement {
  TimeNs t_ns = 0; ///< time of validity of the fix
  FixQuality quality = FixQuality::kNone;
  bool has_position = false;
  Vector3d p_n_m = Vector3d::Zero(); ///< antenna position in the local {n} [m]
  bool has_heading = false;
  double heading_rad = 0.0; ///< dual-antenna heading (true, = psi) [rad]
  bool has_velocity = false;
  Vector2d v_n_m_s = Vector2d::Zero(); ///< horizontal velocity north, east [m/s]
  /// Optional 1-sigma values from the receiver (NMEA GST); NaN: use the configured table.
  double sigma_north_m = kNaN;
  double sigma_east_m = kNaN;
  double sigma_down_m = kNaN;
  double sigma_heading_rad = kNaN;
  double sigma_velocity_m_s = kNaN; ///< per axis
};

/// Thruster encoders: force f [N] and angle alpha [rad] (thesis eq. 5.4-5.5). Held until the
/// next sample (zero-order hold).
struct ThrusterMeasurement {
  TimeNs t_ns = 0;
  double f_N = 0.0;
  double alpha_rad = 0.0;
};

/// What became of one measurement handed to an estimator.
enum class Status : std::uint8_t {
  kApplied = 0,     ///< used at its own time
  kPending,         ///< ahead of the filter: held and applied when the filter reaches it
  kAppliedLate,     ///< older than the filter time: applied at its own time from the buffer
  kNotInitialised,  ///< kept for initialisation only
  kRejectedInvalid, ///< NaN / inf / out of range / no fix
  kRejectedTime,    ///< time going backwards or duplicated
  kRejectedGate,    ///< outside the chi-square innovation gate
  kRejectedTooLate, ///< older than the buffer
  kIgnored,         ///< not used by this estimator (e.g. GNSS position in the CF)
};

/// Operating mode.
enum class Mode : std::uint8_t {
  kUninitialised = 0,
  kAided = 1,         ///< GNSS position fixes are arriving
  kDeadReckoning = 2, ///< no accepted position fix for Options::dead_reckoning_after_s
  /// Started from the first measurements; the attitude is not yet known to the configured
  /// initial sigma (Ekf::update_mode states the criterion).
  kInitialising = 3,
};

/// Counters for one measurement channel.
struct ChannelCounters {
  std::uint64_t received = 0;
  std::uint64_t applied = 0;
  std::uint64_t applied_late = 0;
  std::uint64_t rejected_invalid = 0;
  std::uint64_t rejected_time = 0;
  std::uint64_t rejected_gate = 0;
  std::uint64_t rejected_too_late = 0;
  std::uint64_t reacquisitions = 0; ///< forced acceptances after consecutive gate rejections
};

struct Counters {
  ChannelCounters imu, inclinometer, gnss_position, gnss_heading, gnss_velocity, thruster;
  ChannelCounters vessel_model;         ///< the INS's vessel-model velocity aiding
  std::uint64_t gnss_no_fix = 0;        ///< GNSS epochs without a usable fix
  std::uint64_t outages = 0;            ///< entries into dead reckoning
  double outage_time_s = 0.0;           ///< total time spent in dead reckoning
  std::uint64_t predict_steps = 0;      ///< model steps of Ts
  std::uint64_t imu_gaps = 0;           ///< IMU intervals longer than 1.5 Ts
  std::uint64_t replays = 0;            ///< buffer replays for late measurements
  std::uint64_t replayed_epochs = 0;    ///< epochs those replays re-ran (from their start)
  std::uint64_t covariance_repairs = 0; ///< updates undone because P lost definiteness
  /// Estimates dropped because the state left the process model's domain (the EKF's pitch at
  /// 90 deg); the filter initialises again from the next fix.
  std::uint64_t restarts = 0;
};

/// Per-epoch output of an estimator.
struct Estimate {
  TimeNs t_ns = 0;
  Mode mode = Mode::kUninitialised;
  StateVector x = StateVector::Zero();
  StateVector sigma = StateVector::Constant(kNaN); ///< sqrt(diag(P)); NaN when not known
  /// Covariances of the position, attitude and velocity blocks of x (StateID::kPos, kAtt,
  /// kVel, in x's parametrisation), for the NEES; NaN when not known.
  Matrix3d P_pos = Matrix3d::Constant(kNaN), P_att = Matrix3d::Constant(kNaN),
           P_vel = Matrix3d::Constant(kNaN);
  /// Cross-covariance of the position (rows) and attitude (columns) blocks, in the same
  /// parametrisation, for a joint pose covariance (the ROS node's); NaN when not known.
  Matrix3d P_pos_att = Matrix3d::Constant(kNaN);
  double time_since_fix_s = kNaN;
  /// NIS of the last update of each channel at this epoch; NaN if none at this epoch.
  double nis_imu = kNaN, nis_inclinometer = kNaN, nis_gnss_position = kNaN, nis_gnss_heading = kNaN,
         nis_gnss_velocity = kNaN;
  /// Innovation z - h(x) of each channel's update at this epoch, from the state the update
  /// started from (thesis eq. 4.13: for the IMU the prediction x_{k|k-1}), in the
  /// measurement's SI units (gyro then accelerometer; roll, pitch; north, east, down; heading;
  /// north, east velocity); NaN if the channel had no update at this epoch.
  Eigen::Matrix<double, 6, 1> innovation_imu = Eigen::Matrix<double, 6, 1>::Constant(kNaN);
  Vector2d innovation_inclinometer = Vector2d::Constant(kNaN);
  Vector3d innovation_gnss_position = Vector3d::Constant(kNaN);
  Eigen::Matrix<double, 1, 1> innovation_gnss_heading = Eigen::Matrix<double, 1, 1>::Constant(kNaN);
  Vector2d innovation_gnss_velocity = Vector2d::Constant(kNaN);
};

} // namespace asvnav::filter
