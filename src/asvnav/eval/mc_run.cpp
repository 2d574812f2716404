#include "asvnav/eval/mc_run.h"
#include "asvnav/eval/shard.h"

#include <time.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "asvnav/core/error.h"
#include "asvnav/eval/montecarlo.h"
#include "asvnav/filter/smoother.h"
#include "asvnav/sim/chunk_merger.h"
#include "asvnav/sim/sensor_emulator.h"
#include "asvnav/sim/truth.h"

namespace asvnav::eval {

namespace {

// Stage times use the steady clock (a vDSO read); the thread CPU clock is a system call and
// is read only twice per run, for the run's total.
double clock_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double thread_cpu_now() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// The residual series of thesis app. H, in ResidualChannel order (the first index of each
// channel's components).
struct ResidualLayout {
  const char* name;
  const char* unit;
  double rate_hz;
};
constexpr ResidualLayout kResidualSeries[] = {
    {"gnss_position_north", "m", 5},   {"gnss_position_east", "m", 5},
    {"gnss_position_down", "m", 5},    {"gnss_heading", "rad", 5},
    {"gnss_velocity_north", "m/s", 5}, {"gnss_velocity_east", "m/s", 5},
    {"inclinometer_roll", "rad", 200}, {"inclinometer_pitch", "rad", 200},
    {"gyro_x", "rad/s", 200},          {"gyro_y", "rad/s", 200},
    {"gyro_z", "rad/s", 200},          {"accel_x", "m/s^2", 200},
    {"accel_y", "m/s^2", 200},         {"accel_z", "m/s^2", 200}};
constexpr int kResidualFirst[] = {0, 3, 4, 6, 8, 11}; // per nav::ResidualChannel

// The full estimators a run can evaluate, in table order (the EKF first): the name that
// prefixes its figures, its estimate in a pipeline epoch (null: evaluated after the run), the
// pipeline option that runs it (null: it always runs), whether it has initialised (no error
// before; null: after the run) and whether a study evaluates it unless told otherwise.
struct FullEstimator {
  const char* name;
  filter::Estimate nav::PipelineEpoch::*estimate;
  bool nav::PipelineOptions::*run;
  bool (*initialised)(const nav::Pipeline&);
  bool by_default;
};
constexpr FullEstimator kFullEstimators[] = {
    {"ekf", &nav::PipelineEpoch::ekf, nullptr,
     [](const nav::Pipeline& p) { return p.ekf().initialised(); }, true},
    {"ins", &nav::PipelineEpoch::ins, &nav::PipelineOptions::run_both,
     [](const nav::Pipeline& p) { return p.ins().initialised(); }, true},
    // The INS's fixed-interval smoother (filter/smoother.h): the INS's forward pass leaves a node
    // every InsOptions::smoother_node_interval_s; the backward pass runs after the run.
    {"smoothed", nullptr, &nav::PipelineOptions::run_both, nullptr, false},
};
constexpr std::size_t kEkfRow = 0, kInsRow = 1, kSmoothedRow = 2;

// The table rows of a study's estimators, in the order of StudyOptions::estimators.
std::vector<std::size_t> selected_rows(const StudyOptions& o) {
  std::vector<std::size_t> rows;
  for (const std::string& name : o.estimators) {
    const auto it = std::find_if(std::begin(kFullEstimators), std::end(kFullEstimators),
                                 [&](const FullEstimator& f) { return name == f.name; });
    if (it == std::end(kFullEstimators))
      throw ConfigError("montecarlo: unknown estimator '" + name + "'");
    rows.push_back(static_cast<std::size_t>(it - std::begin(kFullEstimators)));
  }
  return rows;
}

// The position of table row `row` among the evaluated estimators (-1: not evaluated).
std::ptrdiff_t evaluated_index(const std::vector<std::size_t>& rows, std::size_t row) {
  const auto it = std::find(rows.begin(), rows.end(), row);
  return it == rows.end() ? -1 : it - rows.begin();
}

} // namespace

std::vector<std::string> montecarlo_estimator_names() {
  std::vector<std::string> names;
  for (const FullEstimator& f : kFullEstimators)
    names.emplace_back(f.name);
  return names;
}

std::vector<std::string> montecarlo_default_estimators() {
  std::vector<std::string> names;
  for (const FullEstimator& f : kFullEstimators)
    if (f.by_default)
      names.emplace_back(f.name);
  return names;
}

StudyOptions montecarlo_study_defaults() {
  StudyOptions o;
  o.estimators = montecarlo_default_estimators();
  return o;
}

std::vector<std::string> montecarlo_estimator_selection(const std::vector<std::string>& names,
                                                        const std::string& verdict,
                                                        const std::string& what) {
  const std::string prefix = what.empty() ? std::string() : what + ": ";
  std::string choices;
  for (const FullEstimator& f : kFullEstimators)
    choices += std::string(choices.empty() ? "" : ", ") + f.name;
  for (const std::string& n : names)
    if (std::none_of(std::begin(kFullEstimators), std::end(kFullEstimators),
                     [&](const FullEstimator& f) { return n == f.name; }))
      throw ConfigError(prefix + "'" + n + "' is not one of: " + choices);
  std::vector<std::string> out;
  for (const FullEstimator& f : kFullEstimators) {
    const auto n = std::count(names.begin(), names.end(), std::string(f.name));
    if (n > 1)
      throw ConfigError(prefix + "'" + f.name + "' is given twice");
    if (n == 1)
      out.emplace_back(f.name);
  }
  if (out.empty() || out.front() != kFullEstimators[kEkfRow].name)
    throw ConfigError(prefix + "the estimators must include ekf");
  if (std::find(out.begin(), out.end(), verdict) == out.end())
    throw ConfigError(prefix + "the verdict estimator '" + verdict +
                      "' is not one of the estimators");
  return out;
}

std::size_t montecarlo_epochs(const MonteCarloSetup& s) {
  return static_cast<std::size_t>(std::floor(s.scenario.duration_s * s.study.eval_rate_hz + 1e-9)) +
         1;
}

void RawStreams::for_each_chunk(const std::function<void(nav::PipelineDevice, TimeNs,
                                                         std::span<const std::uint8_t>)>& f) const {
  std::size_t next[3] = {0, 0, 0};
  for (;;) {
    int best = -1;
    for (int d = 0; d < 3; ++d)
      if (next[d] < device[d].t.size() &&
          (best < 0 || device[d].t[next[d]] < device[best].t[next[best]]))
        best = d;
    if (best < 0)
      return;
    const std::size_t i = next[best]++;
    f(static_cast<nav::PipelineDevice>(best), device[best].t[i], device[best].chunk(i));
  }
}

nav::PipelineOptions montecarlo_pipeline_options(const MonteCarloSetup& s,
                                                 const geo::GeodeticPoint& origin) {
  nav::PipelineOptions o;
  o.vessel = s.vessel;
  o.stim300 = s.stim300_driver;
  o.gnss = s.gnss_driver;
  o.gnss.base_station = origin;                        // {n} of the simulation
  o.encoders.throttle_table = s.vessel.throttle_table; // empty: the pipeline's default table
  o.encoders.helm_gain = s.sensors.encoders.helm_gain;
  o.encoders.helm_offset_rad = s.sensors.encoders.helm_offset_rad;
  o.encoders.max_thruster_angle_rad = s.vessel.thruster_max_angle_rad;
  o.ekf = s.ekf;
  o.complementary = s.complementary;
  o.ins = s.ins;
  o.run_complementary = true;
  for (std::size_t row : selected_rows(s.study))
    if (kFullEstimators[row].run)
      o.*kFullEstimators[row].run = true;
  return o;
}

namespace {
// Forks of a run's stream, in this order: truth (waves), sensors, truth perturbation.
constexpr std::uint64_t kTruthFork = 1, kSensorFork = 2, kPerturbationFork = 3;
} // namespace

RunTruth montecarlo_truth(const MonteCarloSetup& S, std::size_t index) {
  RunTruth t{S.vessel, S.scenario, {}};
  const sim::TruthPerturbation& tp = S.scenario.truth_perturbation;
  if (!tp.enabled)
    return t;
  auto rng = run_stream(S.seed, index);
  (void)rng.fork(kTruthFork);
  (void)rng.fork(kSensorFork);
  core::RandomStream prng = rng.fork(kPerturbationFork);
  const sim::PerturbationFactors f = sim::draw_perturbation_factors(tp, prng);
  sim::TruthDraw d =
      sim::apply_perturbation(tp, f, S.vessel, S.scenario.current_n_m_per_s, S.scenario.waves);
  t.vessel = std::move(d.vessel);
  t.scenario.current_n_m_per_s = d.current_n_m_per_s;
  t.scenario.waves = d.waves;
  t.imu_gyro_M = d.imu_gyro_M;
  t.imu_accel_M = d.imu_accel_M;
  t.record = std::move(d.record);
  return t;
}

sim::SensorEmulatorOptions montecarlo_emulator_options(const MonteCarloSetup& S) {
  return sim::scenario_emulator_options(S.sensors, S.scenario);
}

namespace {

// The emulator options of one run: the setup's, with the run's drawn IMU misalignments.
sim::SensorEmulatorOptions run_emulator_options(const MonteCarloSetup& S, const RunTruth& t) {
  sim::SensorEmulatorOptions o = montecarlo_emulator_options(S);
  o.stim300.model.M_gyro = t.imu_gyro_M * o.stim300.model.M_gyro;
  o.stim300.model.M_accel = t.imu_accel_M * o.stim300.model.M_accel;
  return o;
}

// Truth (2 kHz) and sensor emulation of one run, advanced in blocks of truth steps so the two
// stages can be timed with few clock reads.
class Simulation {
public:
  Simulation(const MonteCarloSetup& S, std::size_t index, sim::RawSink sink)
      : run_truth_(montecarlo_truth(S, index)),
        truth_(run_truth_.vessel, run_truth_.scenario, seed_of(S, index, kTruthFork)),
        emu_(run_emulator_options(S, run_truth_), seed_of(S, index, kSensorFork), std::move(sink)) {
  }

