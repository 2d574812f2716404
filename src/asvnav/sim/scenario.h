#pragma once
// A truth-simulation scenario (DESIGN.md "Reference scenario", thesis 5.6.1): duration, rate,
// piecewise-constant input schedule or waypoint guidance, initial state, current, waves, GNSS
// outages, truth perturbation, seed. Plain data; the YAML loader is io/scenario_config.h.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "asvnav/core/time.h"
#include "asvnav/core/types.h"
#include "asvnav/sensors/gnss_model.h"
#include "asvnav/sim/guidance.h"
#include "asvnav/sim/perturbation.h"
#include "asvnav/vessel/discrete_model.h"
#include "asvnav/vessel/params.h"
#include "asvnav/vessel/waves.h"

namespace asvnav::sim {

/// One segment of the input schedule, held from t_start_s until the next segment starts.
struct InputSegment {
  enum class Mode { kThrust, kLever };
  double t_start_s = 0.0;
  Mode mode = Mode::kThrust;
  double thrust_N = 0.0;  ///< used when mode == kThrust
  double lever_rad = 0.0; ///< throttle lever angle, used when mode == kLever
  double thruster_angle_rad = 0.0;
};

/// The input commanded at a time: thrust after the thruster's limits, thruster angle after its
/// limit, and the throttle lever angle that gives that thrust (table C.1), for encoder
/// emulation.
struct InputCommand {
  vessel::ThrusterInput u;
  double lever_rad = 0.0;
};

/// A time window [start_s, end_s) of the simulation.
struct TimeWindow {
  double start_s = 0.0;
  double end_s = 0.0;
};

/// The GNSS receiver's conditions in a scenario (section `gnss`): the fix-quality schedule and
/// the error sources of sensors::GnssModelOptions. A value given replaces the sensor file's.
struct GnssConditions {
  std::optional<std::vector<sensors::FixEvent>> fix_schedule;
  std::optional<double> correlated_sigma_horizontal_m, correlated_sigma_vertical_m,
      correlated_time_constant_s, multipath_probability, multipath_sigma_m, latency_jitter_s;
};

/// The model with the conditions applied.
sensors::GnssModelOptions apply_gnss_conditions(sensors::GnssModelOptions m,
                                                const GnssConditions& c);

struct Scenario {
  std::string name = "unnamed";
  double duration_s = 120.0;
  double rate_hz = 2000.0; ///< truth sample rate (the IMU's, or a multiple of it)
  /// RK4 step rate: the samples between steps are the steps' cubic Hermite interpolants
  /// (sim/truth.h). At or above rate_hz, one RK4 step per sample; below, it must divide rate_hz.
  double rk4_rate_hz = 200.0;
  std::uint64_t seed = 1;
  std::vector<InputSegment> inputs; ///< sorted by t_start_s; before the first: zero thrust
  /// Waypoint following instead of the input schedule (the schedule is then empty).
  std::optional<GuidanceOptions> guidance;
  Vector6d eta0 = Vector6d::Zero(); ///< [x_n, y_n, z_n, phi, theta, psi] [m, rad]
  Vector6d nu0 = Vector6d::Zero();  ///< [u, v, w, p, q, r] [m/s, rad/s]
  Vector3d current_n_m_per_s = Vector3d::Zero();
  vessel::WaveOptions waves;
  /// Windows in which the GNSS receiver sends nothing (antennas blocked), sorted, disjoint.
  std::vector<TimeWindow> gnss_outages;
  GnssConditions gnss;
  /// Per-run draw of the truth vessel and environment (Monte Carlo; sim/perturbation.h).
  TruthPerturbation truth_perturbation;
};

/// The input of the schedule at time t (the segment with the largest t_start_s <= t).
InputCommand input_at(const vessel::VesselParams& p, const Scenario& s, TimeNs t_ns);

/// Thesis 5.6.1: 120 s, alpha = pi/5, f = 30 N for t < 50 s, then f = 0; initial state zero.
Scenario reference_calm();

} // namespace asvnav::sim
