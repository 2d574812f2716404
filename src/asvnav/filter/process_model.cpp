#include "asvnav/filter/process_model.h"

#include <cmath>

#include "asvnav/core/rotation.h"

namespace asvnav::filter {

using S = StateID;

ProcessModel::ProcessModel(const vessel::VesselParams& params, const EkfOptions& o)
    : model_(params, vessel::DiscreteModel::Options{o.Ts_s, true, true, o.midpoint_kinematics}) {
  const double Ts = o.Ts_s;
  q_.setZero();
  q_.segment<3>(S::kPos).setConstant(o.pos_noise_m_per_sqrt_s * o.pos_noise_m_per_sqrt_s * Ts);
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
  gm(S::kLinModelError, 3, o.model_error_accel_sigma_m_s2, o.model_error_accel_time_s);
  gm(S::kAngModelError, 2, o.model_error_roll_pitch_sigma_rad_s2, o.model_error_roll_pitch_time_s);
  gm(S::kAngModelError + 2, 1, o.model_error_yaw_sigma_rad_s2, o.model_error_yaw_time_s);
  q_(S::kHeaveRef) = o.heave_reference_rw_m_per_sqrt_s * o.heave_reference_rw_m_per_sqrt_s * Ts;
  structured_ = check_structure();
}

void ProcessModel::step(const StateVector& x, const vessel::ThrusterInput& u, StateVector& x_next,
                        StateCov* F) const {
  const double zr = x(S::kHeaveRef);
  vessel::ModelVector xm = x.head<kModelStates>();
  xm(2) -= zr; // the heave restoring acts on the displacement from the equilibrium
  vessel::ModelVector xm_next;
  if (F) {
    vessel::ModelJacobian Fm;
    model_.step_with_jacobian(xm, u, xm_next, Fm);
    F->setZero();
    F->topLeftCorner<kModelStates, kModelStates>() = Fm;
    F->block<6, 6>(S::kAcc, S::kModelError).setIdentity();
    (*F)(S::kAcc + 2, S::kHeaveRef) = -Fm(S::kAcc + 2, 2);
    F->bottomRightCorner<kAuxStates, kAuxStates>().diagonal() = aux_;
  } else {
    xm_next = model_.step(xm, u);
  }
  xm_next(2) += zr;
  x_next.head<kModelStates>() = xm_next;
  x_next.segment<6>(S::kAcc) += x.segment<6>(S::kModelError);
  x_next.tail<kAuxStates>() = aux_.cwiseProduct(x.tail<kAuxStates>());
}

namespace {

// F_m X for the block pattern of thesis eq. 5.6 (checked in the constructor), with the
// midpoint kinematics' Fpd, Fad (zero for the Euler step):
//   [ I  Fpa Fpv 0   Fpd 0  ]   rows eta_p (position)
//   [ 0  Faa 0   Faw 0   Fad]   rows eta_a (attitude)
//   [ 0  0   I   0   TsI 0 ]   rows nu_v
//   [ 0  0   0   I   0  TsI]   rows nu_w
//   [      Fd (6x12)   0 0 ]   rows nu_dot
template <int N>
void apply_structured(const vessel::ModelJacobian& F, const Eigen::Matrix<double, 18, N>& X,
                      Eigen::Matrix<double, 18, N>& out, double Ts) {
  out.template middleRows<3>(0) = X.template middleRows<3>(0);
  out.template middleRows<3>(0).noalias() += F.block<3, 3>(0, 3) * X.template middleRows<3>(3);
  out.template middleRows<3>(0).noalias() += F.block<3, 3>(0, 6) * X.template middleRows<3>(6);
  out.template middleRows<3>(0).noalias() += F.block<3, 3>(0, 12) * X.template middleRows<3>(12);
  out.template middleRows<3>(3).noalias() = F.block<3, 3>(3, 3) * X.template middleRows<3>(3);
  out.template middleRows<3>(3).noalias() += F.block<3, 3>(3, 9) * X.template middleRows<3>(9);
  out.template middleRows<3>(3).noalias() += F.block<3, 3>(3, 15) * X.template middleRows<3>(15);
  out.template middleRows<6>(6) = X.template middleRows<6>(6) + Ts * X.template middleRows<6>(12);
  out.template middleRows<6>(12).noalias() = F.block<6, 12>(12, 0) * X.template topRows<12>();
}

} // namespace

bool ProcessModel::check_structure() const {
  // Evaluate the vessel Jacobian at a generic state and verify the pattern assumed by
  // apply_structured; otherwise predict() falls back to dense products.
  vessel::ModelVector x;
  for (int i = 0; i < kModelStates; ++i)
    x(i) = 0.1 + 0.03 * i;
  vessel::ModelVector xn;
  vessel::ModelJacobian F;
  model_.step_with_jacobian(x, vessel::ThrusterInput{30.0, 0.3}, xn, F);
  vessel::ModelJacobian E = vessel::ModelJacobian::Zero();
  E.block<3, 3>(0, 0).setIdentity();
  E.block<3, 3>(0, 3) = F.block<3, 3>(0, 3);
  E.block<3, 3>(0, 6) = F.block<3, 3>(0, 6);
  E.block<3, 3>(0, 12) = F.block<3, 3>(0, 12);
  E.block<3, 3>(3, 15) = F.block<3, 3>(3, 15);
  E.block<3, 3>(3, 3) = F.block<3, 3>(3, 3);
  E.block<3, 3>(3, 9) = F.block<3, 3>(3, 9);
  E.block<6, 6>(6, 6).setIdentity();
  E.block<6, 6>(6, 12) = model_.Ts() * Eigen::Matrix<double, 6, 6>::Identity();
  E.block<6, 12>(12, 0) = F.block<6, 12>(12, 0);
  return F == E;
}

namespace {

// Y = F X for the whole state: the vessel rows through Fm (structured or dense), plus the
// model-error and heave-equilibrium columns of the nu_dot rows; the auxiliary rows are scaled.
template <int N>
void apply_F(const vessel::ModelJacobian& Fm, bool structured, double Ts,
             const Eigen::Matrix<double, kAuxStates, 1>& aux,
             const Eigen::Matrix<double, kStateDim, N>& X, Eigen::Matrix<double, kStateDim, N>& Y) {
  constexpr int M = kModelStates;
  if (structured) {
    Eigen::Matrix<double, M, N> Ym;
    apply_structured<N>(Fm, X.template topRows<M>(), Ym, Ts);
    Y.template topRows<M>() = Ym;
  } else {
    Y.template topRows<M>().noalias() = Fm * X.template topRows<M>();
  }
  Y.template middleRows<6>(S::kAcc) += X.template middleRows<6>(S::kModelError);
  Y.row(S::kAcc + 2) -= Fm(S::kAcc + 2, 2) * X.row(S::kHeaveRef);
  Y.template bottomRows<kAuxStates>() = aux.asDiagonal() * X.template bottomRows<kAuxStates>();
}

} // namespace

void ProcessModel::predict(StateVector& x, StateCov& P, const vessel::ThrusterInput& u) const {
  constexpr int M = kModelStates;
  const double zr = x(S::kHeaveRef);
  vessel::ModelVector xm = x.head<M>();
  xm(2) -= zr;
  vessel::ModelVector xm_next;
  vessel::ModelJacobian Fm;
  model_.step_with_jacobian(xm, u, xm_next, Fm);
  xm_next(2) += zr;
  const Eigen::Matrix<double, 6, 1> e = x.segment<6>(S::kModelError);
  x.head<M>() = xm_next;
  x.segment<6>(S::kAcc) += e;
  x(S::kYaw) = core::wrap_angle(x(S::kYaw));
  x.tail<kAuxStates>() = aux_.cwiseProduct(x.tail<kAuxStates>());

  // F P F^T = F (F P)^T, the result being symmetric: two applications of F, each using the
  // sparse pattern of Fm (thesis eq. 5.6) and the diagonal transition of the other states.
  StateCov A, B;
  apply_F<kStateDim>(Fm, structured_, model_.Ts(), aux_, P, A);
  B = A.transpose();
  apply_F<kStateDim>(Fm, structured_, model_.Ts(), aux_, B, P);
  P.diagonal() += q_;
}

} // namespace asvnav::filter
