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
  R << ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp,  //
      ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp,   //
      -st, sf * ct, cf * ct;
  return R;
}

Matrix3d R_nb(const Vector3d& euler) { return R_nb(euler(0), euler(1), euler(2)); }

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
  double w = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  if (w <= -kPi) w += 2.0 * kPi;
  return w;
}

}  // namespace asvnav::core
