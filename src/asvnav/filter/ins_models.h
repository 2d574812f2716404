#pragma once
// The strapdown inertial navigation equations of the INS (filter/ins.h) and its error-state
// models, each a free function so that tests check it against its formula and its Jacobian
// against central differences. docs/filter.md, "The strapdown INS", derives them.
//
// Frames: {n} the local NED frame of the GNSS origin (flat Earth: its transport rate, v / R of
// about 1e-6 of the Earth rate for a boat, is left out), {b} the body frame; the nominal
// position and velocity are the IMU's. The error state is
//   dx = [dp (3, {n}), dv (3, {n}), dtheta (3, {b}), db_g (3), db_a (3), dc (2), dnu_m (2),
//         da_m (2), dk_g (3), dm_g (4), de_g (3)],
// dc the water current (north, east, a random walk), nu_m the vessel model's surge and sway
// velocity through the water, integrated by the hull model inside the filter, and a_m the
// model's acceleration bias (a random walk: payload, drag, thrust errors), all three used by
// the model aiding only, and k_g
// the gyro's error per unit of its z rate (its scale factor error on z and the misalignment of
// z into x and y: the column of the gyro's error matrix that a turn excites), m_g the gyro's
// cross-axis errors of its x and y rates (the misalignment of y into x, x into y, and x and y
// into z: what rolling and pitching in waves excites), and e_g the GNSS
// receiver's correlated position error (a first-order Gauss-Markov process per axis, at its
// RTK-fixed size: a fix of another quality sees it scaled by that quality's sigma over the
// fixed one's, docs/filter.md "Correlated GNSS error"), with the attitude error a rotation vector
// on the body side: R_nb = R_hat Exp(dtheta) (a "local" error, Sola 2017, sec. 7). After an update
// the error is moved into the nominal state (inject) and the covariance transformed by the reset
// Jacobian.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "asvnav/core/types.h"
#include "asvnav/vessel/params.h"

