#include "asvnav/core/rotation.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "asvnav/core/error.h"
#include "asvnav/core/units.h"

namespace asvnav::core {

Matrix3d R_x(double phi) {
  const double c = std::cos(phi), s = std::sin(phi);
  Matrix3d R;
  R << 1, 0, 0, 0, c, -s, 0, s, c;
  return R;
}

Matrix3d R_y(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Matrix3d R;
  R << c, 0, s, 0, 1, 0, -s, 0, c;
  return R;
}

Matrix3d R_z(double psi) {
  const double c = std::cos(psi), s = std::sin(psi);
  Matrix3d R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

Matrix3d R_nb(double phi, double theta, double psi) {
  // Closed form of R_z R_y R_x (thesis eq. 2.6), cheaper than three products.
  const double cf = std::cos(phi), sf = std::sin(phi);
  const double ct = std::cos(theta), st = std::sin(theta);
  const double cp = std::cos(psi), sp = std::sin(psi);
  Matrix3d R;
  R << ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp, //
      ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp,  //
      -st, sf * ct, cf * ct;
  return R;
}

Matrix3d R_nb(const Vector3d& euler) {
  return R_nb(euler(0), euler(1), euler(2));
}

Matrix3d T_nb(double phi, double theta) {
  if (!(std::abs(theta) < kMaxPitchForT)) {
    throw DomainError("T_nb: pitch " + std::to_string(rad2deg(theta)) +
                      " deg is at the Euler-angle singularity (|pitch| = 90 deg)");
  }
  const double cf = std::cos(phi), sf = std::sin(phi);
  const double ct = std::cos(theta), tt = std::tan(theta);
  Matrix3d T;
  T << 1, sf * tt, cf * tt, 0, cf, -sf, 0, sf / ct, cf / ct;
  return T;
}

void R_nb_derivatives(double phi, double theta, double psi, Matrix3d& dR_dphi, Matrix3d& dR_dtheta,
                      Matrix3d& dR_dpsi) {
  const double cf = std::cos(phi), sf = std::sin(phi);
  const double ct = std::cos(theta), st = std::sin(theta);
  const double cp = std::cos(psi), sp = std::sin(psi);
  dR_dphi << 0, cf * st * cp + sf * sp, -sf * st * cp + cf * sp, //
      0, cf * st * sp - sf * cp, -sf * st * sp - cf * cp,        //
      0, cf * ct, -sf * ct;
  dR_dtheta << -st * cp, sf * ct * cp, cf * ct * cp, //
      -st * sp, sf * ct * sp, cf * ct * sp,          //
      -ct, -sf * st, -cf * st;
  dR_dpsi << -ct * sp, -sf * st * sp - cf * cp, -cf * st * sp + sf * cp, //
      ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp,           //
      0, 0, 0;
}

void T_nb_derivatives(double phi, double theta, Matrix3d& dT_dphi, Matrix3d& dT_dtheta) {
  const double cf = std::cos(phi), sf = std::sin(phi);
  const double ct = std::cos(theta), st = std::sin(theta);
  const double tt = st / ct, sec = 1.0 / ct;
  dT_dphi << 0, cf * tt, -sf * tt, 0, -sf, -cf, 0, cf * sec, -sf * sec;
  dT_dtheta << 0, sf * sec * sec, cf * sec * sec, 0, 0, 0, 0, sf * st * sec * sec,
      cf * st * sec * sec;
}

Matrix6d J(const Vector6d& eta) {
  Matrix6d Jm = Matrix6d::Zero();
  Jm.topLeftCorner<3, 3>() = R_nb(eta(3), eta(4), eta(5));
  Jm.bottomRightCorner<3, 3>() = T_nb(eta(3), eta(4));
  return Jm;
}

Vector3d euler_from_R(const Matrix3d& R) {
  const double theta = -std::asin(std::clamp(R(2, 0), -1.0, 1.0));
  const double phi = std::atan2(R(2, 1), R(2, 2));
  const double psi = std::atan2(R(1, 0), R(0, 0));
  return {wrap_angle(phi), theta, wrap_angle(psi)};
}

Matrix3d skew(const Vector3d& a) {
  Matrix3d S;
  S << 0, -a(2), a(1), a(2), 0, -a(0), -a(1), a(0), 0;
  return S;
}

double wrap_angle_outside(double a) {
  double w = std::remainder(a, 2.0 * kPi); // in [-pi, pi]
  if (w <= -kPi)
    w += 2.0 * kPi;
  return w;
}

} // namespace asvnav::core
