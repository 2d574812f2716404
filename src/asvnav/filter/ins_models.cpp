#include "asvnav/filter/ins_models.h"

#include <cmath>

#include "asvnav/core/rotation.h"

namespace asvnav::filter {

using E = InsErrorID;
using core::skew;

Eigen::Matrix<double, 3, 4> gyro_cross_axis(const Vector3d& w) {
  Eigen::Matrix<double, 3, 4> C = Eigen::Matrix<double, 3, 4>::Zero();
  C(0, 0) = w.y();
  C(1, 1) = w.x();
  C(2, 2) = w.x();
  C(2, 3) = w.y();
  return C;
}

Vector3d InsState::rate(const Vector3d& w_ib) const {
  return w_ib - b_g - k_g * w_ib.z() - gyro_cross_axis(w_ib) * m_g;
}

Eigen::Quaterniond quat_exp(const Vector3d& phi) {
  const double a = phi.norm();
  if (a < 1e-12) // second order: (1, phi / 2), normalised
    return Eigen::Quaterniond(1.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, phi / a));
}

void ins_mechanise(InsState& x, const Vector3d& w_ib, const Vector3d& f, double dt,
                   const Vector3d& g_n, const Vector3d& w_ie_n) {
  const Vector3d w = x.rate(w_ib);
  const Eigen::Quaterniond q_earth = quat_exp(-w_ie_n * dt);
  const Eigen::Quaterniond q_mid = (quat_exp(-0.5 * dt * w_ie_n) * x.q_nb * quat_exp(0.5 * dt * w));
  const Vector3d a_n = q_mid * (f - x.b_a) + g_n - 2.0 * w_ie_n.cross(x.v_n);
  x.q_nb = (q_earth * x.q_nb * quat_exp(w * dt)).normalized();
  const Vector3d v_old = x.v_n;
  x.v_n += a_n * dt;
  x.p_n += 0.5 * (v_old + x.v_n) * dt;
}

InsCov ins_transition(const InsState& x, const Vector3d& w_ib, const Vector3d& f, double dt,
                      const Vector3d& w_ie_n, const Eigen::Matrix2d& F_model, bool model,
                      double gnss_error_rate) {
  const Matrix3d R = x.R_nb();
  const Vector3d w = x.rate(w_ib);
  const Vector3d fb = f - x.b_a;
  InsCov A = InsCov::Zero();
  A.block<3, 3>(E::kPos, E::kVel).setIdentity();
  A.block<3, 3>(E::kVel, E::kVel) = -2.0 * skew(w_ie_n);
  A.block<3, 3>(E::kVel, E::kAtt) = -R * skew(fb);
  A.block<3, 3>(E::kVel, E::kAccelBias) = -R;
  A.block<3, 3>(E::kAtt, E::kAtt) = -skew(w);
  A.block<3, 3>(E::kAtt, E::kGyroBias) = -Matrix3d::Identity();
  A.block<3, 3>(E::kAtt, E::kGyroZColumn) = -w_ib.z() * Matrix3d::Identity();
  A.block<3, 4>(E::kAtt, E::kGyroCross) = -gyro_cross_axis(w_ib);
  if (model) {
    A.block<2, 2>(E::kModelVel, E::kModelVel) = F_model;
    A.block<2, 2>(E::kModelVel, E::kModelAccel) = Eigen::Matrix2d::Identity();
  }
  A.block<3, 3>(E::kGnssError, E::kGnssError) = -gnss_error_rate * Matrix3d::Identity();
  return InsCov::Identity() + A * dt;
}

