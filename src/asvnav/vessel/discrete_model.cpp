#include "asvnav/vessel/discrete_model.h"

#include <cmath>

#include "asvnav/core/rotation.h"

namespace asvnav::vessel {

using M = ModelID;

DiscreteModel::Coeffs DiscreteModel::coeffs(const VesselParams& p, bool heave) {
  Coeffs c{};
  c.dx = p.d_x_per_s;
  c.dxnl = p.d_x_nl_per_m;
  c.dy = p.d_y_per_s;
  c.dz = heave ? p.heave_d_per_s() : 0.0;
  c.dphi = p.d_phi_per_s;
  c.dtheta = p.d_theta_per_s;
  c.dpsi = p.d_psi_per_s;
  c.Bz = heave ? p.heave_B_per_s2() : 0.0;
  c.Bphi = p.B_phi_per_s2;
  c.Btheta = p.B_theta_per_s2;
  return c;
}

DiscreteModel::DiscreteModel(const VesselParams& p, Options o)
    : p_(p), opt_(o), inertia_(p.total_inertia()), c_(coeffs(p, o.heave_restoring)) {
  m_lin_ = inertia_.head<3>();
  a_lin_ = m_lin_ - Vector3d::Constant(p.mass_kg);
  i_rot_ = inertia_.tail<3>();
}

ModelVector DiscreteModel::b(double alpha_rad) const {
  // Eq. 5.5 with m_x, ..., I_z the total (rigid-body + added) inertia of each axis and the
  // moments of eq. 3.26 (including the -F_x l_y yaw term, zero for l_y = 0).
  const Vector6d& I = inertia_;
  const double ca = std::cos(alpha_rad), sa = std::sin(alpha_rad);
  ModelVector bv = ModelVector::Zero();
  bv(M::kAcc + 0) = ca / I(0);
  bv(M::kAcc + 1) = sa / I(1);
  bv(M::kAcc + 2) = 0.0;
  bv(M::kAngAcc + 0) = -p_.l_z_m * sa / I(3);
  bv(M::kAngAcc + 1) = p_.l_z_m * ca / I(4);
  bv(M::kAngAcc + 2) = (p_.l_x_m * sa - p_.l_y_m * ca) / I(5);
  return bv;
}

void DiscreteModel::step_with_jacobian(const ModelVector& x, const ThrusterInput& u,
                                       ModelVector& x_next, ModelJacobian& F) const {
  step_with_jacobian(x, u, Vector2d::Zero(), x_next, F, nullptr);
}

void DiscreteModel::step_with_jacobian(const ModelVector& x, const ThrusterInput& u,
                                       const Vector2d& current_n, ModelVector& x_next,
                                       ModelJacobian& F, CurrentJacobian* G) const {
  const double Ts = opt_.Ts_s;
  const Coeffs& c = c_;
  const double phi = x(M::kRoll), theta = x(M::kPitch), psi = x(M::kYaw);
  const double h = opt_.midpoint_kinematics ? 0.5 * Ts : 0.0;
  // Velocities the kinematic rows integrate: nu (Euler) or nu + Ts/2 nu_dot (midpoint).
  const Vector3d v0 = x.segment<3>(M::kVel), w0 = x.segment<3>(M::kRate);
  const Vector3d v = v0 + h * x.segment<3>(M::kAcc);
  const Vector3d w = w0 + h * x.segment<3>(M::kAngAcc);

  const Matrix3d T = core::T_nb(phi, theta); // throws DomainError at |theta| = 90 deg
  const Matrix3d R = core::R_nb(phi, theta, psi);
  const double cn = current_n(0), ce = current_n(1);
  const bool current = cn != 0.0 || ce != 0.0;
  const Vector3d nu_c = cn * R.row(0).transpose() + ce * R.row(1).transpose(); // R^T v_c
  const Vector3d vr = v0 - nu_c; // the velocity through the water
  Matrix3d dTf, dTt;
  core::T_nb_derivatives(phi, theta, dTf, dTt);
  // Attitude: with the midpoint rule, T is also taken at the step's midpoint attitude
  // (phi, theta) + Ts/2 (T omega)_(phi, theta). T's change over the step is second order like
  // nu_dot's, and in waves it does not average out: roll and pitch rates that are correlated
  // (quartering seas) make the yaw of the start-of-step T drift by about Ts/2 p q (1 deg/h in
  // the reference waves), which the gyro bias then absorbs.
  Matrix3d Tm = T, dTfm = dTf, dTtm = dTt;
  Eigen::Matrix2d dmid = Eigen::Matrix2d::Identity(); // d(phi_m, theta_m)/d(phi, theta)
  if (h > 0.0) {
    const Vector3d e0 = T * w0;
    const double phm = phi + h * e0(0), thm = theta + h * e0(1);
    Tm = core::T_nb(phm, thm); // throws DomainError
    core::T_nb_derivatives(phm, thm, dTfm, dTtm);
    dmid.col(0) += h * (dTf * w0).head<2>();
    dmid.col(1) += h * (dTt * w0).head<2>();
  }

  // Eq. 5.6 row 1: eta_k = eta + Ts J(eta) nu.
  x_next.segment<3>(M::kPos) = x.segment<3>(M::kPos) + Ts * (R * v);
  x_next.segment<3>(M::kAtt) = x.segment<3>(M::kAtt) + Ts * (Tm * w);
  // Row 2: nu_k = nu + Ts nu_dot.
  x_next.segment<6>(M::kVel) = x.segment<6>(M::kVel) + Ts * x.segment<6>(M::kAcc);
  // Row 3: nu_dot_k = G eta + D(nu) nu + b(alpha) f (eq. 5.8, 5.11), restoring -B*angle and
  // nonlinear surge drag opposing motion (docs/deviations.md); the damping acts on the velocity
  // through the water.
  const double uabs = std::abs(vr(0));
  const double z = x(M::kPos + 2);
  x_next(M::kAcc + 0) = -(c.dx + c.dxnl * uabs) * vr(0);
  x_next(M::kAcc + 1) = -c.dy * vr(1);
  x_next(M::kAcc + 2) = -c.Bz * z - c.dz * vr(2);
  x_next(M::kAngAcc + 0) = -c.Bphi * phi - c.dphi * w0(0);
  x_next(M::kAngAcc + 1) = -c.Btheta * theta - c.dtheta * w0(1);
  x_next(M::kAngAcc + 2) = -c.dpsi * w0(2);
  x_next.segment<6>(M::kAcc) += b(u.alpha_rad).segment<6>(M::kAcc) * u.f_N;
  // The current turns with the body: d/dt nu_c = -omega x nu_c.
  x_next.segment<3>(M::kAcc) -= w0.cross(nu_c);
  // Coriolis and centripetal terms, M^-1 C(nu_r) nu_r: -(omega x M_v v_r) / M_v for the linear
  // rows, -(omega x I omega + v_r x A v_r) / I for the angular ones (the Munk moment is the
  // added-mass part of the second).
  const Vector3d Mvr = m_lin_.cwiseProduct(vr), Iw = i_rot_.cwiseProduct(w0),
                 Avr = a_lin_.cwiseProduct(vr);
  if (opt_.coriolis) {
    x_next.segment<3>(M::kAcc) -= w0.cross(Mvr).cwiseQuotient(m_lin_);
    x_next.segment<3>(M::kAngAcc) -= (w0.cross(Iw) + vr.cross(Avr)).cwiseQuotient(i_rot_);
  }
  if (opt_.wrap_heading)
    x_next(M::kYaw) = core::wrap_angle(x_next(M::kYaw));

  // Jacobian df/dx.
  F.setZero();
  F.block<3, 3>(M::kPos, M::kPos).setIdentity();
  // d(R v)/d(phi, theta, psi).
  Matrix3d dRf, dRt, dRp;
  core::R_nb_derivatives(phi, theta, psi, dRf, dRt, dRp);
  F.block<3, 1>(M::kPos, M::kRoll) = Ts * (dRf * v);
  F.block<3, 1>(M::kPos, M::kPitch) = Ts * (dRt * v);
  F.block<3, 1>(M::kPos, M::kYaw) = Ts * (dRp * v);
  F.block<3, 3>(M::kPos, M::kVel) = Ts * R;
  F.block<3, 3>(M::kPos, M::kAcc) = (Ts * h) * R;
  // d(Tm w)/d(phi, theta), through the midpoint attitude; d/d omega also through it.
  Eigen::Matrix<double, 3, 2> dTw;
  dTw.col(0) = Ts * (dTfm * w);
  dTw.col(1) = Ts * (dTtm * w);
  F.block<3, 3>(M::kAtt, M::kAtt).setIdentity();
  F.block<3, 2>(M::kAtt, M::kRoll) += dTw * dmid;
  F.block<3, 3>(M::kAtt, M::kRate) = Ts * Tm + h * dTw * T.topRows<2>();
  F.block<3, 3>(M::kAtt, M::kAngAcc) = (Ts * h) * Tm;
  F.block<6, 6>(M::kVel, M::kVel).setIdentity();
  F.block<6, 6>(M::kVel, M::kAcc) = Ts * Matrix6d::Identity();
  // The nu_dot rows' derivatives by v_r (= by v, = minus by nu_c) and by omega.
  Matrix3d Dlv = Vector3d(-(c.dx + 2.0 * c.dxnl * uabs), -c.dy, -c.dz).asDiagonal();
  Matrix3d Dlw = core::skew(nu_c), Dav = Matrix3d::Zero();
  Matrix3d Daw = Vector3d(-c.dphi, -c.dtheta, -c.dpsi).asDiagonal();
  if (opt_.coriolis) {
    const Vector3d im = m_lin_.cwiseInverse(), ii = i_rot_.cwiseInverse();
    // d(w x a)/dw = -[a]x, d(w x (M v))/dv = [w]x M, d(w x I w)/dw = [w]x I - [I w]x.
    Dlv -= im.asDiagonal() * core::skew(w0) * m_lin_.asDiagonal();
    Dlw += im.asDiagonal() * core::skew(Mvr);
    Daw -= ii.asDiagonal() * (core::skew(w0) * i_rot_.asDiagonal() - core::skew(Iw));
    Dav -= ii.asDiagonal() * (core::skew(vr) * a_lin_.asDiagonal() - core::skew(Avr));
  }
  F.block<3, 3>(M::kAcc, M::kVel) = Dlv;
  F.block<3, 3>(M::kAcc, M::kRate) = Dlw;
  F.block<3, 3>(M::kAngAcc, M::kVel) = Dav;
  F.block<3, 3>(M::kAngAcc, M::kRate) = Daw;
  F(M::kAcc + 2, M::kPos + 2) = -c.Bz;
  F(M::kAngAcc + 0, M::kRoll) = -c.Bphi;
  F(M::kAngAcc + 1, M::kPitch) = -c.Btheta;
  // Through nu_c = R^T v_c: d nu_dot / d nu_c = -(d nu_dot / d v_r) - [omega]x in the linear rows.
  const Matrix3d Gl = -Dlv - core::skew(w0), Ga = -Dav;
  if (current) {
    Matrix3d dnu; // d nu_c / d(phi, theta, psi)
    dnu.col(0) = cn * dRf.row(0).transpose() + ce * dRf.row(1).transpose();
    dnu.col(1) = cn * dRt.row(0).transpose() + ce * dRt.row(1).transpose();
    dnu.col(2) = cn * dRp.row(0).transpose() + ce * dRp.row(1).transpose();
    F.block<3, 3>(M::kAcc, M::kAtt) += Gl * dnu;
    F.block<3, 3>(M::kAngAcc, M::kAtt) += Ga * dnu;
  }
  if (G) {
    const Eigen::Matrix<double, 3, 2> dc = R.topRows<2>().transpose(); // d nu_c / d v_c
    G->setZero();
    G->block<3, 2>(M::kAcc, 0) = Gl * dc;
    G->block<3, 2>(M::kAngAcc, 0) = Ga * dc;
  }
}

ModelVector DiscreteModel::step(const ModelVector& x, const ThrusterInput& u) const {
  ModelVector xn;
  ModelJacobian F;
  step_with_jacobian(x, u, xn, F);
  return xn;
}

ModelJacobian DiscreteModel::jacobian(const ModelVector& x, const ThrusterInput& u) const {
  ModelVector xn;
  ModelJacobian F;
  step_with_jacobian(x, u, xn, F);
  return F;
}

} // namespace asvnav::vessel
