#include "asvnav/vessel/discrete_model.h"

#include <cmath>

#include "asvnav/core/rotation.h"

namespace asvnav::vessel {

namespace {

// T(phi, theta) (eta_dot_att = T omega) and its partial derivatives, from the cosines and sines
// of phi and theta.
void T_and_derivatives(double cf, double sf, double ct, double st, Matrix3d& T, Matrix3d& dTf,
                       Matrix3d& dTt) {
  const double tt = st / ct, sec = 1.0 / ct;
  T << 1, sf * tt, cf * tt, 0, cf, -sf, 0, sf * sec, cf * sec;
  dTf << 0, cf * tt, -sf * tt, 0, -sf, -cf, 0, cf * sec, -sf * sec;
  dTt << 0, sf * sec * sec, cf * sec * sec, 0, 0, 0, 0, sf * st * sec * sec, cf * st * sec * sec;
}

} // namespace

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
  const Vector6d& M = inertia_;
  const double ca = std::cos(alpha_rad), sa = std::sin(alpha_rad);
  ModelVector bv = ModelVector::Zero();
  bv(12) = ca / M(0);
  bv(13) = sa / M(1);
  bv(14) = 0.0;
  bv(15) = -p_.l_z_m * sa / M(3);
  bv(16) = p_.l_z_m * ca / M(4);
  bv(17) = (p_.l_x_m * sa - p_.l_y_m * ca) / M(5);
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
  const double phi = x(3), theta = x(4), psi = x(5);
  const double h = opt_.midpoint_kinematics ? 0.5 * Ts : 0.0;
  // Velocities the kinematic rows integrate: nu (Euler) or nu + Ts/2 nu_dot (midpoint).
  const Vector3d v = x.segment<3>(6) + h * x.segment<3>(12);
  const Vector3d w = x.segment<3>(9) + h * x.segment<3>(15);
  const Vector3d v0 = x.segment<3>(6), w0 = x.segment<3>(9);

  const double cf = std::cos(phi), sf = std::sin(phi);
  const double ct = std::cos(theta), st = std::sin(theta);
  const double cp = std::cos(psi), sp = std::sin(psi);
  if (!(std::abs(theta) < core::kMaxPitchForT))
    core::T_nb(phi, theta); // throws DomainError

  Matrix3d R;
  R << ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp, //
      ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp,  //
      -st, sf * ct, cf * ct;
  const double cn = current_n(0), ce = current_n(1);
  const bool current = cn != 0.0 || ce != 0.0;
  const Vector3d nu_c = cn * R.row(0).transpose() + ce * R.row(1).transpose(); // R^T v_c
  const Vector3d vr = v0 - nu_c; // the velocity through the water
  Matrix3d T, dTf, dTt;
  T_and_derivatives(cf, sf, ct, st, T, dTf, dTt);
  // Attitude: with the midpoint rule, T is also taken at the step's midpoint attitude
  // (phi, theta) + Ts/2 (T omega)_(phi, theta). T's change over the step is second order like
  // nu_dot's, and in waves it does not average out: roll and pitch rates that are correlated
  // (quartering seas) make the yaw of the start-of-step T drift by about Ts/2 p q (1 deg/h in
  // the reference waves), which the gyro bias then absorbs.
  Matrix3d Tm = T, dTfm = dTf, dTtm = dTt;
  Eigen::Matrix2d dmid = Eigen::Matrix2d::Identity(); // d(phi_m, theta_m)/d(phi, theta)
  if (h > 0.0) {
    const Vector3d e0 = T * w0;
    if (!(std::abs(theta + h * e0(1)) < core::kMaxPitchForT))
      core::T_nb(phi, theta + h * e0(1)); // throws DomainError
    const double phm = phi + h * e0(0), thm = theta + h * e0(1);
    T_and_derivatives(std::cos(phm), std::sin(phm), std::cos(thm), std::sin(thm), Tm, dTfm, dTtm);
    dmid.col(0) += h * (dTf * w0).head<2>();
    dmid.col(1) += h * (dTt * w0).head<2>();
  }