  geo::GeodeticPoint origin() const { return emu_.origin(); }
  const RunTruth& run_truth() const { return run_truth_; }

  /// Emulates the sensors for up to kBlock further truth samples (the first call starts with
  /// t = 0); false when the scenario is done.
  bool advance(const std::function<void(const TruthPoint&)>& truth_sink, RunTiming* timing) {
    if (!started_) {
      started_ = true;
      emu_.on_truth(truth_.current());
      add_truth(truth_sink, truth_.current());
      return true;
    }
    if (truth_.done())
      return false;
    const double t0 = clock_now();
    int n = 0;
    while (n < kBlock && !truth_.done())
      block_[n++] = truth_.step();
    const double t1 = clock_now();
    for (int j = 0; j < n; ++j) {
      emu_.on_truth(block_[j]);
      add_truth(truth_sink, block_[j]);
    }
    const double t2 = clock_now();
    if (timing) {
      timing->simulation_s += t1 - t0;
      timing->sensors_s += t2 - t1;
    }
    return true;
  }

  /// No chunk emitted from now on has an earlier receive time than this: every later chunk
  /// belongs to a later truth sample, and receive times never precede the sample's time.
  TimeNs horizon() const { return truth_.current().t_ns + truth_.dt_ns(); }

private:
  static constexpr int kBlock = 100;
  // Truth (tag 1) and sensor (tag 2) seeds, forked in this order from the run's stream.
  static std::uint64_t seed_of(const MonteCarloSetup& S, std::size_t index, std::uint64_t tag) {
    auto rng = run_stream(S.seed, index);
    const std::uint64_t truth_seed = rng.fork(kTruthFork).next_u64();
    return tag == kTruthFork ? truth_seed : rng.fork(kSensorFork).next_u64();
  }
  void add_truth(const std::function<void(const TruthPoint&)>& sink, const sim::TruthSample& s) {
    if (!sink)
      return;
    TruthPoint p;
    p.t_ns = s.t_ns;
    p.x.segment<6>(0) = s.eta;
    p.x.segment<6>(6) = s.nu;
    p.x.segment<6>(12) = s.nu_dot;
    p.x.segment<3>(18) = emu_.imu_model().gyro_bias();
    p.x.segment<3>(21) = emu_.imu_model().accel_bias();
    sink(p);
  }

