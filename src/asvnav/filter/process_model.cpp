#include "asvnav/filter/process_model.h"

#include <cmath>

#include "asvnav/core/rotation.h"

namespace asvnav::filter {

using S = StateID;

ProcessModel::ProcessModel(const vessel::VesselParams& params, const EkfOptions& o)
    : model_(params, vessel::DiscreteModel::Options{o.Ts_s, true, true, o.midpoint_kinematics,
                                                    o.coriolis}) {
  const double Ts = o.Ts_s;
  q_.setZero();
  q_.segment<2>(S::kPos).setConstant(o.pos_noise_m_per_sqrt_s * o.pos_noise_m_per_sqrt_s * Ts);
  q_(S::kPos + 2) = o.pos_noise_down_m_per_sqrt_s * o.pos_noise_down_m_per_sqrt_s * Ts;
  q_.segment<3>(S::kAtt).setConstant(o.att_noise_rad_per_sqrt_s * o.att_noise_rad_per_sqrt_s * Ts);
  q_.segment<3>(S::kVel).setConstant(o.vel_noise_m_s_per_sqrt_s * o.vel_noise_m_s_per_sqrt_s * Ts);
  q_.segment<3>(S::kRate).setConstant(o.rate_noise_rad_s_per_sqrt_s *
                                      o.rate_noise_rad_s_per_sqrt_s * Ts);
  q_.segment<3>(S::kAcc).setConstant(o.accel_disturbance_m_s2 * o.accel_disturbance_m_s2);
  q_.segment<3>(S::kAngAcc)
      .setConstant(o.ang_accel_disturbance_rad_s2 * o.ang_accel_disturbance_rad_s2);
  q_.segment<3>(S::kGyroBias)
      .setConstant(o.gyro_bias_rw_rad_s_per_sqrt_s * o.gyro_bias_rw_rad_s_per_sqrt_s * Ts);
  q_.segment<3>(S::kAccelBias)
      .setConstant(o.accel_bias_rw_m_s2_per_sqrt_s * o.accel_bias_rw_m_s2_per_sqrt_s * Ts);
  if (o.inclinometer_colored) {
    // Exact discretisation of eq. 5.17: x_k = e^{-beta Ts} x_{k-1} + w, with
    // var(w) = sigma^2 (1 - e^{-2 beta Ts}) keeping the stationary variance sigma^2.
    decay_ = std::exp(-o.inclinometer_colored_rate_per_s * Ts);
    const double s2 = o.inclinometer_colored_sigma_rad * o.inclinometer_colored_sigma_rad;
    q_.segment<2>(S::kInclRoll).setConstant(s2 * (1.0 - decay_ * decay_));
  } else {
    decay_ = 0.0; // frozen at zero, zero covariance
  }
  // Model error: exact discretisation of a first-order Gauss-Markov process per axis.
  auto gm = [&](int first, int n, double sigma, double tau) {
    const double a = tau > 0 ? std::exp(-Ts / tau) : 0.0;
    for (int i = 0; i < n; ++i) {
      aux_(first + i - kModelStates) = a;
      q_(first + i) = sigma * sigma * (1.0 - a * a);
    }
  };
  aux_.setOnes();
  aux_.segment<kColoredStates>(S::kInclRoll - kModelStates).setConstant(decay_);
  aux_.segment<kColoredLagStates>(S::kInclRollPrev - kModelStates).setZero(); // a shift, below
  gm(S::kLinModelError, 2, o.model_error_accel_sigma_m_s2, o.model_error_accel_time_s);
  gm(S::kLinModelError + 2, 1, o.model_error_heave_sigma_m_s2, o.model_error_accel_time_s);
  gm(S::kAngModelError, 2, o.model_error_roll_pitch_sigma_rad_s2, o.model_error_roll_pitch_time_s);
  gm(S::kAngModelError + 2, 1, o.model_error_yaw_sigma_rad_s2, o.model_error_yaw_time_s);
  // The water level (tide, draught) moves the hull with it: one random walk shared by the
  // equilibrium and the down position, so that z - z_eq, which the restoring acts on, does not
  // see it (docs/filter.md, "Q").
  q_level_ = o.heave_reference_rw_m_per_sqrt_s * o.heave_reference_rw_m_per_sqrt_s * Ts;
  if (o.water_current)
    q_.segment<kCurrentStates>(S::kCurrent)
        .setConstant(o.current_rw_m_s_per_sqrt_s * o.current_rw_m_s_per_sqrt_s * Ts);
  q_base_ = q_;
}

void ProcessModel::propagate(const StateVector& x, const vessel::ThrusterInput& u,
                             StateVector& x_next, vessel::ModelJacobian* Fm,
                             CurrentJacobian* Fc) const {
  const double zr = x(S::kHeaveRef);
  vessel::ModelVector xm = x.head<kModelStates>();
  xm(2) -= zr; // the heave restoring acts on the displacement from the equilibrium
  vessel::ModelVector xm_next;
  vessel::ModelJacobian Fm_local;
  vessel::DiscreteModel::CurrentJacobian G;
  model_.step_with_jacobian(xm, u, x.segment<kCurrentStates>(S::kCurrent), xm_next,
                            Fm ? *Fm : Fm_local, Fm ? &G : nullptr);
  if (Fm && Fc)
    *Fc = G.middleRows<6>(S::kAcc);
  xm_next(2) += zr;
  x_next.head<kModelStates>() = xm_next;
  x_next.segment<6>(S::kAcc) += x.segment<6>(S::kModelError);
  x_next.tail<kAuxStates>() = aux_.cwiseProduct(x.tail<kAuxStates>());
  x_next.segment<kColoredLagStates>(S::kInclRollPrev) = x.segment<kColoredStates>(S::kInclRoll);
}

Eigen::Matrix<double, 6, kAuxStates> ProcessModel::G_aux(const vessel::ModelJacobian& Fm,
                                                         const CurrentJacobian& Fc) const {
  constexpr int m = kModelStates;
  Eigen::Matrix<double, 6, kAuxStates> G = Eigen::Matrix<double, 6, kAuxStates>::Zero();
  G.middleCols<kModelErrorStates>(S::kModelError - m).setIdentity();
  // The heave restoring acts on z - z_eq: d(w_dot)/d(z_eq) = -d(w_dot)/dz.
  G(2, S::kHeaveRef - m) = -Fm(S::kAcc + 2, S::kPos + 2);
  G.middleCols<kCurrentStates>(S::kCurrent - m) = Fc;
  return G;
}

template <int Cols>
Eigen::Matrix<double, kAuxStates, Cols>
ProcessModel::transition_aux(const Eigen::Matrix<double, kAuxStates, Cols>& X) const {
  constexpr int m = kModelStates;
  Eigen::Matrix<double, kAuxStates, Cols> Y = aux_.asDiagonal() * X;
  Y.template middleRows<kColoredLagStates>(S::kInclRollPrev - m) =
      X.template middleRows<kColoredStates>(S::kInclRoll - m);
  return Y;
}

void ProcessModel::step(const StateVector& x, const vessel::ThrusterInput& u, StateVector& x_next,
                        StateCov* F) const {
  if (!F) {
    propagate(x, u, x_next, nullptr, nullptr);
    return;
  }
  // The full transition, F = [Fm G; 0 D] (the reference for predict()'s blocks).
  vessel::ModelJacobian Fm;
  CurrentJacobian Fc;
  propagate(x, u, x_next, &Fm, &Fc);
  constexpr int m = kModelStates, a = kAuxStates;
  F->setZero();
  F->topLeftCorner<m, m>() = Fm;
  F->block<6, a>(S::kAcc, m) = G_aux(Fm, Fc);
  F->bottomRightCorner<a, a>() = transition_aux<a>(Eigen::Matrix<double, a, a>::Identity());
}

StateCov ProcessModel::F_times(const vessel::ModelJacobian& Fm, const CurrentJacobian& Fc,
                               const StateCov& X) const {
  constexpr int m = kModelStates, a = kAuxStates;
  const double Ts = model_.Ts();
  StateCov Y;
  // eta_k = eta + Ts J(eta) nu (eq. 5.6 row 1, at the midpoint velocity): the position from the
  // attitude, the velocity and (midpoint) the acceleration; the attitude from itself, the rate
  // and (midpoint) the angular acceleration.
  Y.middleRows<3>(S::kPos) = X.middleRows<3>(S::kPos) +
                             Fm.block<3, 3>(S::kPos, S::kAtt) * X.middleRows<3>(S::kAtt) +
                             Fm.block<3, 3>(S::kPos, S::kVel) * X.middleRows<3>(S::kVel) +
                             Fm.block<3, 3>(S::kPos, S::kAcc) * X.middleRows<3>(S::kAcc);
  Y.middleRows<3>(S::kAtt) = Fm.block<3, 3>(S::kAtt, S::kAtt) * X.middleRows<3>(S::kAtt) +
                             Fm.block<3, 3>(S::kAtt, S::kRate) * X.middleRows<3>(S::kRate) +
                             Fm.block<3, 3>(S::kAtt, S::kAngAcc) * X.middleRows<3>(S::kAngAcc);
  // nu_k = nu + Ts nu_dot (row 2).
  Y.middleRows<6>(S::kVel) = X.middleRows<6>(S::kVel) + Ts * X.middleRows<6>(S::kAcc);
  // nu_dot_k (row 3): damping, restoring and Coriolis terms of the heave displacement, the
  // attitude, the velocity and the rate, plus the model error, the heave equilibrium and the
  // current (G_aux).
  constexpr int kFrom = S::kPos + 2; // down position, attitude, velocity, rate: 10 states
  Y.middleRows<6>(S::kAcc) = Fm.block<6, 10>(S::kAcc, kFrom) * X.middleRows<10>(kFrom) +
                             X.middleRows<kModelErrorStates>(S::kModelError);
  Y.row(S::kAcc + 2) -= Fm(S::kAcc + 2, S::kPos + 2) * X.row(S::kHeaveRef);
  Y.middleRows<6>(S::kAcc).noalias() += Fc * X.middleRows<kCurrentStates>(S::kCurrent);
  // The auxiliary states' own transition.
  Y.bottomRows<a>() = transition_aux<kStateDim>(X.bottomRows<a>());
  static_assert(m + a == kStateDim);
  return Y;
}

void ProcessModel::predict(StateVector& x, StateCov& P, const vessel::ThrusterInput& u) const {
  StateVector x_next;
  vessel::ModelJacobian Fm;
  CurrentJacobian Fc;
  propagate(x, u, x_next, &Fm, &Fc);
  x = x_next;
  x(S::kYaw) = core::wrap_angle(x(S::kYaw));
  // F P F^T = F (F P)^T for symmetric P; averaged with its transpose so that P stays exactly
  // symmetric.
  const StateCov FP_t = F_times(Fm, Fc, P).transpose();
  const StateCov FPFt = F_times(Fm, Fc, FP_t);
  P = 0.5 * (FPFt + FPFt.transpose());
  P.diagonal() += q_;
  add_level_noise(P);
}

void ProcessModel::add_level_noise(StateCov& P) const {
  constexpr int z = S::kPos + 2, zr = S::kHeaveRef;
  P(z, z) += q_level_;
  P(zr, zr) += q_level_;
  P(z, zr) += q_level_;
  P(zr, z) += q_level_;
}

StateCov ProcessModel::Q() const {
  StateCov Q = q_.asDiagonal();
  add_level_noise(Q);
  return Q;
}

void ProcessModel::set_wave_scale(double s) {
  wave_scale_ = s;
  q_.segment<3>(S::kPos) = s * q_base_.segment<3>(S::kPos);
  q_.segment<3>(S::kVel) = s * q_base_.segment<3>(S::kVel);
  q_.segment<2>(S::kAngModelError) = s * q_base_.segment<2>(S::kAngModelError);
  q_(S::kAcc + 2) = s * q_base_(S::kAcc + 2);
  q_(S::kLinModelError + 2) = s * q_base_(S::kLinModelError + 2);
}

} // namespace asvnav::filter