namespace {
// The nonzero blocks of A dt (ins_transition): Phi = I + A dt.
struct TransitionBlocks {
  Matrix3d vv, vth, va, thth;
  Eigen::Matrix<double, 3, 4> thm; // attitude from the gyro's cross-axis errors
  Eigen::Matrix2d mm;
  double dt, wz_dt, ma, ee; // ee: the GNSS error's diagonal, 1 - dt / tau
};
TransitionBlocks transition_blocks(const InsState& x, const Vector3d& w_ib, const Vector3d& f,
                                   double dt, const Vector3d& w_ie_n,
                                   const Eigen::Matrix2d& F_model, bool model,
                                   double gnss_error_rate) {
  const Matrix3d R = x.R_nb();
  TransitionBlocks b;
  b.vv = -2.0 * dt * skew(w_ie_n);
  b.vth = -dt * R * skew(f - x.b_a);
  b.va = -dt * R;
  b.thth = -dt * skew(x.rate(w_ib));
  b.thm = -dt * gyro_cross_axis(w_ib);
  b.mm = model ? Eigen::Matrix2d(dt * F_model) : Eigen::Matrix2d::Zero();
  b.dt = dt;
  b.wz_dt = w_ib.z() * dt;
  b.ma = model ? dt : 0.0;
  b.ee = 1.0 - gnss_error_rate * dt;
  return b;
}
// M <- M Phi^T by column blocks, for any number of rows. Each uses the columns of M, which are
// still M's own until the new ones are complete: the position columns are written last.
template <int Rows>
void times_transition_transpose(Eigen::Matrix<double, Rows, kInsErrorDim>& M,
                                const TransitionBlocks& b) {
  const Eigen::Matrix<double, Rows, 3> Cv =
      M.template middleCols<3>(E::kVel) + M.template middleCols<3>(E::kVel) * b.vv.transpose() +
      M.template middleCols<3>(E::kAtt) * b.vth.transpose() +
      M.template middleCols<3>(E::kAccelBias) * b.va.transpose();
  const Eigen::Matrix<double, Rows, 3> Cth =
      M.template middleCols<3>(E::kAtt) + M.template middleCols<3>(E::kAtt) * b.thth.transpose() -
      b.dt * M.template middleCols<3>(E::kGyroBias) -
      b.wz_dt * M.template middleCols<3>(E::kGyroZColumn) +
      M.template middleCols<4>(E::kGyroCross) * b.thm.transpose();
  const Eigen::Matrix<double, Rows, 2> Cm =
      M.template middleCols<2>(E::kModelVel) +
      M.template middleCols<2>(E::kModelVel) * b.mm.transpose() +
      b.ma * M.template middleCols<2>(E::kModelAccel);
  M.template middleCols<3>(E::kPos) += b.dt * M.template middleCols<3>(E::kVel);
  M.template middleCols<3>(E::kVel) = Cv;
  M.template middleCols<3>(E::kAtt) = Cth;
  M.template middleCols<2>(E::kModelVel) = Cm;
  if (b.ee != 1.0)
    M.template middleCols<3>(E::kGnssError) *= b.ee;
}

// The states Phi moves other than by a scalar: position, velocity, attitude (0-8) and the
// model's velocity; the others are random walks or constants, and the GNSS error is scaled.
constexpr int kMoved = 11;
} // namespace

