#include "frames.h"

#include <cmath>
#include <numbers>

#include "asvnav/core/rotation.h"

namespace asvnav::rep103 {

namespace {

Matrix6d block_diagonal(const Matrix3d& a, const Matrix3d& b) {
  Matrix6d m = Matrix6d::Zero();
  m.topLeftCorner<3, 3>() = a;
  m.bottomRightCorner<3, 3>() = b;
  return m;
}

Matrix6d joint(const Matrix3d& a, const Matrix3d& b, const Matrix3d& ab) {
  Matrix6d m = block_diagonal(a, b);
  m.topRightCorner<3, 3>() = ab;
  m.bottomLeftCorner<3, 3>() = ab.transpose();
  return m;
}

} // namespace

Matrix3d enu_from_ned() {
  Matrix3d T;
  T << 0, 1, 0, //
      1, 0, 0,  //
      0, 0, -1;
  return T;
}

Matrix3d flu_from_frd() {
  return Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
}

Matrix3d euler_enu_flu_from_ned_frd() {
  return Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
}

Vector3d enu_from_ned(const Vector3d& v_n) {
  return enu_from_ned() * v_n;
}

Vector3d flu_from_frd(const Vector3d& v_b) {
  return flu_from_frd() * v_b;
}

Eigen::Quaterniond orientation_enu_flu(const Matrix3d& R_nb) {
  Eigen::Quaterniond q(enu_from_ned() * R_nb * flu_from_frd());
  q.normalize();
  return q;
}

Eigen::Quaterniond orientation_enu_flu_from_euler(const Vector3d& rpy_nb) {
  return orientation_enu_flu(core::R_nb(rpy_nb));
}

Matrix3d R_nb_from_enu_flu(const Eigen::Quaterniond& q_enu_flu) {
  return enu_from_ned() * q_enu_flu.normalized().toRotationMatrix() * flu_from_frd();
}

Vector3d euler_enu_flu_from_ned_frd(const Vector3d& rpy_nb) {
  const double pi = std::numbers::pi;
  double yaw = pi / 2 - rpy_nb(2);
  yaw = std::remainder(yaw, 2 * pi); // [-pi, pi]
  if (yaw <= -pi)
    yaw += 2 * pi;
  return {rpy_nb(0), -rpy_nb(1), yaw};
}

Matrix3d transform_covariance(const Matrix3d& T, const Matrix3d& C) {
  return T * C * T.transpose();
}

Matrix6d transform_covariance(const Matrix6d& T, const Matrix6d& C) {
  return T * C * T.transpose();
}

Matrix6d pose_covariance_enu_flu(const Matrix3d& P_pos_n, const Matrix3d& P_att,
                                 const Matrix3d& P_pos_att) {
  return transform_covariance(block_diagonal(enu_from_ned(), euler_enu_flu_from_ned_frd()),
                              joint(P_pos_n, P_att, P_pos_att));
}

Matrix6d twist_covariance_flu(const Matrix3d& P_v_b, const Matrix3d& P_omega_b,
                              const Matrix3d& P_v_omega) {
  return transform_covariance(block_diagonal(flu_from_frd(), flu_from_frd()),
                              joint(P_v_b, P_omega_b, P_v_omega));
}

} // namespace asvnav::rep103
