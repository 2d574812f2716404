#include "asvnav/sensors/imu_compensation.h"

#include <cmath>

#include "asvnav/core/error.h"
#include "asvnav/core/rotation.h"

namespace asvnav::sensors {

double roll_from_specific_force(const Vector3d& f_b) {
  return std::atan2(-f_b.y(), -f_b.z());
}

double pitch_from_specific_force(const Vector3d& f_b) {
  return std::atan2(f_b.x(), std::hypot(f_b.y(), f_b.z()));
}

Matrix3d inclinometer_mounting(double roll_bias_rad, double pitch_bias_rad) {
  return core::R_y(pitch_bias_rad) * core::R_x(roll_bias_rad);
}

ImuCompensator::ImuCompensator(const ImuCompensationOptions& options) : opt_(options) {
  const auto check = [](const Matrix3d& M, const char* name) {
    if (!M.allFinite() || std::abs(M.determinant()) < 1e-6)
      throw ConfigError(std::string("ImuCompensator: ") + name + " is singular or not finite");
  };
  check(opt_.M_gyro, "M_gyro");
  check(opt_.M_accel, "M_accel");
  M_gyro_inv_ = opt_.M_gyro.inverse();
  M_accel_inv_ = opt_.M_accel.inverse();
  R_bs_ = inclinometer_mounting(opt_.incl_roll_bias_rad, opt_.incl_pitch_bias_rad);
  lever_ = !opt_.r_imu_b.isZero(0.0);
}

void ImuCompensator::apply(const ImuAverage& in, ImuSample& imu, InclinometerSample& incl) {
  imu.t_ns = in.t_ns;
  imu.n_valid = in.n_valid;
  imu.n_expected = in.n_expected;
  imu.flags = in.flags;
  imu.gyro_b = M_gyro_inv_ * in.gyro_b; // thesis eq. 2.19
  imu.accel_b = M_accel_inv_ * in.accel_b;
  Vector3d f_b = R_bs_ * in.incl_b;
  if (lever_ && in.n_valid > 0) {
    // thesis eq. 2.20-2.21: a_m = M (a_b + a_cor) -> a_b = M^-1 a_m - a_cor. The inclinometer
    // sits in the same housing and senses the same specific force, so it gets the same term.
    const Vector3d& w = imu.gyro_b;
    Vector3d w_dot = Vector3d::Zero();
    if (have_prev_ && in.t_ns > prev_t_ns_)
      w_dot = (w - prev_omega_) / ns_to_s(in.t_ns - prev_t_ns_);
    const Vector3d a_cor = w_dot.cross(opt_.r_imu_b) + w.cross(w.cross(opt_.r_imu_b));
    imu.accel_b -= a_cor;
    f_b -= a_cor;
    prev_omega_ = w;
    prev_t_ns_ = in.t_ns;
    have_prev_ = true;
  }
  incl.t_ns = in.t_ns;
  incl.n_valid = in.n_valid;
  incl.n_expected = in.n_expected;
  incl.raw_b = in.incl_b;
  incl.f_b = f_b;
  incl.roll_rad = roll_from_specific_force(f_b);
  incl.pitch_rad = pitch_from_specific_force(f_b);
}

} // namespace asvnav::sensors
