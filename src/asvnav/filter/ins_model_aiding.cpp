// The INS's vessel-model aiding (docs/filter.md, "Vessel-model aiding"): the hull model's
// surge and sway through the water integrated as filter states, its pseudo-measurement, the
// thruster input that drives it, and the noise the hull's parameter uncertainty adds to its
// acceleration bias. The rest of the filter is in ins.cpp.
#include <cmath>

#include "asvnav/core/rotation.h"
#include "asvnav/filter/gating.h"
#include "asvnav/filter/ins.h"
#include "asvnav/vessel/actuation.h"

namespace asvnav::filter {

using E = InsErrorID;

void Ins::model_state(const Vector3d& w_ib, Vector6d& eta, Vector6d& nu) const {
  // The hull model (vessel/dynamics.h) in surge and sway through the water (no current in the
  // model: it acts on nu_r), with the INS's attitude, heave velocity and body rates.
  const Matrix3d R = x_.R_nb();
  const Vector3d w = x_.rate(w_ib) - R.transpose() * sh_.earth_rate_n_rad_s;
  const Vector3d v_r = R.transpose() * (x_.v_n - Vector3d(x_.c_n(0), x_.c_n(1), 0.0));
  eta.setZero();
  eta.tail<3>() = core::euler_from_R(R);
  nu << x_.nu_m(0), x_.nu_m(1), v_r(2), w;
}

Vector2d Ins::model_acceleration(const Vector3d& w_ib, const vessel::ThrusterInput& u,
                                 Eigen::Matrix2d& F) const {
  // The model's acceleration plus its bias; F its Jacobian (ins_model_jacobian).
  Vector6d eta, nu;
  model_state(w_ib, eta, nu);
  const Vector6d nu_dot =
      dyn_.nu_dot(eta, nu, vessel::thrust_tau(vessel_, u), Vector3d::Zero(), Vector2d::Zero());
  F = ins_model_jacobian(vessel_, x_.nu_m);
  return nu_dot.head<2>() + x_.a_m;
}

Ins::ModelSensitivity Ins::model_sensitivity(const Vector3d& w_ib) const {
  // As model_acceleration, for the hull at +1 sigma of each parameter, less the nominal's.
  Vector6d eta, nu;
  model_state(w_ib, eta, nu);
  const Vector6d tau = vessel::thrust_tau(vessel_, u_);
  const auto accel = [&](const vessel::Dynamics& d, const Vector6d& t) {
    return Vector2d(d.nu_dot(eta, nu, t, Vector3d::Zero(), Vector2d::Zero()).head<2>());
  };
  const Vector2d a0 = accel(dyn_, tau);
  ModelSensitivity S;
  for (int i = 0; i < kModelParams - 1; ++i)
    S.col(i) = accel(dyn_plus_[static_cast<std::size_t>(i)], tau) - a0;
  S.col(kModelParams - 1) = accel(dyn_, (1.0 + opt_.model_thrust_sigma_rel) * tau) - a0;
  return S;
}

void Ins::add_parameter_noise(const Vector3d& w_ib) {
  // The parameters' errors are constants of the run, so the model's acceleration error they
  // make is S dtheta with dtheta ~ N(0, I): the bias a_m holds it at the operating point of the
  // last measurement, and what it must move by since then is (S_k - S_k-1) dtheta, whose
  // covariance is added (the part of S_k-1 dtheta it held is taken as known: a first-order
  // consider step, conservative in the change and blind to its correlation over time).
  const ModelSensitivity S = model_sensitivity(w_ib);
  const ModelSensitivity dS = S - model_S_;
  P_.block<2, 2>(E::kModelAccel, E::kModelAccel) += dS * dS.transpose();
  model_S_ = S;
}

void Ins::restart_model(const ImuMeasurement& m) {
  // The model's velocity from the INS's own (the CG's, through the water), with the INS's
  // uncertainty of it and no correlation: a fresh start after the input came back.
  const Matrix3d R = x_.R_nb();
  const Vector3d w = x_.rate(m.gyro_rad_s);
  const Vector3d v_r = R.transpose() * (x_.v_n - Vector3d(x_.c_n(0), x_.c_n(1), 0.0)) -
                       w.cross(sh_.imu_lever_arm_b_m);
  x_.nu_m = v_r.head<2>();
  P_.middleRows<2>(E::kModelVel).setZero();
  P_.middleCols<2>(E::kModelVel).setZero();
  const double s = sh_.init_sigma_vel_m_s;
  P_(E::kModelVel, E::kModelVel) = P_(E::kModelVel + 1, E::kModelVel + 1) = s * s;
  if (smoothing_ && track_.active)
    track_.restart(E::kModelVel, 2);
  model_S_ = model_sensitivity(m.gyro_rad_s); // a fresh start: no change yet
}

Status Ins::process(const ThrusterMeasurement& m) {
  ++counters_.thruster.received;
  if (!std::isfinite(m.f_N) || !std::isfinite(m.alpha_rad)) {
    ++counters_.thruster.rejected_invalid;
    return Status::kRejectedInvalid;
  }
  if (have_thruster_ && m.t_ns <= last_thruster_t_) {
    ++counters_.thruster.rejected_time;
    return Status::kRejectedTime;
  }
  last_thruster_t_ = m.t_ns;
  have_thruster_ = true;
  if (!opt_.model_aiding)
    return Status::kIgnored;
  u_ = vessel::limit_input(vessel_, vessel::ThrusterInput{m.f_N, m.alpha_rad});
  ++counters_.thruster.applied;
  return Status::kApplied;
}

Status Ins::apply_model(const ImuMeasurement& imu, bool first) {
  if (first)
    ++counters_.vessel_model.received;
  add_parameter_noise(imu.gyro_rad_s);
  InsJacobian<2> H;
  const Vector2d y = -ins_h_model_velocity(x_, sh_.imu_lever_arm_b_m, imu.gyro_rad_s, &H);
  const double s = opt_.model_velocity_sigma_m_s;
  const Eigen::Matrix2d R = Eigen::Vector2d::Constant(s * s).asDiagonal();
  double nis = kNaN;
  Vector2d innovation;
  return gated_update<2>(y, H, R, gate_model_, counters_.vessel_model, ch_model_, first, nis,
                         innovation, [this](const Vector2d& yy) {
                           for (int i = 0; i < 2; ++i)
                             P_(E::kModelVel + i, E::kModelVel + i) += yy.squaredNorm();
                         });
}

} // namespace asvnav::filter
