#pragma once
// Driver-side IMU corrections: inclinometer vector -> roll and pitch (thesis eq. 2.11-2.12,
// exact atan2 form, docs/sensors.md), inclinometer misalignment (thesis eq. 2.16-2.17,
// app. F), and the optional gyro and accelerometer misalignment and lever-arm compensation
// (thesis eq. 2.18-2.21).
#include "asvnav/core/types.h"
#include "asvnav/sensors/imu_averager.h"
#include "asvnav/sensors/samples.h"

namespace asvnav::sensors {

/// Roll [rad] in (-pi, pi] from a specific-force vector f_b [any unit] measured at rest:
/// phi = atan2(-f_y, -f_z). Exact for ZYX Euler angles at any roll (|pitch| < 90 deg).
double roll_from_specific_force(const Vector3d& f_b);
/// Pitch [rad] in [-pi/2, pi/2]: theta = atan2(f_x, sqrt(f_y^2 + f_z^2)).
double pitch_from_specific_force(const Vector3d& f_b);

/// Rotation from the inclinometer's frame to {b} for mounting biases (b_phi, b_theta)
/// [rad]: R_bs = R_y(b_theta) R_x(b_phi), so that the uncompensated roll and pitch at level
/// equal the biases (thesis app. F).
Matrix3d inclinometer_mounting(double roll_bias_rad, double pitch_bias_rad);

struct ImuCompensationOptions {
  /// Inclinometer mounting biases (thesis eq. F.1-F.2) [rad]; compensated by rotating the
  /// vector, which equals subtracting them at level (thesis eq. 2.16-2.17).
  double incl_roll_bias_rad = 0.0;
  double incl_pitch_bias_rad = 0.0;
  /// Misalignment matrices z = M x (thesis eq. 2.18, 2.20); identity = none.
  Matrix3d M_gyro = Matrix3d::Identity();
  Matrix3d M_accel = Matrix3d::Identity();
  /// Position of the IMU relative to the centre of {b} in {b} [m] (r_b^m of eq. 2.21).
  /// When non-zero the driver removes omega x (omega x r) and omega_dot x r, with omega_dot
  /// from the difference of consecutive blocks, from the accelerometer and from the
  /// inclinometer's specific force before its roll and pitch, so both refer to the CG. Then the
  /// filter must not model the lever arm as well (docs/sensors.md, "Lever arms").
  Vector3d r_imu_b = Vector3d::Zero();
};

/// Converts block means into ImuSample and InclinometerSample with the corrections above.
class ImuCompensator {
public:
  explicit ImuCompensator(const ImuCompensationOptions& options = {});

  void apply(const ImuAverage& in, ImuSample& imu, InclinometerSample& incl);

  const ImuCompensationOptions& options() const { return opt_; }

private:
  ImuCompensationOptions opt_;
  Matrix3d M_gyro_inv_;
  Matrix3d M_accel_inv_;
  Matrix3d R_bs_;
  bool lever_ = false;
  bool have_prev_ = false;
  Vector3d prev_omega_ = Vector3d::Zero();
  TimeNs prev_t_ns_ = 0;
};

} // namespace asvnav::sensors