void ins_propagate_covariance(InsCov& P, const InsState& x, const Vector3d& w_ib, const Vector3d& f,
                              double dt, const Vector3d& w_ie_n, const Eigen::Matrix2d& F_model,
                              bool model, double gnss_error_rate) {
  static_assert(E::kPos == 0 && E::kVel == 3 && E::kAtt == 6,
                "the moved states 0-8 are contiguous");
  const TransitionBlocks b =
      transition_blocks(x, w_ib, f, dt, w_ie_n, F_model, model, gnss_error_rate);
  // P' = Phi P Phi^T. Its entries among the other states are P's own (times the GNSS error's
  // scale), so only its columns of the moved states are formed: K = P Phi^T on those columns,
  // by column blocks (P's columns are contiguous), then Phi K on K's moved rows, by row blocks;
  // the moved rows of P' are K's transpose.
  Eigen::Matrix<double, kInsErrorDim, kMoved> K;
  // (lazyProduct: products with an inner size of 2 to 4 are best formed coefficient by
  // coefficient.)
  K.middleCols<3>(0) = P.middleCols<3>(E::kPos) + b.dt * P.middleCols<3>(E::kVel);
  K.middleCols<3>(3) = P.middleCols<3>(E::kVel);
  K.middleCols<3>(3).noalias() += P.middleCols<3>(E::kVel).lazyProduct(b.vv.transpose());
  K.middleCols<3>(3).noalias() += P.middleCols<3>(E::kAtt).lazyProduct(b.vth.transpose());
  K.middleCols<3>(3).noalias() += P.middleCols<3>(E::kAccelBias).lazyProduct(b.va.transpose());
  K.middleCols<3>(6) = P.middleCols<3>(E::kAtt) - b.dt * P.middleCols<3>(E::kGyroBias) -
                       b.wz_dt * P.middleCols<3>(E::kGyroZColumn);
  K.middleCols<3>(6).noalias() += P.middleCols<3>(E::kAtt).lazyProduct(b.thth.transpose());
  K.middleCols<3>(6).noalias() += P.middleCols<4>(E::kGyroCross).lazyProduct(b.thm.transpose());
  K.middleCols<2>(9) = P.middleCols<2>(E::kModelVel) + b.ma * P.middleCols<2>(E::kModelAccel);
  K.middleCols<2>(9).noalias() += P.middleCols<2>(E::kModelVel).lazyProduct(b.mm.transpose());
  // Phi K on the moved rows (each from K's rows before this step) and the GNSS error's rows.
  const Eigen::Matrix<double, 3, kMoved> Kv =
      K.middleRows<3>(E::kVel) + b.vv * K.middleRows<3>(E::kVel) +
      b.vth * K.middleRows<3>(E::kAtt) + b.va * K.middleRows<3>(E::kAccelBias);
  const Eigen::Matrix<double, 3, kMoved> Kth =
      K.middleRows<3>(E::kAtt) + b.thth * K.middleRows<3>(E::kAtt) -
      b.dt * K.middleRows<3>(E::kGyroBias) - b.wz_dt * K.middleRows<3>(E::kGyroZColumn) +
      b.thm * K.middleRows<4>(E::kGyroCross);
  const Eigen::Matrix<double, 2, kMoved> Km = K.middleRows<2>(E::kModelVel) +
                                              b.mm * K.middleRows<2>(E::kModelVel) +
                                              b.ma * K.middleRows<2>(E::kModelAccel);
  K.middleRows<3>(E::kPos) += b.dt * K.middleRows<3>(E::kVel);
  K.middleRows<3>(E::kVel) = Kv;
  K.middleRows<3>(E::kAtt) = Kth;
  K.middleRows<2>(E::kModelVel) = Km;
  if (b.ee != 1.0) // the GNSS error's states, when they are in
    K.middleRows<3>(E::kGnssError) *= b.ee;
  // K's moved-by-moved block is symmetric up to rounding: average it, so P stays symmetric.
  Eigen::Matrix<double, kMoved, kMoved> D;
  D.topRows<9>() = K.topRows<9>();
  D.bottomRows<2>() = K.middleRows<2>(E::kModelVel);
  D = (0.5 * (D + D.transpose())).eval();
  K.topRows<9>() = D.topRows<9>();
  K.middleRows<2>(E::kModelVel) = D.bottomRows<2>();
  if (b.ee != 1.0) {
    P.middleRows<3>(E::kGnssError) *= b.ee;
    P.middleCols<3>(E::kGnssError) *= b.ee;
  }
  P.middleRows<9>(E::kPos) = K.leftCols<9>().transpose();
  P.middleRows<2>(E::kModelVel) = K.rightCols<2>().transpose();
  P.middleCols<9>(E::kPos) = K.leftCols<9>();
  P.middleCols<2>(E::kModelVel) = K.rightCols<2>();
}

void ins_times_transition_transpose(InsCov& C, const InsState& x, const Vector3d& w_ib,
                                    const Vector3d& f, double dt, const Vector3d& w_ie_n,
                                    const Eigen::Matrix2d& F_model, bool model,
                                    double gnss_error_rate) {
  times_transition_transpose(
      C, transition_blocks(x, w_ib, f, dt, w_ie_n, F_model, model, gnss_error_rate));
}

Eigen::Matrix2d ins_model_jacobian(const vessel::VesselParams& p, const Vector2d& nu_m) {
  Eigen::Matrix2d F = Eigen::Matrix2d::Zero();
  F(0, 0) = -(p.d_x_per_s + 2.0 * p.d_x_nl_per_m * std::abs(nu_m(0)));
  F(1, 1) = -p.d_y_per_s;
  return F;
}

