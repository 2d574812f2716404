#pragma once
// Rotations of thesis ch. 2: ZYX Euler angles, R_nb, T_nb and the 6-DOF J.
#include "asvnav/core/types.h"
#include "asvnav/core/units.h"

namespace asvnav::core {

/// Elementary rotation about x by phi [rad] (thesis eq. 2.5).
Matrix3d R_x(double phi);
/// Elementary rotation about y by theta [rad] (thesis eq. 2.5).
Matrix3d R_y(double theta);
/// Elementary rotation about z by psi [rad] (thesis eq. 2.5).
Matrix3d R_z(double psi);

/// Body -> NED rotation R_nb = R_z(psi) R_y(theta) R_x(phi), v_n = R_nb v_b (thesis eq. 2.6).
Matrix3d R_nb(double phi, double theta, double psi);
/// R_nb from the attitude part (phi, theta, psi) of a vector.
Matrix3d R_nb(const Vector3d& euler);

/// Pitch magnitude [rad] beyond which T_nb is refused: cos(theta) < 1e-6 would amplify
/// errors by 1e6.
inline constexpr double kMaxPitchForT = 1.5707953267948966; // pi/2 - 1e-6

/// Angular-velocity transform T_nb, Euler rates = T_nb * omega_b (thesis eq. 2.9).
/// Throws asvnav::DomainError when |theta| is within 1e-6 rad of 90 deg (gimbal lock).
Matrix3d T_nb(double phi, double theta);

/// The partial derivatives of R_nb(phi, theta, psi) by each angle, element by element (from
/// the closed form of thesis eq. 2.6).
void R_nb_derivatives(double phi, double theta, double psi, Matrix3d& dR_dphi, Matrix3d& dR_dtheta,
                      Matrix3d& dR_dpsi);

/// The partial derivatives of T_nb(phi, theta) by phi and theta (thesis eq. 2.9). No check of
/// the singularity: call T_nb first where the pitch may reach 90 deg.
void T_nb_derivatives(double phi, double theta, Matrix3d& dT_dphi, Matrix3d& dT_dtheta);

/// 6-DOF kinematic transform J(eta) = diag(R_nb, T_nb), eta_dot = J nu (thesis eq. 2.10).
Matrix6d J(const Vector6d& eta);

/// ZYX Euler angles (phi, theta, psi) [rad] of a rotation matrix; psi and phi in (-pi, pi],
/// theta in [-pi/2, pi/2].
Vector3d euler_from_R(const Matrix3d& R);

/// Skew-symmetric matrix S(a) with S(a) b = a x b.
Matrix3d skew(const Vector3d& a);

/// Wraps an angle [rad] into (-pi, pi] (std::remainder by 2 pi, then -pi to pi).
double wrap_angle_outside(double a);
/// Wraps an angle [rad] into (-pi, pi]. Angles already there, nearly all, return as they are,
/// which is what wrap_angle_outside gives them, without its call to std::remainder.
inline double wrap_angle(double a) {
  return a > -kPi && a <= kPi ? a : wrap_angle_outside(a);
}

} // namespace asvnav::core