  // Eq. 5.6 row 1: eta_k = eta + Ts J(eta) nu.
  x_next.segment<3>(0) = x.segment<3>(0) + Ts * (R * v);
  x_next.segment<3>(3) = x.segment<3>(3) + Ts * (Tm * w);
  // Row 2: nu_k = nu + Ts nu_dot.
  x_next.segment<6>(6) = x.segment<6>(6) + Ts * x.segment<6>(12);
  // Row 3: nu_dot_k = G eta + D(nu) nu + b(alpha) f (eq. 5.8, 5.11), restoring -B*angle and
  // nonlinear surge drag opposing motion (docs/deviations.md); the damping acts on the velocity
  // through the water.
  const double uabs = std::abs(vr(0));
  x_next(12) = -(c.dx + c.dxnl * uabs) * vr(0);
  x_next(13) = -c.dy * vr(1);
  x_next(14) = -c.Bz * x(2) - c.dz * vr(2);
  x_next(15) = -c.Bphi * phi - c.dphi * w0(0);
  x_next(16) = -c.Btheta * theta - c.dtheta * w0(1);
  x_next(17) = -c.dpsi * w0(2);
  x_next.segment<6>(12) += b(u.alpha_rad).segment<6>(12) * u.f_N;
  // The current turns with the body: d/dt nu_c = -omega x nu_c.
  x_next.segment<3>(12) -= w0.cross(nu_c);
  // Coriolis and centripetal terms, M^-1 C(nu_r) nu_r: -(omega x M_v v_r) / M_v for the linear
  // rows, -(omega x I omega + v_r x A v_r) / I for the angular ones (the Munk moment is the
  // added-mass part of the second).
  const Vector3d Mvr = m_lin_.cwiseProduct(vr), Iw = i_rot_.cwiseProduct(w0),
                 Avr = a_lin_.cwiseProduct(vr);
  if (opt_.coriolis) {
    x_next.segment<3>(12) -= w0.cross(Mvr).cwiseQuotient(m_lin_);
    x_next.segment<3>(15) -= (w0.cross(Iw) + vr.cross(Avr)).cwiseQuotient(i_rot_);
  }
  if (opt_.wrap_heading)
    x_next(5) = core::wrap_angle(x_next(5));

  // Jacobian df/dx.
  F.setZero();
  F.block<3, 3>(0, 0).setIdentity();
  // d(R v)/d(phi, theta, psi).
  Matrix3d dRf, dRt, dRp;
  dRf << 0, cf * st * cp + sf * sp, -sf * st * cp + cf * sp, //
      0, cf * st * sp - sf * cp, -sf * st * sp - cf * cp,    //
      0, cf * ct, -sf * ct;
  dRt << -st * cp, sf * ct * cp, cf * ct * cp, //
      -st * sp, sf * ct * sp, cf * ct * sp,    //
      -ct, -sf * st, -cf * st;
  dRp << -ct * sp, -sf * st * sp - cf * cp, -cf * st * sp + sf * cp, //
      ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp,       //
      0, 0, 0;
  F.block<3, 1>(0, 3) = Ts * (dRf * v);
  F.block<3, 1>(0, 4) = Ts * (dRt * v);
  F.block<3, 1>(0, 5) = Ts * (dRp * v);
  F.block<3, 3>(0, 6) = Ts * R;
  F.block<3, 3>(0, 12) = (Ts * h) * R;
  // d(Tm w)/d(phi, theta), through the midpoint attitude; d/d omega also through it.
  Eigen::Matrix<double, 3, 2> dTw;
  dTw.col(0) = Ts * (dTfm * w);
  dTw.col(1) = Ts * (dTtm * w);
  F.block<3, 3>(3, 3).setIdentity();
  F.block<3, 2>(3, 3) += dTw * dmid;
  F.block<3, 3>(3, 9) = Ts * Tm + h * dTw * T.topRows<2>();
  F.block<3, 3>(3, 15) = (Ts * h) * Tm;
  F.block<6, 6>(6, 6).setIdentity();
  F.block<6, 6>(6, 12) = Ts * Matrix6d::Identity();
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
  F.block<3, 3>(12, 6) = Dlv;
  F.block<3, 3>(12, 9) = Dlw;
  F.block<3, 3>(15, 6) = Dav;
  F.block<3, 3>(15, 9) = Daw;
  F(14, 2) = -c.Bz;
  F(15, 3) = -c.Bphi;
  F(16, 4) = -c.Btheta;
  // Through nu_c = R^T v_c: d nu_dot / d nu_c = -(d nu_dot / d v_r) - [omega]x in the linear rows.
  const Matrix3d Gl = -Dlv - core::skew(w0), Ga = -Dav;
  if (current) {
    Matrix3d dnu; // d nu_c / d(phi, theta, psi)
    dnu.col(0) = cn * dRf.row(0).transpose() + ce * dRf.row(1).transpose();
    dnu.col(1) = cn * dRt.row(0).transpose() + ce * dRt.row(1).transpose();
    dnu.col(2) = cn * dRp.row(0).transpose() + ce * dRp.row(1).transpose();
    F.block<3, 3>(12, 3) += Gl * dnu;
    F.block<3, 3>(15, 3) += Ga * dnu;
  }
  if (G) {
    const Eigen::Matrix<double, 3, 2> dc = R.topRows<2>().transpose(); // d nu_c / d v_c
    G->setZero();
    G->block<3, 2>(12, 0) = Gl * dc;
    G->block<3, 2>(15, 0) = Ga * dc;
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