InsErrorVector ins_process_noise(const InsNoise& q, double dt) {
  InsErrorVector d = InsErrorVector::Zero();
  d.segment<3>(E::kPos).setZero();
  d.segment<3>(E::kVel).setConstant(q.q_a * q.q_a * dt);
  d.segment<3>(E::kAtt).setConstant(q.q_g * q.q_g * dt);
  d.segment<3>(E::kGyroBias).setConstant(q.q_bg * q.q_bg * dt);
  d.segment<3>(E::kAccelBias).setConstant(q.q_ba * q.q_ba * dt);
  d.segment<2>(E::kCurrent).setConstant(q.q_c * q.q_c * dt);
  d.segment<2>(E::kModelVel).setConstant(q.q_m * q.q_m * dt);
  d.segment<2>(E::kModelAccel).setConstant(q.q_am * q.q_am * dt);
  d.segment<2>(E::kGnssError).setConstant(q.q_eh * q.q_eh * dt);
  d(E::kGnssError + 2) = q.q_ev * q.q_ev * dt;
  return d;
}

InsCov ins_inject(InsState& x, const InsErrorVector& dx) {
  x.p_n += dx.segment<3>(E::kPos);
  x.v_n += dx.segment<3>(E::kVel);
  const Vector3d dth = dx.segment<3>(E::kAtt);
  x.q_nb = (x.q_nb * quat_exp(dth)).normalized();
  x.b_g += dx.segment<3>(E::kGyroBias);
  x.b_a += dx.segment<3>(E::kAccelBias);
  x.c_n += dx.segment<2>(E::kCurrent);
  x.nu_m += dx.segment<2>(E::kModelVel);
  x.a_m += dx.segment<2>(E::kModelAccel);
  x.k_g += dx.segment<3>(E::kGyroZColumn);
  x.m_g += dx.segment<4>(E::kGyroCross);
  x.e_g += dx.segment<3>(E::kGnssError);
  InsCov G = InsCov::Identity();
  G.block<3, 3>(E::kAtt, E::kAtt) -= skew(0.5 * dth);
  return G;
}

// With R = R_hat Exp(dtheta) ~ R_hat (I + [dtheta x]):
//   R a   ~ R_hat a - R_hat [a x] dtheta,
//   R^T b ~ R_hat^T b + [(R_hat^T b) x] dtheta.

void ins_decay_gnss_error(InsState& x, double dt, double gnss_error_rate) {
  x.e_g *= 1.0 - gnss_error_rate * dt;
}

Vector3d ins_h_position(const InsState& x, const Vector3d& l_b, InsJacobian<3>* H,
                        const Vector3d& s) {
  const Matrix3d R = x.R_nb();
  if (H) {
    H->setZero();
    H->block<3, 3>(0, E::kPos).setIdentity();
    H->block<3, 3>(0, E::kAtt) = -R * skew(l_b);
    H->block<3, 3>(0, E::kGnssError) = s.asDiagonal();
  }
  return x.p_n + R * l_b + s.cwiseProduct(x.e_g);
}

Vector2d ins_h_velocity(const InsState& x, const Vector3d& l_b, const Vector3d& w_ib,
                        InsJacobian<2>* H) {
  const Matrix3d R = x.R_nb();
  const Vector3d w = x.rate(w_ib);
  const Vector3d wl = w.cross(l_b);
  if (H) {
    H->setZero();
    H->block<2, 3>(0, E::kVel).setIdentity();
    H->block<2, 3>(0, E::kAtt) = (-R * skew(wl)).topRows<2>();
    // d(w x l)/d(b_g) = -d(w)/d(b_g) x l = [l x]
    H->block<2, 3>(0, E::kGyroBias) = (R * skew(l_b)).topRows<2>();
    H->block<2, 3>(0, E::kGyroZColumn) = w_ib.z() * H->block<2, 3>(0, E::kGyroBias);
    H->block<2, 4>(0, E::kGyroCross) = H->block<2, 3>(0, E::kGyroBias) * gyro_cross_axis(w_ib);
  }
  return (x.v_n + R * wl).head<2>();
}

double ins_h_heading(const InsState& x, InsJacobian<1>* H) {
  const Matrix3d R = x.R_nb();
  const double c = R(0, 0), s = R(1, 0);
  if (H) {
    // d(R e1) = -R [e1 x] dtheta; dpsi = (c ds - s dc) / (c^2 + s^2).
    const Matrix3d D = -R * skew(Vector3d::UnitX());
    H->setZero();
    H->block<1, 3>(0, E::kAtt) = (c * D.row(1) - s * D.row(0)) / (c * c + s * s);
  }
  return std::atan2(s, c);
}

