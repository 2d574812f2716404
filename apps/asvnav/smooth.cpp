// `asvnav smooth --recording DIR [--config FILE] --out DIR`: the INS's fixed-interval smoother
// (filter/smoother.h, docs/filter.md, "The smoother") on a recording. The forward pass is the
// pipeline of `asvnav filter` with the INS; its nodes go to a file in the output folder as the
// INS hands them on; the backward pass reads them from the last to the first; the delayed heave
// is the real-time heave's high-pass run backwards over the smoothed height during the backward
// pass and forwards again while estimates.csv is written, which makes it zero-phase. Memory stays
// bounded: one block of nodes and one of rows at a time (io/smoother_store.h). Writes
// estimates.csv (the columns of `asvnav filter`, at the nodes), summary.json and
// config.used.yaml; for simulated recordings also the errors of the smoothed and of the forward
// solution against the truth at the nodes, and of the delayed heave.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "asvnav/core/error.h"
#include "asvnav/core/rotation.h"
#include "asvnav/core/time.h"
#include "asvnav/core/units.h"
#include "asvnav/filter/ins.h"
#include "asvnav/filter/smoother.h"
#include "asvnav/geo/local_ned.h"
#include "asvnav/io/csv_writer.h"
#include "asvnav/io/filter_config.h"
#include "asvnav/io/output.h"
#include "asvnav/io/recording.h"
#include "asvnav/io/smoother_store.h"
#include "asvnav/nav/heave.h"
#include "asvnav/nav/pipeline.h"
#include "command.h"
#include "filter_support.h"

