#pragma once
// The frames at the ROS boundary (docs/ros.md, "Frames"). Inside asvnav the navigation frame is
// NED {n} and the body frame is FRD {b} (x forward, y starboard, z down; DESIGN.md); ROS uses
// ENU for the map frame and FLU for base_link (REP 103, REP 105). Both changes are fixed
// reflections of the axes, each its own inverse:
//   ENU from NED:  x_e = y_n, y_e = x_n, z_e = -z_n        (kEnuFromNed)
//   FLU from FRD:  x_l = x_b, y_l = -y_b, z_l = -z_b       (kFluFromFrd)
// A vector changes as v' = T v, a covariance as C' = T C T^T, an orientation
// R_ENU_FLU = kEnuFromNed R_nb kFluFromFrd. In ZYX Euler angles this is
//   roll' = roll, pitch' = -pitch, yaw' = pi/2 - yaw,
// whose Jacobian is kEulerEnuFluFromNedFrd = diag(1, -1, -1). Pure functions on Eigen types: no
// ROS header, so the conversion is tested on its own (tests/ros/frames_test.cpp).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace asvnav::rep103 {

using Matrix3d = Eigen::Matrix3d;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector3d = Eigen::Vector3d;

/// ENU axes from NED axes (a symmetric permutation with a sign, its own inverse).
Matrix3d enu_from_ned();
/// FLU axes from FRD axes: diag(1, -1, -1), its own inverse.
Matrix3d flu_from_frd();
/// Jacobian of the ZYX Euler angles (roll, pitch, yaw) of R_ENU_FLU with respect to those of
/// R_nb: diag(1, -1, -1).
Matrix3d euler_enu_flu_from_ned_frd();

/// A vector in {n} (NED) -> the same vector in ENU; also ENU -> NED.
Vector3d enu_from_ned(const Vector3d& v_n);
/// A vector in {b} (FRD) -> the same vector in FLU; also FLU -> FRD.
Vector3d flu_from_frd(const Vector3d& v_b);

/// The orientation of FLU in ENU from R_nb (FRD in NED, v_n = R_nb v_b).
Eigen::Quaterniond orientation_enu_flu(const Matrix3d& R_nb);
/// The same from the ZYX Euler angles (roll, pitch, yaw) of R_nb [rad].
Eigen::Quaterniond orientation_enu_flu_from_euler(const Vector3d& rpy_nb);
/// The inverse: R_nb from the orientation of FLU in ENU.
Matrix3d R_nb_from_enu_flu(const Eigen::Quaterniond& q_enu_flu);

/// ZYX Euler angles (roll, pitch, yaw of R_ENU_FLU) from those of R_nb [rad]: roll' = roll,
/// pitch' = -pitch, yaw' = pi/2 - yaw, yaw' wrapped into (-pi, pi].
Vector3d euler_enu_flu_from_ned_frd(const Vector3d& rpy_nb);

/// C' = T C T^T: the covariance of T x when C is that of x.
Matrix3d transform_covariance(const Matrix3d& T, const Matrix3d& C);
Matrix6d transform_covariance(const Matrix6d& T, const Matrix6d& C);

/// The pose covariance in ROS order (x, y, z, then roll, pitch, yaw about the ENU/FLU axes as
/// ZYX Euler angles, as robot_localization reads it) from asvnav's position covariance in {n}
/// [m^2], its ZYX Euler angle covariance [rad^2] and their cross-covariance (position rows,
/// angle columns): C' = T C T^T with T = blockdiag(enu_from_ned, euler_enu_flu_from_ned_frd).
Matrix6d pose_covariance_enu_flu(const Matrix3d& P_pos_n, const Matrix3d& P_att,
                                 const Matrix3d& P_pos_att = Matrix3d::Zero());

/// The twist covariance in the child frame (FLU): linear then angular velocity, from their
/// covariances in {b} (FRD) [m^2/s^2, rad^2/s^2] and their cross-covariance:
/// T = blockdiag(flu_from_frd, flu_from_frd).
Matrix6d twist_covariance_flu(const Matrix3d& P_v_b, const Matrix3d& P_omega_b,
                              const Matrix3d& P_v_omega = Matrix3d::Zero());

} // namespace asvnav::rep103