namespace {

// The inclinometer's angles phi = atan2(-f_y, -f_z), theta = atan2(f_x, |f_yz|) of a specific
// force and, if d is given, their gradients over f.
Vector2d specific_force_angles(const Vector3d& f, Eigen::Matrix<double, 2, 3>* d) {
  const double fy2z2 = f.y() * f.y() + f.z() * f.z();
  const double n = std::sqrt(fy2z2);
  if (d) {
    const double r2 = f.x() * f.x() + fy2z2;
    d->row(0) << 0.0, f.z() / fy2z2, -f.y() / fy2z2;
    d->row(1) << n / r2, -f.x() * f.y() / (n * r2), -f.x() * f.z() / (n * r2);
  }
  return {std::atan2(-f.y(), -f.z()), std::atan2(f.x(), n)};
}

} // namespace

Vector2d ins_h_inclinometer(const InsState& x, const Vector3d& w_ib, double g, InsJacobian<2>* H) {
  const Matrix3d R = x.R_nb();
  const Vector3d w = x.rate(w_ib);
  const Vector3d v_b = R.transpose() * x.v_n;
  const Vector3d g_b = R.transpose() * Vector3d(0.0, 0.0, g);
  const Vector3d f = w.cross(v_b) - g_b;
  if (!H)
    return specific_force_angles(f, nullptr);
  Eigen::Matrix<double, 2, 3> dang;
  const Vector2d a = specific_force_angles(f, &dang);
  // f's Jacobian over (dv, dtheta, db_g).
  H->setZero();
  H->block<2, 3>(0, E::kVel) = dang * skew(w) * R.transpose();
  H->block<2, 3>(0, E::kAtt) = dang * (skew(w) * skew(v_b) - skew(g_b));
  H->block<2, 3>(0, E::kGyroBias) = dang * skew(v_b);
  H->block<2, 3>(0, E::kGyroZColumn) = w_ib.z() * H->block<2, 3>(0, E::kGyroBias);
  H->block<2, 4>(0, E::kGyroCross) = H->block<2, 3>(0, E::kGyroBias) * gyro_cross_axis(w_ib);
  return a;
}

Vector2d ins_h_model_velocity(const InsState& x, const Vector3d& l_imu, const Vector3d& w_ib,
                              InsJacobian<2>* H) {
  const Matrix3d R = x.R_nb();
  const Vector3d w = x.rate(w_ib);
  const Vector3d v_r = x.v_n - Vector3d(x.c_n(0), x.c_n(1), 0.0); // through the water
  const Vector3d v_b = R.transpose() * v_r - w.cross(l_imu);
  if (H) {
    H->setZero();
    H->block<2, 3>(0, E::kVel) = R.transpose().topRows<2>();
    H->block<2, 3>(0, E::kAtt) = skew(R.transpose() * v_r).topRows<2>();
    // -(w_hat - db_g) x l = -w_hat x l - l x db_g
    H->block<2, 3>(0, E::kGyroBias) = -skew(l_imu).topRows<2>();
    H->block<2, 3>(0, E::kGyroZColumn) = w_ib.z() * H->block<2, 3>(0, E::kGyroBias);
    H->block<2, 4>(0, E::kGyroCross) = H->block<2, 3>(0, E::kGyroBias) * gyro_cross_axis(w_ib);
    H->block<2, 2>(0, E::kCurrent) = -R.transpose().topLeftCorner<2, 2>();
    H->block<2, 2>(0, E::kModelVel) = -Eigen::Matrix2d::Identity();
  }
  return v_b.head<2>() - x.nu_m;
}

Vector2d ins_h_inclinometer_accel(const InsState& x, const Vector3d& f, InsJacobian<2>* H) {
  if (!H)
    return specific_force_angles(f - x.b_a, nullptr);
  Eigen::Matrix<double, 2, 3> dang;
  const Vector2d a = specific_force_angles(f - x.b_a, &dang);
  H->setZero();
  H->block<2, 3>(0, E::kAccelBias) = -dang;
  return a;
}

} // namespace asvnav::filter