namespace asvnav::app::smooth_command {
namespace {

using namespace asvnav;
using app::kColEta;
using app::kColHeave;
using app::kColT;
using app::kRow;
using S = filter::StateID;

struct Options {
  std::string recording, out;
  app::PipelineFiles files;
};

// What a node carries beside its record: the forward filter's position and attitude at the
// node's epoch, as `asvnav filter` wrote them (NaN if there was no output at that epoch).
constexpr std::size_t kFwd = 6, kNodeWidth = io::kPackedNodeSize + kFwd;
// A row of the backward pass: the estimates.csv row, the backward high-pass of the smoothed
// height (in the GNSS driver's frame for the file, in the simulation's for the error) and of the
// truth's, whether there is truth, the forward filter's and the truth's position and attitude.
enum : std::size_t {
  kBackHeave = kRow,
  kBackHeaveSim,
  kBackHeaveTruth,
  kBackHasTruth,
  kBackFwd,
  kBackTruth = kBackFwd + 6,
  kBackWidth = kBackTruth + 6
};

struct ErrorSet {
  std::vector<double> roll, pitch, heading, horizontal;
  void add(const double* eta, const Vector3d& p_sim, const Vector6d& truth) {
    roll.push_back(rad2deg(std::abs(core::wrap_angle(eta[3] - truth(3)))));
    pitch.push_back(rad2deg(std::abs(eta[4] - truth(4))));
    heading.push_back(rad2deg(std::abs(core::wrap_angle(eta[5] - truth(5)))));
    horizontal.push_back((p_sim.head<2>() - truth.head<2>()).norm());
  }
  void write(io::Json& j, const std::string& prefix) const {
    const std::vector<double>* cols[4] = {&roll, &pitch, &heading, &horizontal};
    const char* names[4] = {"roll_error_", "pitch_error_", "heading_error_", "horizontal_error_"};
    const char* units[4] = {"_deg", "_deg", "_deg", "_m"};
    for (int k = 0; k < 4; ++k) {
      j[prefix + names[k] + "rmse" + units[k]] = app::rmse(*cols[k]);
      j[prefix + names[k] + "p95" + units[k]] = app::percentile(*cols[k], 0.95);
    }
  }
};

int run(const Options& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  io::FilterConfig fc;
  nav::PipelineOptions po = app::pipeline_options(o.files, "ins", fc);
  po.run_both = false;
  io::RecordingReader rec(o.recording);
  const io::SimulationTruth sim_truth = io::simulation_truth(rec);
  // The truth first: a bad truth file stops the run before any output.
  const app::Truth truth =
      sim_truth.truth_path.empty() ? app::Truth{} : app::read_truth(sim_truth.truth_path);
  const bool have_truth = truth.rows() > 0;
  io::make_dir(o.out);
  io::write_text(o.out + "/config.used.yaml",
                 app::config_used_header("smooth", o.recording, o.files) +
                     io::filter_config_to_yaml(fc));

  // ---- The forward pass.
  io::RowFile nodes(o.out + "/.smoother-nodes.bin", kNodeWidth);
  nav::Pipeline p(po);
  struct FwdRow {
    TimeNs t;
    double eta[6];
  };
  std::deque<FwdRow> recent; // the forward filter's output of the last epochs
  std::vector<double> buf(kNodeWidth);
  p.ins().enable_smoothing([&](const filter::SmootherNode& n) {
    while (!recent.empty() && recent.front().t < n.t_ns)
      recent.pop_front();
    io::pack_node(n, buf.data());
    for (std::size_t k = 0; k < kFwd; ++k)
      buf[io::kPackedNodeSize + k] =
          !recent.empty() && recent.front().t == n.t_ns ? recent.front().eta[k] : kNaN;
    nodes.append(buf.data());
  });
  p.set_epoch_sink([&](const nav::PipelineEpoch& e) {
    if (e.ins.mode == filter::Mode::kUninitialised)
      return;
    FwdRow r{e.ins.t_ns, {}};
    for (int k = 0; k < 6; ++k)
      r.eta[k] = e.ins.x(k);
    recent.push_back(r);
  });
  app::RecordingSource source(rec);
  nav::run_threaded(p, [&](nav::DeviceChunk& c) { return source(c); });
  p.ins().finish_smoothing();
  if (nodes.size() == 0)
    throw Error("asvnav smooth: the INS never started on " + o.recording +
                " (no GNSS fix with a heading after an inclinometer sample): nothing to smooth");
  const auto wall1 = std::chrono::steady_clock::now();

  // ---- The backward pass, last node first.
  const double t0 = ns_to_s(rec.manifest().start_host_ns);
  std::optional<geo::NedTransform> to_sim;
  if (sim_truth.origin && p.gnss_reference())
    to_sim.emplace(geo::LocalNed(*p.gnss_reference()), geo::LocalNed(*sim_truth.origin));
  const double T_node = fc.ins.smoother_node_interval_s;
  const nav::HeaveOptions heave_opt;
  nav::HeaveFilter back(heave_opt, T_node), back_sim(heave_opt, T_node),
      back_truth(heave_opt, T_node);
  io::RowFile rows(o.out + "/.smoother-rows.bin", kBackWidth);
  std::vector<double> row(kBackWidth);
  filter::SmootherNode node;
  filter::SmoothedError next;
  TimeNs t_written = 0;
  bool written = false;
  std::size_t truth_hint = 0;
  for (std::size_t i = nodes.size(); i-- > 0;) {
    nodes.read(i, buf.data());
    io::unpack_node(buf.data(), node);
    const filter::SmoothedError s = filter::rts_step(node, next);
    next = s;
    // A node closed at the last epoch shares its time with the last node, the filter's
    // state after that epoch's updates: the file has the last node's row.
    if (written && node.t_ns == t_written)
      continue;
    t_written = node.t_ns;
    written = true;
    const filter::Estimate e = filter::smoothed_estimate(node, s, fc.ekf);
    std::fill(row.begin(), row.end(), kNaN);
    std::size_t c = 0;
    row[c++] = ns_to_s(node.t_ns);
    for (int k = 0; k < 12; ++k)
      row[c++] = e.x(k);
    for (int k = 0; k < 12; ++k)
      row[c++] = e.sigma(k);
    row[c] = static_cast<double>(node.mode); // the other columns of the filter's rows stay NaN
    const Vector3d p_cg = e.x.segment<3>(S::kPos);
    const Vector3d p_sim = to_sim ? (*to_sim)(p_cg) : p_cg;
    row[kBackHeave] = back.update(p_cg(2));
    row[kBackHeaveSim] = back_sim.update(p_sim(2));
    Vector6d eta_true;
    const bool truth_here =
        have_truth && app::truth_at(truth, row[kColT] - t0, eta_true, truth_hint);
    row[kBackHasTruth] = truth_here ? 1.0 : 0.0;
    if (truth_here) {
      row[kBackHeaveTruth] = back_truth.update(eta_true(2));
      for (int k = 0; k < 6; ++k)
        row[kBackTruth + static_cast<std::size_t>(k)] = eta_true(k);
    }
    for (std::size_t k = 0; k < kFwd; ++k)
      row[kBackFwd + k] = buf[io::kPackedNodeSize + k];
    rows.append(row.data());
  }
  const std::uint64_t node_bytes = nodes.bytes();

  // ---- Chronological output: estimates.csv with the delayed heave, and the errors.
  const std::vector<std::string> cols = app::estimate_columns();
  io::CsvWriter csv(o.out + "/estimates.csv", cols);
  nav::HeaveFilter fwd(heave_opt, T_node), fwd_sim(heave_opt, T_node), fwd_truth(heave_opt, T_node);
  ErrorSet smoothed, forward;
  std::vector<double> heave_err, heave_true;
  for (std::size_t i = rows.size(); i-- > 0;) {
    rows.read(i, row.data());
    // The backward pass's output is a heave (up); the forward pass takes a down position.
    row[kColHeave] = fwd.update(-row[kBackHeave]);
    const double h_sim = fwd_sim.update(-row[kBackHeaveSim]);
    csv.row(row.data(), kRow);
    if (row[kBackHasTruth] == 0.0)
      continue;
    Vector6d eta_true;
    for (int k = 0; k < 6; ++k)
      eta_true(k) = row[kBackTruth + static_cast<std::size_t>(k)];
    const double h_true = fwd_truth.update(-row[kBackHeaveTruth]);
    heave_err.push_back(h_sim - h_true);
    heave_true.push_back(h_true);
    const double* eta = row.data() + kColEta;
    Vector3d p(eta[0], eta[1], eta[2]);
    smoothed.add(eta, to_sim ? (*to_sim)(p) : p, eta_true);
    const double* f = row.data() + kBackFwd;
    if (std::isfinite(f[0])) {
      Vector3d pf(f[0], f[1], f[2]);
      forward.add(f, to_sim ? (*to_sim)(pf) : pf, eta_true);
    }
  }
  csv.close();
  const auto wall2 = std::chrono::steady_clock::now();

  const double duration = ns_to_s(p.stats().last_t_ns - p.stats().first_t_ns);
  const double wall = std::chrono::duration<double>(wall2 - wall0).count();
  io::Json j;
  j["recording"] = o.recording;
  j["estimator"] = "ins";
  j["duration_s"] = duration;
  j["nodes"] = rows.size();
  j["node_interval_s"] = T_node;
  j["node_file_bytes"] = node_bytes;
  j["wall_time_s"] = wall;
  j["forward_wall_time_s"] = std::chrono::duration<double>(wall1 - wall0).count();
  j["backward_wall_time_s"] = std::chrono::duration<double>(wall2 - wall1).count();
  j["realtime_factor"] = wall > 0 ? duration / wall : 0.0;
  j["imu_samples"] = p.stats().imu_samples;
  j["gnss_epochs"] = p.stats().gnss_epochs;
  j["replays"] = p.ins().counters().replays;
  if (have_truth) {
    j["truth_epochs"] = smoothed.roll.size();
    smoothed.write(j, "");
    forward.write(j, "filter_");
    // The delayed heave against the truth's through the same zero-phase filter; the target
    // (the usual delayed-heave specification): RMS error at most 2 cm or 2 % of the significant
    // heave, 4 standard deviations of the truth's heave.
    const double hs = 4.0 * app::rmse(heave_true);
    j["delayed_heave_error_rms_m"] = app::rmse(heave_err);
    j["significant_heave_m"] = hs;
    j["delayed_heave_target_m"] = std::isnan(hs) ? 0.02 : std::max(0.02, 0.02 * hs);
  }
  io::write_json(o.out + "/summary.json", j);
  std::printf("asvnav smooth: %.1f s of data in %.3f s (%.0fx real time), %zu nodes, %.1f MB of "
              "nodes on disk\n",
              duration, wall, wall > 0 ? duration / wall : 0.0, rows.size(),
              static_cast<double>(node_bytes) / 1e6);
  return 0;
}

app::Registrar reg("smooth",
                   "Forward INS and backward RTS smoother over a recording, with delayed heave",
                   [](CLI::App& sub) {
                     auto o = std::make_shared<Options>();
                     sub.add_option("--recording", o->recording, "recording folder")->required();
                     sub.add_option("--config", o->files.config, "filter configuration YAML");
                     sub.add_option("--vessel", o->files.vessel, "vessel parameter YAML");
                     sub.add_option("--stim300", o->files.stim300, "STIM300 sensor YAML");
                     sub.add_option("--gnss", o->files.gnss, "GNSS sensor YAML");
                     sub.add_option("--out", o->out, "output folder")->required();
                     return [o] { return run(*o); };
                   });

} // namespace
} // namespace asvnav::app::smooth_command
