#pragma once
// Truth integration: the full 6-DOF model (vessel/dynamics.h) integrated by classical RK4 at the
// scenario's RK4 rate (default 200 Hz) and sampled at the scenario rate (default 2 kHz) by the
// cubic Hermite interpolant of each RK4 step (docs/model.md, "Integration"). The input
// is held constant over each step (the schedule value at the step's start, or the waypoint
// follower's command, updated at its own rate); a step ends early at an input change, so every
// change falls on a step boundary. Allocation-free per step.
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "asvnav/core/time.h"
#include "asvnav/core/types.h"
#include "asvnav/sim/guidance.h"
#include "asvnav/sim/scenario.h"
#include "asvnav/vessel/dynamics.h"
#include "asvnav/vessel/waves.h"

namespace asvnav::sim {

/// The true state at one integration time.
struct TruthSample {
  TimeNs t_ns = 0;
  Vector6d eta = Vector6d::Zero();    ///< [m, rad], psi unwrapped (continuous)
  Vector6d nu = Vector6d::Zero();     ///< {b} [m/s, rad/s]
  Vector6d nu_dot = Vector6d::Zero(); ///< d(nu)/dt in {b} [m/s^2, rad/s^2], with the input below
  vessel::ThrusterInput u;            ///< input applied from t on (after limits)
  double lever_rad = 0.0;             ///< throttle lever angle giving u.f_N (table C.1)
};

class TruthSimulator {
public:
  /// `seed` draws the waves (it replaces scenario.seed, e.g. from --seed or Monte Carlo run i).
  TruthSimulator(const vessel::VesselParams& p, const Scenario& s, std::uint64_t seed);
  TruthSimulator(const TruthSimulator&) = delete; // wave_steps_ points into waves_
  TruthSimulator& operator=(const TruthSimulator&) = delete;

  /// True when the scenario's duration is reached.
  bool done() const { return k_ >= n_steps_; }
  /// Advances one sample period (2 kHz by default) and returns the sample at the new time: the
  /// RK4 solution at a step boundary, its Hermite interpolant between boundaries.
  const TruthSample& step();
  /// The sample at the current time (t = 0 before the first step).
  const TruthSample& current() const { return cur_; }

  /// The sample period (scenario.rate_hz).
  TimeNs dt_ns() const { return dt_ns_; }
  /// Sample periods per regular RK4 step (rate_hz / rk4_rate_hz, 1 when rk4_rate_hz >= rate_hz).
  std::int64_t samples_per_rk4_step() const { return m_; }
  std::int64_t steps_total() const { return n_steps_; }
  std::int64_t steps_done() const { return k_; }
  const Scenario& scenario() const { return s_; }
  const vessel::Dynamics& dynamics() const { return dyn_; }
  const vessel::WaveTorques& waves() const { return waves_; }
  /// The waypoint follower (null without scenario.guidance).
  const LosGuidance* guidance() const { return guidance_ ? &*guidance_ : nullptr; }

private:
  void refresh_input_and_derivative();
  void rk4_step();
  std::int64_t next_input_change(std::int64_t k) const;
  void set_sample(const vessel::Vector12d& x, const Vector6d& nu_dot);

  vessel::VesselParams p_;
  Scenario s_;
  vessel::Dynamics dyn_;
  vessel::WaveTorques waves_;
  vessel::WaveStepper wave_steps_; ///< waves on the half-step grid
  TimeNs dt_ns_;
  double h_;                         ///< sample period [s]
  std::int64_t m_ = 1;               ///< sample periods per regular RK4 step
  std::int64_t n_steps_;             ///< sample periods of the scenario
  std::int64_t k_ = 0;               ///< samples done
  std::int64_t last_step_start_ = 0; ///< sample index of the last RK4 step's start
  std::int64_t step_end_ = 0;   ///< sample index of its end (== k_: the next step() starts one)
  std::int64_t wave_reset_ = 0; ///< sample index of the last wave re-synchronisation
  std::size_t seg_ = 0;         ///< index of the active input segment + 1 (0: before the first)
  std::optional<LosGuidance> guidance_;
  std::int64_t guidance_every_ = 1;                     ///< truth steps per guidance update
  InputCommand command_;                                ///< the guidance's held command
  Vector6d tau_ = Vector6d::Zero();                     ///< thrust of the active input
  InputCommand input_;                                  ///< the active input
  vessel::Vector12d x_ = vessel::Vector12d::Zero();     ///< state at the last RK4 step's start
  vessel::Vector12d k1_ = vessel::Vector12d::Zero();    ///< derivative there (active input)
  vessel::Vector12d x_end_ = vessel::Vector12d::Zero(); ///< state at its end
  vessel::Vector12d f_end_ = vessel::Vector12d::Zero(); ///< derivative there (active input)
  TruthSample cur_;
};

/// Runs a whole scenario and returns the samples at `output_rate_hz` (which must divide the
/// integration rate), starting with t = 0. Throws ConfigError otherwise. `each`, if set, sees
/// every sample at the integration rate, t = 0 first (e.g. a sensor emulator).
std::vector<TruthSample> simulate(const vessel::VesselParams& p, const Scenario& s,
                                  std::uint64_t seed, double output_rate_hz = 200.0,
                                  const std::function<void(const TruthSample&)>& each = {});

/// Integer decimation of the truth rate to an output rate; throws ConfigError if not integer.
std::int64_t decimation(double rate_hz, double output_rate_hz);

} // namespace asvnav::sim
