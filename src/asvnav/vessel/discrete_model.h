#pragma once
// The filter's discrete vessel model (thesis 5.1, eq. 5.1-5.11): forward Euler at Ts, small-angle
// restoring, input u = (f, alpha) through b(alpha) (eq. 5.5); optionally in a water current and
// with the Coriolis and centripetal terms that eq. 5.8 leaves out.
// State order: x = [eta (0..5), nu (6..11), nu_dot (12..17)] (eq. 5.3).
#include <Eigen/Core>

#include "asvnav/vessel/params.h"

namespace asvnav::vessel {

inline constexpr int kModelDim = 18;
/// Named offsets into the model state (blocks of three are one vector; frame and unit in the
/// comment). filter::StateID starts with the same blocks.
struct ModelID {
  enum : int {
    kPos = 0,     ///< eta(0..2): position of the CG in {n} [m]
    kAtt = 3,     ///< eta(3..5): roll, pitch, yaw (ZYX Euler) [rad]
    kRoll = 3,    ///< phi [rad]
    kPitch = 4,   ///< theta [rad]
    kYaw = 5,     ///< psi [rad]
    kVel = 6,     ///< nu(0..2): linear velocity in {b} [m/s]
    kRate = 9,    ///< nu(3..5): angular velocity in {b} [rad/s]
    kAcc = 12,    ///< nu_dot(0..2) [m/s^2]
    kAngAcc = 15, ///< nu_dot(3..5) [rad/s^2]
  };
};
using ModelVector = Eigen::Matrix<double, kModelDim, 1>;
using ModelJacobian = Eigen::Matrix<double, kModelDim, kModelDim>;

/// Thruster input: force f [N] along the thruster and thruster angle alpha [rad].
struct ThrusterInput {
  double f_N = 0.0;
  double alpha_rad = 0.0;
};

class DiscreteModel {
public:
  struct Options {
    double Ts_s = 0.005; ///< step [s] (200 Hz, thesis 5.1)
    /// Heave restoring and damping (assumed, DESIGN.md; missing in thesis eq. 5.8, 5.11).
    /// Off: heave acceleration is 0 * z - 0 * w (the thesis's G and unknown d_z).
    bool heave_restoring = true;
    /// Wrap psi of the propagated state into (-pi, pi].
    bool wrap_heading = true;
    /// Kinematic rows at the step's midpoint velocity, eta_k = eta + Ts J(eta) (nu + Ts/2
    /// nu_dot), instead of thesis eq. 5.6's Euler step (which lags the attitude by Ts/2).
    bool midpoint_kinematics = false;
    /// The Coriolis and centripetal terms C(nu_r) nu_r of thesis eq. 3.1, rigid body and added
    /// mass (with the Munk moment), on the water-relative velocity nu_r, with the total mass
    /// and inertia of each axis. Eq. 5.8 leaves them out (docs/deviations.md).
    bool coriolis = false;
  };
  /// df/d v_c for the current's north and east components: nonzero only in the nu_dot rows.
  using CurrentJacobian = Eigen::Matrix<double, kModelDim, 2>;
  DiscreteModel(const VesselParams& p, Options o);
  explicit DiscreteModel(const VesselParams& p) : DiscreteModel(p, Options{}) {}

  /// x_k = f(x_{k-1}, u_{k-1}) (eq. 5.1-5.2).
  ModelVector step(const ModelVector& x, const ThrusterInput& u) const;
  /// Analytic Jacobian df/dx at (x, u).
  ModelJacobian jacobian(const ModelVector& x, const ThrusterInput& u) const;
  /// Both at once (shares the trigonometry).
  void step_with_jacobian(const ModelVector& x, const ThrusterInput& u, ModelVector& x_next,
                          ModelJacobian& F) const;
  /// The step in a horizontal water current v_c = (north, east, 0) in {n} [m/s], constant and
  /// irrotational as thesis eq. 3.1 assumes: damping and Coriolis act on nu_r = nu - nu_c with
  /// nu_c = R^T v_c, and nu_dot = nu_r_dot - omega x nu_c (nu_c turns with the body). F
  /// includes the attitude's effect through nu_c; with G, also df/d(v_c north, east).
  void step_with_jacobian(const ModelVector& x, const ThrusterInput& u, const Vector2d& current_n,
                          ModelVector& x_next, ModelJacobian& F, CurrentJacobian* G) const;
  /// The input vector b(alpha) of eq. 5.5 (per newton of thrust).
  ModelVector b(double alpha_rad) const;

  double Ts() const { return opt_.Ts_s; }
  const VesselParams& params() const { return p_; }

private:
  /// Normalised coefficients of the acceleration row of A(x) (thesis eq. 5.6, 5.8, 5.11), from
  /// the parameters once at construction.
  struct Coeffs {
    double dx, dxnl, dy, dz, dphi, dtheta, dpsi;
    double Bz, Bphi, Btheta;
  };
  static Coeffs coeffs(const VesselParams& p, bool heave);

  VesselParams p_;
  Options opt_;
  Vector6d inertia_;               ///< p_.total_inertia()
  Vector3d m_lin_, a_lin_, i_rot_; ///< total mass, added mass, total inertia of each axis
  Coeffs c_;
};

} // namespace asvnav::vessel