  RunTruth run_truth_;
  sim::TruthSimulator truth_;
  sim::SensorEmulator emu_;
  bool started_ = false;
  std::array<sim::TruthSample, kBlock> block_;
};

} // namespace

RawStreams montecarlo_simulate(const MonteCarloSetup& S, std::size_t index,
                               const std::function<void(const TruthPoint&)>& truth_sink,
                               RunTiming* timing) {
  RawStreams out;
  out.device[0].bytes.reserve(std::size_t(S.scenario.duration_s * 2000 * 40));
  Simulation sim(S, index, [&](sim::RawDevice d, TimeNs t, std::span<const std::uint8_t> b) {
    auto& s = out.device[static_cast<std::size_t>(d)];
    s.bytes.insert(s.bytes.end(), b.begin(), b.end());
    s.t.push_back(t);
    s.end.push_back(static_cast<std::uint32_t>(s.bytes.size()));
  });
  out.origin = sim.origin();
  while (sim.advance(truth_sink, timing)) {
  }
  return out;
}

RunRecord montecarlo_run(const MonteCarloSetup& S, std::size_t index, bool keep_residuals,
                         const std::function<void(const nav::PipelineEpoch&)>& tap) {
  RunTiming timing;
  const double cpu0 = thread_cpu_now();
  const std::size_t epochs = montecarlo_epochs(S);
  const Vector3d lever = S.sensors.gnss.model.antenna_lever_b;
  const std::vector<std::size_t> rows = selected_rows(S.study);
  const std::ptrdiff_t ekf_i = evaluated_index(rows, kEkfRow),
                       ins_i = evaluated_index(rows, kInsRow),
                       smoothed_i = evaluated_index(rows, kSmoothedRow);
  RunEvaluator ev(epochs, S.study.eval_rate_hz, lever, rows.size());

  // Truth (2 kHz) -> sensor emulation -> raw byte chunks -> (merged in receive order, a few
  // tens of ms behind the truth) -> the live pipeline.
  sim::ChunkMerger merger;
  Simulation sim(S, index, [&](sim::RawDevice d, TimeNs t, std::span<const std::uint8_t> b) {
    merger.add(d, t, b);
  });
  nav::PipelineOptions po = montecarlo_pipeline_options(S, sim.origin());
  po.time_estimators = true;
  nav::Pipeline pipe(po);

  std::vector<ResidualSeries> residuals;
  if (keep_residuals) {
    for (const auto& r : kResidualSeries)
      residuals.push_back({r.name, r.unit, r.rate_hz, {}});
    pipe.set_residual_sink([&](nav::ResidualChannel c, TimeNs, std::span<const double> v) {
      const int first = kResidualFirst[static_cast<int>(c)];
      for (std::size_t i = 0; i < v.size(); ++i)
        residuals[first + i].values.push_back(v[i]);
    });
  }
  // The raw sensors baseline.
  pipe.set_imu_sample_sink([&](const sensors::ImuSample&, const sensors::InclinometerSample& incl) {
    if (incl.n_valid > 0)
      ev.add_raw_inclinometer(incl.t_ns, incl.roll_rad, incl.pitch_rad);
  });
  pipe.set_gnss_sample_sink([&](const sensors::GnssSample& g, const filter::GnssMeasurement& m,
                                const filter::Estimate& e) {
    // A late fix is applied at once (through the buffer) and its NIS is reported until the
    // next IMU epoch clears it: take it now. `e` is the EKF's estimate.
    if (ekf_i >= 0)
      ev.add_nis(std::size_t(ekf_i), m.t_ns,
                 {NAN, NAN, e.nis_gnss_position, e.nis_gnss_heading, e.nis_gnss_velocity});
    // The INS's, likewise (it processed the fix too, before this sink).
    if (ins_i >= 0) {
      const filter::Estimate ei = pipe.ins().estimate();
      ev.add_nis(std::size_t(ins_i), m.t_ns,
                 {NAN, NAN, ei.nis_gnss_position, ei.nis_gnss_heading, ei.nis_gnss_velocity});
    }
    if (g.p_n)
      ev.add_raw_position(g.t_ns, *g.p_n);
    if (g.heading_rad)
      ev.add_raw_heading(g.t_ns, *g.heading_rad);
  });
  pipe.set_epoch_sink(
      [&](const nav::PipelineEpoch& pe) {
        if (tap && pipe.ekf().initialised())
          tap(pe);
        if (pipe.complementary().initialised()) {
          const filter::Estimate& c = pe.complementary;
          ev.add_cf({c.t_ns, c.x(3), c.x(4), c.x(5), true});
        }
        for (std::size_t i = 0; i < rows.size(); ++i) {
          const FullEstimator& f = kFullEstimators[rows[i]];
          if (!f.estimate)
            continue; // evaluated after the run
          const filter::Estimate& e = pe.*f.estimate;
          EstimatePoint p;
          p.t_ns = e.t_ns;
          p.valid = f.initialised(pipe);
          p.x = e.x.head<kStateChannels>();
          p.sigma = e.sigma.head<kStateChannels>();
          p.P_block[kNeesPosition] = e.P_pos;
          p.P_block[kNeesAttitude] = e.P_att;
          p.P_block[kNeesVelocity] = e.P_vel;
          p.nis = {e.nis_imu, e.nis_inclinometer, e.nis_gnss_position, e.nis_gnss_heading,
                   e.nis_gnss_velocity};
          ev.add_estimate(i, p);
        }
      },
      true);

  // The smoother's nodes, each with the truth at its epoch. A node is handed on about
  // EkfOptions::buffer_s after its epoch (once no late measurement can reach it), when the
  // evaluator no longer keeps the truth there: the truth of the last buffer_s, the node
  // interval and a second more (the pipeline's lag behind the truth is tens of ms) is kept.
  std::vector<filter::SmootherNode> nodes;
  std::vector<Eigen::Matrix<double, 24, 1>> node_truth;
  std::vector<bool> node_has_truth;
  TruthHistory history(s_to_ns(S.ekf.buffer_s + S.ins.smoother_node_interval_s + 1.0));
  if (smoothed_i >= 0) {
    const auto n = static_cast<std::size_t>(S.scenario.duration_s / S.ins.smoother_node_interval_s);
    nodes.reserve(n + 4);
    node_truth.reserve(n + 4);
    pipe.ins().enable_smoothing([&](const filter::SmootherNode& node) {
      Eigen::Matrix<double, 24, 1> x = Eigen::Matrix<double, 24, 1>::Zero();
      node_has_truth.push_back(history.at(node.t_ns, x));
      node_truth.push_back(x);
      nodes.push_back(node);
    });
  }

  const auto truth_sink = [&](const TruthPoint& p) {
    ev.add_truth(p);
    if (smoothed_i >= 0)
      history.add(p);
  };
  const auto feed = [&](sim::RawDevice d, TimeNs t, std::span<const std::uint8_t> b) {
    pipe.feed(static_cast<nav::PipelineDevice>(d), b, t);
  };
  double pipeline_s = 0.0;
  while (sim.advance(truth_sink, &timing)) {
    const double tb = clock_now();
    merger.release(sim.horizon(), feed);
    pipeline_s += clock_now() - tb;
  }
  const double tb = clock_now();
  merger.release(std::numeric_limits<TimeNs>::max(), feed);
  pipe.finish();
  if (smoothed_i >= 0)
    pipe.ins().finish_smoothing();
  pipeline_s += clock_now() - tb;
  timing.filter_s = pipe.stats().estimator_s;
  timing.decode_s = std::max(0.0, pipeline_s - timing.filter_s);

  // The smoother's backward pass and its estimates at the nodes, in the parametrisation of the
  // INS's (filter::ins_estimate), each compared with the truth at its node's epoch.
  std::size_t nodes_without_truth = 0;
  if (smoothed_i >= 0) {
    const double ts = clock_now();
    const std::vector<filter::SmoothedError> smoothed = filter::rts_smooth(nodes);
    const filter::EkfOptions& shared = pipe.ins().shared_options();
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (!node_has_truth[i]) {
        ++nodes_without_truth;
        continue;
      }
      const filter::Estimate e = filter::smoothed_estimate(nodes[i], smoothed[i], shared);
      EstimatePoint p;
      p.t_ns = e.t_ns;
      p.x = e.x.head<kStateChannels>();
      p.sigma = e.sigma.head<kStateChannels>();
      p.P_block[kNeesPosition] = e.P_pos;
      p.P_block[kNeesAttitude] = e.P_att;
      p.P_block[kNeesVelocity] = e.P_vel;
      ev.add_estimate(std::size_t(smoothed_i), p, node_truth[i]); // no NIS: no innovations
    }
    timing.filter_s += clock_now() - ts;
  }