namespace asvnav::filter {

inline constexpr int kInsErrorDim = 31;
/// Offsets into the INS error state.
struct InsErrorID {
  enum : int {
    kPos = 0,
    kVel = 3,
    kAtt = 6,
    kGyroBias = 9,
    kAccelBias = 12,
    kCurrent = 15,     ///< water current north, east in {n} [m/s]
    kModelVel = 17,    ///< vessel model's surge, sway through the water [m/s]
    kModelAccel = 19,  ///< vessel model's surge, sway acceleration bias [m/s^2]
    kGyroZColumn = 21, ///< gyro error per unit z rate (scale on z, misalignment into x, y) [-]
    kGyroCross = 24,   ///< gyro cross-axis errors M_xy, M_yx, M_zx, M_zy of the x, y rates [-]
    kGnssError = 28,   ///< GNSS correlated position error at RTK fixed, north, east, down [m]
  };
};
using InsErrorVector = Eigen::Matrix<double, kInsErrorDim, 1>;
using InsCov = Eigen::Matrix<double, kInsErrorDim, kInsErrorDim>;
template <int M> using InsJacobian = Eigen::Matrix<double, M, kInsErrorDim>;

/// The nominal state the mechanisation carries.
struct InsState {
  Vector3d p_n = Vector3d::Zero();                          ///< IMU position in {n} [m]
  Vector3d v_n = Vector3d::Zero();                          ///< IMU velocity in {n} [m/s]
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity(); ///< attitude, v_n = R(q_nb) v_b
  Vector3d b_g = Vector3d::Zero();                          ///< gyro bias [rad/s]
  Vector3d b_a = Vector3d::Zero();                          ///< accelerometer bias [m/s^2]
  Vector2d c_n = Vector2d::Zero();                          ///< water current north, east [m/s]
  Vector2d nu_m = Vector2d::Zero(); ///< the model's surge, sway through the water [m/s]
  Vector2d a_m = Vector2d::Zero();  ///< the model's surge, sway acceleration bias [m/s^2]
  Vector3d k_g = Vector3d::Zero();  ///< gyro error per unit of its z rate [-]
  Eigen::Vector4d m_g = Eigen::Vector4d::Zero(); ///< gyro M_xy, M_yx, M_zx, M_zy [-]
  Vector3d e_g = Vector3d::Zero(); ///< GNSS correlated position error at RTK fixed, {n} [m]
  Matrix3d R_nb() const { return q_nb.toRotationMatrix(); }
  /// The corrected angular rate w_ib - b_g - k_g w_z - C(w_ib) m_g of a gyro reading
  /// (gyro_cross_axis).
  Vector3d rate(const Vector3d& w_ib) const;
};

/// C(w) with C m_g the cross-axis part of the gyro's error for the rate w:
/// [M_xy w_y, M_yx w_x, M_zx w_x + M_zy w_y].
Eigen::Matrix<double, 3, 4> gyro_cross_axis(const Vector3d& w);

/// Exp map of so(3): the rotation by the angle |phi| about phi / |phi|.
Eigen::Quaterniond quat_exp(const Vector3d& phi);

/// One mechanisation step of dt from the interval's mean angular rate w_ib (gyro) and specific
/// force f (accelerometer), errors not yet removed, with gravity g_n and Earth rate w_ie_n in
/// {n}:
///   R <- Exp(-w_ie dt) R Exp(w dt),   w = w_ib - b_g - k_g w_ib,z - C(w_ib) m_g,
///   a_n = R_mid (f - b_a) + g_n - 2 w_ie x v_n   (R_mid: the attitude at mid-interval),
///   v <- v + a_n dt,   p <- p + (v_old + v_new) dt / 2.
void ins_mechanise(InsState& x, const Vector3d& w_ib, const Vector3d& f, double dt,
                   const Vector3d& g_n, const Vector3d& w_ie_n);

/// The error state's transition over the same step, Phi = I + A dt, with the continuous
///   d(dnu_m)/dt = F_model dnu_m + da_m   (F_model: ins_model_jacobian; both terms only while
///                                          the model runs, `model`),
///   d(dp)/dt = dv,
///   d(dv)/dt = -R [f_hat x] dtheta - R db_a - 2 [w_ie x] dv,
///   d(dtheta)/dt = -[w_hat x] dtheta - db_g - w_ib,z dk_g - C(w_ib) dm_g,
///   d(de_g)/dt = -de_g / tau   (gnss_error_rate = 1 / tau; zero: a constant),
/// (f_hat = f - b_a, w_hat = x.rate(w_ib); the biases, the current and the model bias are
/// random walks, k_g and m_g constants). `x` is the state at the start of the step. The nominal e_g
/// decays alike (ins_decay_gnss_error); the mechanisation leaves it alone.
InsCov ins_transition(const InsState& x, const Vector3d& w_ib, const Vector3d& f, double dt,
                      const Vector3d& w_ie_n, const Eigen::Matrix2d& F_model, bool model,
                      double gnss_error_rate = 0.0);

/// P <- Phi P Phi^T for the Phi of ins_transition, by blocks: Phi is the identity but for a few
/// blocks in the rows of position, velocity, attitude and the model's velocity and the GNSS
/// error's diagonal, so only those rows are formed and the product costs a small part of the
/// dense one (the same result to rounding). A symmetric P stays exactly symmetric.
void ins_propagate_covariance(InsCov& P, const InsState& x, const Vector3d& w_ib, const Vector3d& f,
                              double dt, const Vector3d& w_ie_n, const Eigen::Matrix2d& F_model,
                              bool model, double gnss_error_rate = 0.0);

/// C <- C Phi^T for the same Phi, by the same blocks: the smoother's cross covariance
/// (filter/smoother.h) through one step.
void ins_times_transition_transpose(InsCov& C, const InsState& x, const Vector3d& w_ib,
                                    const Vector3d& f, double dt, const Vector3d& w_ie_n,
                                    const Eigen::Matrix2d& F_model, bool model,
                                    double gnss_error_rate = 0.0);

/// The hull model's d(nu_dot)/d(nu) in surge and sway at the model velocity nu_m: the linear
/// and quadratic damping of vessel/dynamics.h, -diag(d_x + 2 d_x,nl |u|, d_y). The Coriolis
/// and centripetal coupling, proportional to the yaw rate (a tenth of the damping at the
/// survey's turn rates), is left out: the derivative is exact at zero rate.
Eigen::Matrix2d ins_model_jacobian(const vessel::VesselParams& p, const Vector2d& nu_m);

/// Densities of the INS's process noise.
struct InsNoise {
  double q_g = 0.0;  ///< gyro white noise, angle random walk [rad/sqrt(s)]
  double q_a = 0.0;  ///< accelerometer white noise, velocity random walk [m/s/sqrt(s)]
  double q_bg = 0.0; ///< gyro bias random walk [rad/s/sqrt(s)]
  double q_ba = 0.0; ///< accelerometer bias random walk [m/s^2/sqrt(s)]
  double q_c = 0.0;  ///< current random walk [m/s/sqrt(s)]
  double q_m = 0.0;  ///< the model's white acceleration noise [m/s/sqrt(s)]
  double q_am = 0.0; ///< the model's acceleration bias random walk [m/s^2/sqrt(s)]
  /// The GNSS error's driving noise, sigma sqrt(2 / tau) for a Gauss-Markov process of sigma
  /// and tau (its stationary variance is sigma^2), horizontal and vertical [m/sqrt(s)].
  double q_eh = 0.0, q_ev = 0.0;
};

/// The process noise of one step of dt, discretised as Q = G Qc G^T dt, which does not
/// depend on the attitude (the noise is isotropic, R R^T = I): Q is diagonal, and this is its
/// diagonal.
InsErrorVector ins_process_noise(const InsNoise& q, double dt);

/// Moves the error into the nominal state (p += dp, v += dv, R <- R Exp(dtheta), the others
/// added) and returns the reset Jacobian G, the identity but I - [dtheta/2 x] for the attitude;
/// the covariance after the reset is G P G^T.
InsCov ins_inject(InsState& x, const InsErrorVector& dx);

/// The nominal GNSS error's decay over dt: e_g <- (1 - dt / tau) e_g (the transition's block).
void ins_decay_gnss_error(InsState& x, double dt, double gnss_error_rate);

/// Position of a point at lever arm l_b from the IMU in {b} as a receiver with the correlated
/// error e_g measures it: p_n + R l_b + s .* e_g, `s` the fix quality's sigma over the RTK-fixed
/// one's per axis (zero: the error left out).
Vector3d ins_h_position(const InsState& x, const Vector3d& l_b, InsJacobian<3>* H,
                        const Vector3d& s = Vector3d::Zero());

/// Horizontal velocity (north, east) of the point at lever arm l_b: v_n + R (w x l_b) with
/// w = x.rate(w_ib) the gyro's corrected rate (the Earth rate's part, below 1e-4 m/s for
/// a lever arm of a metre, is left out).
Vector2d ins_h_velocity(const InsState& x, const Vector3d& l_b, const Vector3d& w_ib,
                        InsJacobian<2>* H);

/// Heading psi = atan2(R(1,0), R(0,0)) [rad]. Form the innovation with wrap_angle.
double ins_h_heading(const InsState& x, InsJacobian<1>* H);

/// The inclinometer's roll and pitch: the angles phi = atan2(-f_y, -f_z),
/// theta = atan2(f_x, |f_yz|) of the specific force at the IMU, modelled as the gravity vector
/// plus the centripetal acceleration of a vessel that moves at its velocity and turns at the
/// gyro's rate, f = w x (R^T v_n) - R^T g_n (w = x.rate(w_ib)); its other accelerations (surge,
/// waves) are noise.
Vector2d ins_h_inclinometer(const InsState& x, const Vector3d& w_ib, double g, InsJacobian<2>* H);

/// The vessel model's aiding, a pseudo-measurement of zero: the CG's surge and sway velocity
/// through the water less the model's, [R^T (v_n - c_n) - w x l_imu]_{x, y} - nu_m, with
/// l_imu the IMU from the CG in {b} and w = x.rate(w_ib) (the CG's velocity is the IMU's less
/// the lever arm's rotation).
Vector2d ins_h_model_velocity(const InsState& x, const Vector3d& l_imu, const Vector3d& w_ib,
                              InsJacobian<2>* H);

/// The inclinometer's roll and pitch as the angles of the accelerometer's bias-corrected
/// specific force f - b_a: the two sensors of the STIM300 sense the same specific force, its
/// non-gravitational part included, so the difference of their angles observes the
/// accelerometer bias (and through GNSS aiding the tilt it is otherwise confused with).
Vector2d ins_h_inclinometer_accel(const InsState& x, const Vector3d& f, InsJacobian<2>* H);

} // namespace asvnav::filter
