#pragma once
// The EKF's process model: the vessel's discrete model (thesis eq. 5.1-5.11) for
// [eta, nu, nu_dot], random-walk IMU biases (eq. 5.21-5.22), the inclinometer's Gauss-Markov
// states (eq. 5.17-5.18), the Gauss-Markov error of the model's nu_dot and the random-walk
// heave equilibrium, the random-walk water current, and the shift of the colored states into
// their one-step lag states, one step of Ts. Q is diagonal apart from the water level, which
// moves the down position and the heave equilibrium together; its wave-driven part can be
// scaled (set_wave_scale).
#include "asvnav/filter/options.h"
#include "asvnav/filter/state.h"
#include "asvnav/vessel/discrete_model.h"

namespace asvnav::filter {

// The state starts with the vessel model's blocks, at the same offsets.
constexpr bool same_offset(int state_id, int model_id) {
  return state_id == model_id;
}
static_assert(same_offset(StateID::kPos, vessel::ModelID::kPos) &&
              same_offset(StateID::kAtt, vessel::ModelID::kAtt) &&
              same_offset(StateID::kVel, vessel::ModelID::kVel) &&
              same_offset(StateID::kRate, vessel::ModelID::kRate) &&
              same_offset(StateID::kAcc, vessel::ModelID::kAcc) &&
              same_offset(StateID::kAngAcc, vessel::ModelID::kAngAcc) &&
              kModelStates == vessel::kModelDim);

/// d nu_dot / d v_c: the vessel model's acceleration rows by the current states.
using CurrentJacobian = Eigen::Matrix<double, 6, kCurrentStates>;

class ProcessModel {
public:
  ProcessModel(const vessel::VesselParams& params, const EkfOptions& opt);

  /// x_k = f(x_{k-1}, u_{k-1}); if F is non-null, also the full Jacobian. The vessel model
  /// sees the heave displacement from the equilibrium state, and its nu_dot is offset by the
  /// model-error states.
  void step(const StateVector& x, const vessel::ThrusterInput& u, StateVector& x_next,
            StateCov* F) const;

  /// One prediction step in place: x <- f(x, u), P <- F P F^T + Q (thesis eq. 4.11-4.12), with
  /// F P F^T = F (F P)^T formed by F's nonzero blocks (docs/filter.md, "Prediction"); P must
  /// be symmetric and stays exactly so.
  void predict(StateVector& x, StateCov& P, const vessel::ThrusterInput& u) const;

  /// Scales the variances of the wave-driven process noise: position, velocity, the heave
  /// acceleration, and the roll, pitch and heave model error (EkfOptions::adaptive_wave_noise);
  /// 1 = as configured.
  void set_wave_scale(double s);
  double wave_scale() const { return wave_scale_; }
  /// Q of one step = diag(Q_independent()) + Q_level() g g^T with g = e_z + e_z_eq: independent
  /// noise per state, and the water level's random walk shared by the down position and the
  /// heave equilibrium [SI units squared].
  StateCov Q() const;
  const StateVector& Q_independent() const { return q_; }
  double Q_level() const { return q_level_; }
  double Ts() const { return model_.Ts(); }
  /// exp(-beta Ts) of the colored states (0 when disabled).
  double colored_decay() const { return decay_; }
  /// Diagonal of the transition of the states after the vessel model's (biases, colored,
  /// model error, heave equilibrium; zero for the lag states, which copy the colored states).
  const Eigen::Matrix<double, kAuxStates, 1>& aux_transition() const { return aux_; }
  const vessel::DiscreteModel& vessel_model() const { return model_; }

private:
  /// x_next = f(x, u) (x_next must not be x); with Fm and Fc, also the vessel block's
  /// Jacobian (with the current's attitude terms) and its current columns.
  void propagate(const StateVector& x, const vessel::ThrusterInput& u, StateVector& x_next,
                 vessel::ModelJacobian* Fm, CurrentJacobian* Fc) const;
  // The nu_dot rows of F by the auxiliary states at (Fm, Fc): the model error (identity), the
  // heave equilibrium and the current.
  Eigen::Matrix<double, 6, kAuxStates> G_aux(const vessel::ModelJacobian& Fm,
                                             const CurrentJacobian& Fc) const;
  // D X for the auxiliary states' transition D: diagonal, except the lag rows, which copy the
  // colored states.
  template <int Cols>
  Eigen::Matrix<double, kAuxStates, Cols>
  transition_aux(const Eigen::Matrix<double, kAuxStates, Cols>& X) const;
  // F X for a full-height X, row block by row block over the blocks of F that can be nonzero
  // (thesis eq. 5.6; tests/filter/jacobian_test.cpp checks the result against the dense F).
  StateCov F_times(const vessel::ModelJacobian& Fm, const CurrentJacobian& Fc,
                   const StateCov& X) const;
  vessel::DiscreteModel model_;
  void add_level_noise(StateCov& P) const;
  StateVector q_, q_base_; ///< the independent part of Q, as used and as configured
  double q_level_;         ///< the water level's variance per step
  double wave_scale_ = 1.0;
  double decay_;
  Eigen::Matrix<double, kAuxStates, 1> aux_;
};

} // namespace asvnav::filter