  const double te = clock_now();
  RunRecord r = ev.finish();
  if (smoothed_i >= 0)
    r.estimators[std::size_t(smoothed_i)].has_nis = false;
  timing.evaluation_s = clock_now() - te;
  timing.run_cpu_s = thread_cpu_now() - cpu0;
  // Split the run's CPU time in the proportion of the stages' steady-clock times, so the
  // breakdown does not count the time the thread waited for a core on a shared machine.
  const double staged = timing.simulation_s + timing.sensors_s + timing.decode_s + timing.filter_s +
                        timing.evaluation_s;
  if (staged > 0) {
    const double f = timing.run_cpu_s / staged;
    timing.simulation_s *= f;
    timing.sensors_s *= f;
    timing.decode_s *= f;
    timing.filter_s *= f;
    timing.evaluation_s *= f;
  }
  r.timing = timing;
  r.truth_record = sim.run_truth().record;
  if (keep_residuals)
    r.residuals = std::move(residuals);
  const auto& c = pipe.ekf().counters();
  r.counters = {
      {"ekf_imu_applied", double(c.imu.applied)},
      {"ekf_inclinometer_applied", double(c.inclinometer.applied)},
      {"ekf_inclinometer_rejected_gate", double(c.inclinometer.rejected_gate)},
      {"ekf_gnss_position_applied", double(c.gnss_position.applied + c.gnss_position.applied_late)},
      {"ekf_gnss_position_rejected_gate", double(c.gnss_position.rejected_gate)},
      {"ekf_gnss_heading_rejected_gate", double(c.gnss_heading.rejected_gate)},
      {"ekf_gnss_velocity_rejected_gate", double(c.gnss_velocity.rejected_gate)},
      {"ekf_outages", double(c.outages)},
      {"ekf_covariance_repairs", double(c.covariance_repairs)},
      {"ekf_restarts", double(c.restarts)},
      {"stim300_crc_failures", double(pipe.stim300_driver().framer_stats().crc_failures)},
      {"gnss_epochs", double(pipe.gnss_driver().stats().epochs)},
  };
  if (smoothed_i >= 0) {
    r.counters.emplace_back("smoothed_nodes", double(nodes.size()));
    r.counters.emplace_back("smoothed_nodes_without_truth", double(nodes_without_truth));
  }
  return r;
}

StudyResult run_study(const MonteCarloSetup& s, std::size_t first_run, const RunnerOptions& ro,
                      double* statistics_wall_s) {
  // One shard of N = 1 whose records go straight into the accumulator (eval/shard.h).
  const MonteCarloSetup setup = montecarlo_study_setup(s);
  StudyAccumulator acc(setup.study, montecarlo_epochs(setup), ro.runs, first_run);
  run_shard(setup, first_run, ro.runs, Shard{}, ro,
            [&](std::size_t i, RunRecord&& r) { acc.add(i, std::move(r)); });
  return finish_study(acc, statistics_wall_s);
}

} // namespace asvnav::eval
