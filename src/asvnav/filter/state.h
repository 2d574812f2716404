#pragma once
// The EKF state: every offset into the state vector is named here and nowhere else
// (DESIGN.md, "State"). Order follows thesis eq. 5.3 and 5.19: the vessel model's
// x = [eta, nu, nu_dot] (18), then the IMU biases (6), then the inclinometer's two
// Gauss-Markov colored-noise states (thesis eq. 5.14-5.18). The colored states are always
// present; when they are disabled they stay frozen at zero with zero covariance. Beyond the
// thesis (docs/deviations.md): the vessel model's acceleration error as six Gauss-Markov
// states, the CG's equilibrium down position (the heave model's reference) as a state, and the
// colored states one step earlier (the exact noise of the inclinometer's block means), and the
// water current in {n}.
#include <Eigen/Core>

namespace asvnav::filter {

/// Named offsets (like KF-GINS's StateID). Blocks of three are one vector; each comment gives
/// the frame and unit.
struct StateID {
  enum : int {
    kPos = 0,         ///< eta(0..2): position of the CG in {n} [m]
    kAtt = 3,         ///< eta(3..5): roll, pitch, yaw (ZYX Euler) [rad]
    kRoll = 3,        ///< phi [rad]
    kPitch = 4,       ///< theta [rad]
    kYaw = 5,         ///< psi [rad], kept in (-pi, pi]
    kVel = 6,         ///< nu(0..2): linear velocity in {b} [m/s]
    kRate = 9,        ///< nu(3..5): angular velocity omega_b in {b} [rad/s]
    kAcc = 12,        ///< nu_dot(0..2): d/dt of the body velocity [m/s^2]
    kAngAcc = 15,     ///< nu_dot(3..5): angular acceleration [rad/s^2]
    kGyroBias = 18,   ///< gyro bias in {b} [rad/s] (thesis eq. 5.19-5.21)
    kAccelBias = 21,  ///< accelerometer bias in {b} [m/s^2]
    kInclRoll = 24,   ///< inclinometer colored noise on roll [rad] (thesis eq. 5.17)
    kInclPitch = 25,  ///< inclinometer colored noise on pitch [rad]
    kModelError = 26, ///< nu_dot model error (6): linear [m/s^2], then angular [rad/s^2], {b}
    kLinModelError = 26,
    kAngModelError = 29,
    kHeaveRef = 32,      ///< CG down position in {n} at the equilibrium draught [m]
    kInclRollPrev = 33,  ///< the roll colored state one step earlier [rad] (exact block noise)
    kInclPitchPrev = 34, ///< the pitch colored state one step earlier [rad]
    kCurrent = 35,       ///< water current north, east in {n} [m/s] (random walk)
  };
};

inline constexpr int kEtaDim = 6;
inline constexpr int kModelStates = 18;     ///< [eta, nu, nu_dot], the vessel model (eq. 5.3)
inline constexpr int kBiasStates = 6;       ///< gyro + accelerometer bias (eq. 5.19)
inline constexpr int kColoredStates = 2;    ///< inclinometer roll, pitch (eq. 5.14)
inline constexpr int kModelErrorStates = 6; ///< Gauss-Markov error of the model's nu_dot
inline constexpr int kHeaveRefStates = 1;   ///< heave equilibrium
/// The colored states delayed by one step: the inclinometer's block-mean noise is ARMA(1,1),
/// which needs the state at both ends of the block (docs/filter.md, "Inclinometer noise").
inline constexpr int kColoredLagStates = 2;
/// The horizontal water current in {n} (the vessel model's damping and Coriolis terms act on
/// the velocity through the water).
inline constexpr int kCurrentStates = 2;
/// States after the vessel model's 18, all with a diagonal transition except the lag states
/// (a copy of the colored states).
inline constexpr int kAuxStates = kBiasStates + kColoredStates + kModelErrorStates +
                                  kHeaveRefStates + kColoredLagStates + kCurrentStates;
inline constexpr int kStateDim = kModelStates + kAuxStates; // 37
static_assert(StateID::kGyroBias == kModelStates);
static_assert(StateID::kInclRoll == kModelStates + kBiasStates);
static_assert(StateID::kModelError == StateID::kInclPitch + 1);
static_assert(StateID::kHeaveRef == StateID::kModelError + kModelErrorStates);
static_assert(StateID::kInclRollPrev == StateID::kHeaveRef + 1);
static_assert(StateID::kCurrent == StateID::kInclPitchPrev + 1);
static_assert(StateID::kCurrent + kCurrentStates == kStateDim);

using StateVector = Eigen::Matrix<double, kStateDim, 1>;
using StateCov = Eigen::Matrix<double, kStateDim, kStateDim>;
template <int M> using MeasJacobian = Eigen::Matrix<double, M, kStateDim>;

} // namespace asvnav::filter
