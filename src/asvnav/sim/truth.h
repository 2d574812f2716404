#pragma once
// Truth integration: the full 6-DOF model (vessel/dynamics.h) integrated by classical RK4 at the
// scenario rate (default 2 kHz). The input is held constant over each step (the schedule value
// at the step's start, or the waypoint follower's command, updated at its own rate).
// Allocation-free per step.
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
  /// Advances one RK4 step and returns the sample at the new time.
  const TruthSample& step();
  /// The sample at the current time (t = 0 before the first step).
  const TruthSample& current() const { return cur_; }

  TimeNs dt_ns() const { return dt_ns_; }
  std::int64_t steps_total() const { return n_steps_; }
  std::int64_t steps_done() const { return k_; }
  const Scenario& scenario() const { return s_; }
  const vessel::Dynamics& dynamics() const { return dyn_; }
  const vessel::WaveTorques& waves() const { return waves_; }
  /// The waypoint follower (null without scenario.guidance).
  const LosGuidance* guidance() const { return guidance_ ? &*guidance_ : nullptr; }

private:
  void refresh_input_and_derivative();

  vessel::VesselParams p_;
  Scenario s_;
  vessel::Dynamics dyn_;
  vessel::WaveTorques waves_;
  vessel::WaveStepper wave_steps_; ///< waves on the half-step grid
  TimeNs dt_ns_;
  double h_;
  std::int64_t n_steps_;
  std::int64_t k_ = 0;
  std::size_t seg_ = 0; ///< index of the active input segment + 1 (0: before the first)
  std::optional<LosGuidance> guidance_;
  std::int64_t guidance_every_ = 1; ///< truth steps per guidance update
  InputCommand command_;            ///< the guidance's held command
  Vector6d tau_;                    ///< thrust of the active input
  vessel::Vector12d x_, k1_;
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
