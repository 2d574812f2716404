// `asvnav filter --recording DIR [--config FILE] [--estimator ekf|ins] --out DIR`: the live
// pipeline on a recording (frame and decode, average, convert, the navigation estimator and the
// complementary filter). In a build with ROS, `asvnav filter --bag FILE` runs the estimators on
// a bag's sensor topics, as the node's fusion-only mode does (docs/ros.md). Writes estimates.csv,
// summary.json and config.used.yaml; for simulated recordings (manifest "simulation" with a
// truth_file) also the errors against the truth. Three threads: reading and decoding
// (nav::run_threaded), the estimators, and the output (the truth comparison and
// estimates.csv, fed with blocks of rows).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "asvnav/core/bounded_queue.h"
#include "asvnav/core/error.h"
#include "asvnav/core/rotation.h"
#include "asvnav/core/time.h"
#include "asvnav/core/units.h"
#include "asvnav/geo/local_ned.h"
#include "asvnav/io/csv_writer.h"
#include "asvnav/io/filter_config.h"
#include "asvnav/io/numeric_table.h"
#include "asvnav/io/output.h"
#include "asvnav/io/recording.h"
#include "asvnav/io/sensor_config.h"
#include "asvnav/io/vessel_config.h"
#include "asvnav/nav/heave.h"
#include "asvnav/nav/pipeline.h"
#include "asvnav/nav/solution.h"
#include "command.h"
#include "filter_support.h"
#ifdef ASVNAV_WITH_ROS
#include "bag.h"
#include "fusion.h"
#endif

namespace asvnav::app::filter_command {
namespace {

using namespace asvnav;
using app::estimate_columns;
using app::kColCf;
using app::kColEta;
using app::kColHeave;
using app::kColT;
using app::kRow;
using app::percentile;
using app::read_truth;
using app::rmse;
using app::Truth;
using app::truth_at;
using S = filter::StateID;

struct Options {
  std::string recording, bag, out;
  app::PipelineFiles files;
  std::string estimator = "ins";
  int decimate = 1;
};

io::Json channel_json(const filter::ChannelCounters& c) {
  return io::Json{{"received", c.received},
                  {"applied", c.applied},
                  {"applied_late", c.applied_late},
                  {"rejected_invalid", c.rejected_invalid},
                  {"rejected_time", c.rejected_time},
                  {"rejected_gate", c.rejected_gate},
                  {"rejected_too_late", c.rejected_too_late},
                  {"reacquisitions", c.reacquisitions}};
}

// Blocks of estimate rows from the estimators (producer) to the output thread (consumer),
// through a core::BoundedQueue.
struct RowBlock {
  double* rows = nullptr; ///< row after row, kRow values each, in the block pool
  std::size_t n = 0;      ///< values written
  std::optional<geo::GeodeticPoint> gnss_ref; ///< the GNSS driver's {n} reference, once known
};

// The errors against the truth, epoch after epoch, kCols values each.
struct Errors {
  enum Col : std::size_t {
    kRoll,
    kPitch,
    kHead,
    kHor,
    kCfRoll,
    kCfPitch,
    kCfHead,
    kHeave,      ///< heave error [m]
    kTruthHeave, ///< the truth's heave [m]
    kTime,       ///< since the first epoch [s]
    kCols
  };
  std::vector<double> rows;
  std::size_t size() const { return rows.size() / kCols; }
  std::vector<double> column(Col k) const {
    std::vector<double> v(size());
    for (std::size_t i = 0; i < v.size(); ++i)
      v[i] = rows[i * kCols + k];
    return v;
  }
};

// summary.json without the truth comparison: the run's duration, times, counters of the
// pipeline and of each estimator channel, and the water current at the end.
io::Json run_summary(const Options& o, const nav::Pipeline& p, double wall,
                     const nav::ThreadedRunTimes& times, double out_cpu_s, std::uint64_t n) {
  const filter::Counters& c = p.navigation().counters();
  const nav::PipelineStats& st = p.stats();
  const double duration = ns_to_s(st.last_t_ns - st.first_t_ns);
  io::Json j;
  if (o.bag.empty())
    j["recording"] = o.recording;
  else
    j["bag"] = o.bag;
  j["duration_s"] = duration;
  j["wall_time_s"] = wall;
  j["realtime_factor"] = wall > 0 ? duration / wall : 0.0;
  j["cpu_time_s"] = io::Json{{"decoding", times.decoder_cpu_s},
                             {"estimators", times.estimator_cpu_s},
                             {"output", out_cpu_s}};
  j["epochs"] = n;
  j["estimator"] = nav::estimator_name(p.options().estimator);
  j["initialised"] = p.navigation().initialised();
  j["final_mode"] = static_cast<int>(p.navigation().estimate().mode);
  j["imu_samples"] = st.imu_samples;
  j["imu_samples_invalid"] = st.imu_samples_invalid;
  j["gnss_epochs"] = st.gnss_epochs;
  j["encoder_lines"] = st.encoder_lines;
  j["encoder_lines_bad"] = st.encoder_lines_bad;
  j["stim300_datagrams"] = p.stim300_driver().framer_stats().frames_accepted;
  j["stim300_crc_failures"] = p.stim300_driver().framer_stats().crc_failures;
  j["gnss_outages"] = c.outages;
  j["gnss_outage_time_s"] = c.outage_time_s;
  j["gnss_no_fix"] = c.gnss_no_fix;
  j["predict_steps"] = c.predict_steps;
  j["imu_gaps"] = c.imu_gaps;
  j["replays"] = c.replays;
  j["replayed_epochs"] = c.replayed_epochs;
  j["covariance_repairs"] = c.covariance_repairs;
  j["restarts"] = c.restarts;
  {
    // The water current at the end (north, east in {n}) and its sigma (the INS estimates it
    // with its model aiding only; without, it stays at zero with zero sigma).
    using S = filter::StateID;
    const filter::Estimate e = p.navigation().estimate();
    j["water_current_n_m_per_s"] = io::Json::array({e.x(S::kCurrent), e.x(S::kCurrent + 1)});
    j["water_current_sigma_m_per_s"] =
        io::Json::array({e.sigma(S::kCurrent), e.sigma(S::kCurrent + 1)});
  }
  j["updates"] = io::Json{{"imu", channel_json(c.imu)},
                          {"inclinometer", channel_json(c.inclinometer)},
                          {"gnss_position", channel_json(c.gnss_position)},
                          {"gnss_heading", channel_json(c.gnss_heading)},
                          {"gnss_velocity", channel_json(c.gnss_velocity)},
                          {"thruster", channel_json(c.thruster)},
                          {"vessel_model", channel_json(c.vessel_model)}};
  return j;
}

// The errors against the truth (summary.json): per column the RMSE and the 95th percentile.
void add_truth_errors(io::Json& j, const Errors& err) {
  j["truth_epochs"] = err.size();
  // Each column once: the RMSE, then the percentile (which reorders it); the keys in the
  // order the summary has always had.
  const Errors::Col ekf_cols[4] = {Errors::kRoll, Errors::kPitch, Errors::kHead, Errors::kHor};
  const char* p95_keys[4] = {"roll_error_p95_deg", "pitch_error_p95_deg", "heading_error_p95_deg",
                             "horizontal_error_p95_m"};
  const char* rmse_keys[4] = {"roll_error_rmse_deg", "pitch_error_rmse_deg",
                              "heading_error_rmse_deg", "horizontal_error_rmse_m"};
  double rms[4];
  for (int k = 0; k < 4; ++k) {
    std::vector<double> v = err.column(ekf_cols[k]);
    rms[k] = rmse(v);
    j[p95_keys[k]] = percentile(std::move(v), 0.95);
  }
  for (int k = 0; k < 4; ++k)
    j[rmse_keys[k]] = rms[k];
  j["complementary_roll_error_p95_deg"] = percentile(err.column(Errors::kCfRoll), 0.95);
  j["complementary_pitch_error_p95_deg"] = percentile(err.column(Errors::kCfPitch), 0.95);
  j["complementary_heading_error_p95_deg"] = percentile(err.column(Errors::kCfHead), 0.95);
  // Heave of the CG (docs/outputs.md, "Heave") once settled: the RMS error, and the significant
  // heave (4 standard deviations of the truth's heave); the real-time heave target is the
  // larger of 5 cm and 5 % of it.
  const double settle_s = nav::heave_settling_time_s(nav::HeaveOptions{});
  std::vector<double> heave_err, heave_true;
  for (std::size_t i = 0; i < err.size(); ++i) {
    const double* r = err.rows.data() + i * Errors::kCols;
    if (r[Errors::kTime] >= settle_s) {
      heave_err.push_back(r[Errors::kHeave]);
      heave_true.push_back(r[Errors::kTruthHeave]);
    }
  }
  const double rms_heave = heave_err.empty() ? kNaN : rmse(heave_err);
  const double hs = heave_true.empty() ? kNaN : 4.0 * rmse(heave_true);
  j["heave_settling_time_s"] = settle_s;
  j["heave_epochs"] = heave_err.size();
  j["heave_error_rms_m"] = rms_heave;
  j["significant_heave_m"] = hs;
  j["heave_target_m"] = std::isnan(hs) ? 0.05 : std::max(0.05, 0.05 * hs);
}

int run(const Options& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  io::FilterConfig fc;
  nav::PipelineOptions po = app::pipeline_options(o.files, o.estimator, fc);
  if (o.recording.empty() == o.bag.empty())
    throw UsageError("asvnav filter: give one of --recording and --bag");
#ifdef ASVNAV_WITH_ROS
  // A bag without asvnav's inclinometer topic: the accelerometer serves as the inclinometer.
  rosnode::FusionTopics bag_topics;
  if (!o.bag.empty() && !rosnode::bag_has_topic(o.bag, bag_topics.inclinometer)) {
    bag_topics.inclinometer.clear();
    po = rosnode::accelerometer_as_inclinometer(po);
  }
#endif

  // The index's full check runs on the output thread (below), not here before decoding starts.
  std::optional<io::RecordingReader> rec;
  if (!o.recording.empty())
    rec.emplace(o.recording, io::RecordingReader::IndexCheck::kDeferred);
  // The truth is in the simulation's {n}; the estimates are about the GNSS driver's reference
  // (the first fix unless a base station is configured): compare in the simulation's frame.
  const io::SimulationTruth sim_truth = rec ? io::simulation_truth(*rec) : io::SimulationTruth{};
  const std::string& truth_path = sim_truth.truth_path;
  std::optional<geo::LocalNed> sim_origin;
  if (sim_truth.origin)
    sim_origin.emplace(*sim_truth.origin);
  const std::vector<std::string> cols = estimate_columns();

  // The output thread: once the first rows are queued, reads the truth (before writing
  // anything, so a bad truth file stops the run with no output), writes config.used.yaml, then
  // formats estimates.csv and compares with the truth while the pipeline runs on this thread.
  const double t0 = rec ? ns_to_s(rec->manifest().start_host_ns) : 0.0;
  // 32 blocks (8192 epochs, 41 s of data): the estimators run on while the output thread reads
  // the truth.
  // The output thread, faster than the estimators, waits for 4 blocks before it resumes: one
  // wake-up (a system call and an interrupt on the estimators' side) per 4 blocks, not per block,
  // and at the end at most 3 blocks of formatting left after the estimators stop.
  constexpr std::size_t kQueueBlocks = 32, kBlockRows = 256, kBlockValues = kBlockRows * kRow;
  core::BoundedQueue<RowBlock> queue(kQueueBlocks, 4);
  // The blocks' memory: one pool. At most the 32 queued, one at the output thread and the one
  // being filled are in circulation. Blocks the output thread is done with come back through
  // `spent` and are reused before a fresh one is taken.
  constexpr std::size_t kPoolBlocks = kQueueBlocks + 2;
  std::vector<double> pool(kPoolBlocks * kBlockValues);
  std::size_t fresh_blocks = 0;
  auto fresh_block = [&] {
    if (fresh_blocks == kPoolBlocks) // cannot happen while the queue holds at most 32
      throw std::logic_error("asvnav filter: estimate row blocks exhausted");
    return RowBlock{pool.data() + kBlockValues * fresh_blocks++, 0, std::nullopt};
  };
  core::BoundedQueue<RowBlock> spent(kPoolBlocks);

  Errors err;
  bool have_truth = false;
  std::exception_ptr out_error;
  double out_cpu_s = 0.0;
  std::thread out_thread([&] {
    try {
      // The recording's index first, while the decoding thread starts: a corrupt record stops
      // the run before any file is written (and the decoding thread checks each block of
      // records again before it reads a chunk through one). Checked here rather than on open, the
      // index of a long recording does not hold up the start of decoding.
      if (rec)
        rec->check_index();
      // Then the first rows: the decoding thread and the estimators are then under way, before
      // this thread takes a core for reading the truth (the estimators wait for nothing: the
      // queue holds 8192 epochs). Started at once, it could take the core the decoding thread
      // needs to start, for up to a time slice of the scheduler's.
      RowBlock b;
      bool have = queue.pop(b);
      const Truth truth = truth_path.empty() ? Truth{} : read_truth(truth_path);
      have_truth = truth.rows() > 0;
      // One error per epoch within the truth's span: the truth's rows bound that at 200 Hz.
      err.rows.reserve((truth.rows() + 16) * Errors::kCols);
      io::make_dir(o.out);
      io::write_text(o.out + "/config.used.yaml",
                     app::config_used_header("filter", rec ? o.recording : o.bag, o.files) +
                         io::filter_config_to_yaml(fc));
      io::CsvWriter csv(o.out + "/estimates.csv", cols);
      // The GNSS driver's {n} to the simulation's, once the reference is known (exact: both
      // are Earth-fixed Cartesian frames).
      std::optional<geo::NedTransform> to_sim;
      std::uint64_t n = 0;
      std::size_t truth_row = 0;
      // The truth's heave through the filter the estimates went through, at the same epochs.
      nav::HeaveFilter truth_heave(nav::HeaveOptions{}, fc.ekf.Ts_s);
      double t_first = kNaN; // the first epoch with truth [s]
      for (; have; have = queue.pop(b)) {
        if (b.gnss_ref && sim_origin && !to_sim)
          to_sim.emplace(geo::LocalNed(*b.gnss_ref), *sim_origin);
        for (std::size_t r = 0; r + kRow <= b.n; r += kRow) {
          const double* row = b.rows + r;
          Vector6d eta;
          if (have_truth && truth_at(truth, row[kColT] - t0, eta, truth_row)) {
            const double* x = row + kColEta;
            const double* c = row + kColCf;
            Vector3d p_n(x[0], x[1], x[2]);
            if (to_sim)
              p_n = (*to_sim)(p_n);
            const double h_true = truth_heave.update(eta(2));
            if (std::isnan(t_first))
              t_first = row[kColT];
            const double e[Errors::kCols] = {rad2deg(std::abs(core::wrap_angle(x[3] - eta(3)))),
                                             rad2deg(std::abs(x[4] - eta(4))),
                                             rad2deg(std::abs(core::wrap_angle(x[5] - eta(5)))),
                                             (p_n.head<2>() - eta.head<2>()).norm(),
                                             rad2deg(std::abs(core::wrap_angle(c[0] - eta(3)))),
                                             rad2deg(std::abs(c[1] - eta(4))),
                                             rad2deg(std::abs(core::wrap_angle(c[2] - eta(5)))),
                                             row[kColHeave] - h_true,
                                             h_true,
                                             row[kColT] - t_first};
            err.rows.insert(err.rows.end(), e, e + Errors::kCols);
          }
          if (n++ % static_cast<std::uint64_t>(o.decimate) == 0)
            csv.row(row, kRow);
        }
        spent.try_push(std::move(b));
      }
      csv.close();
      out_cpu_s = thread_cpu_time_s();
    } catch (...) {
      out_error = std::current_exception();
      queue.abort();
    }
  });
  // Joins the output thread on every way out of this scope.
  struct Join {
    core::BoundedQueue<RowBlock>& q;
    std::thread& t;
    ~Join() {
      q.close();
      if (t.joinable())
        t.join();
    }
  } join{queue, out_thread};

  nav::Pipeline p(po);
  nav::SolutionMaker solution(nav::SolutionOptions{}, fc.ekf); // its heave: of the CG
  std::uint64_t n = 0;
  TimeNs first_epoch_ns = 0, last_epoch_ns = 0; // for --bag, which has no chunk times
  RowBlock block = fresh_block();
  bool out_alive = true;
  auto send = [&] {
    block.gnss_ref = p.gnss_reference();
    if (out_alive)
      out_alive = queue.push(std::move(block));
    // After an abort push() has not taken the block, and it is refilled: nobody wants its rows.
    if (out_alive && !spent.try_pop(block))
      block = fresh_block();
    // NOLINTNEXTLINE(bugprone-use-after-move): RowBlock is trivially copyable; push() copied it.
    block.n = 0;
    block.gnss_ref.reset();
  };
  p.set_epoch_sink([&](const nav::PipelineEpoch& e) {
    const filter::Estimate& k = e.navigation();
    if (n++ == 0)
      first_epoch_ns = k.t_ns;
    last_epoch_ns = k.t_ns;
    double* row = block.rows + block.n;
    block.n += kRow;
    std::size_t i = 0;
    row[i++] = ns_to_s(k.t_ns);
    for (int s = 0; s < 12; ++s)
      row[i++] = k.x(s);
    for (int s = 0; s < 12; ++s)
      row[i++] = k.sigma(s);
    row[i++] = static_cast<double>(k.mode);
    row[i++] = k.time_since_fix_s;
    row[i++] = k.nis_imu;
    row[i++] = k.nis_inclinometer;
    row[i++] = k.nis_gnss_position;
    row[i++] = k.nis_gnss_heading;
    row[i++] = k.nis_gnss_velocity;
    for (int s = 0; s < 3; ++s)
      row[i++] = e.complementary.x(S::kAtt + s);
    row[i++] = solution.update(k, e.imu, p.gnss_reference(), p.utc_clock(), p.last_fix()).heave_m;
    if (block.n == kBlockValues)
      send();
  });
  nav::ThreadedRunTimes times;
  if (rec) {
    // Reading and decoding on a second thread, the estimators on this one (nav::run_threaded).
    app::RecordingSource source(*rec);
    times = nav::run_threaded(
        p, [&](nav::DeviceChunk& c) { return source(c); }, [&] { return !out_alive; });
  } else {
#ifdef ASVNAV_WITH_ROS
    // The bag's samples in its time order into the estimators (the fusion-only mode's path).
    rosnode::Fusion fusion(p, rosnode::FusionOptions{!bag_topics.inclinometer.empty()});
    rosnode::read_fusion_inputs(o.bag, bag_topics, fusion.inputs());
    fusion.finish();
    times.estimator_cpu_s = thread_cpu_time_s();
#endif
  }
  if (out_alive)
    send();
  queue.close();
  out_thread.join();
  if (out_error)
    std::rethrow_exception(out_error);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  io::Json j = run_summary(o, p, wall, times, out_cpu_s, n);
  if (!rec) { // the span of the epochs: the bag's run has no chunks
    const double d = ns_to_s(last_epoch_ns - first_epoch_ns);
    j["duration_s"] = d;
    j["realtime_factor"] = wall > 0 ? d / wall : 0.0;
  }
  if (have_truth)
    add_truth_errors(j, err);
  const double duration = j["duration_s"].get<double>();
  io::write_json(o.out + "/summary.json", j);
  std::printf("asvnav filter: %.1f s of data in %.3f s (%.0fx real time), %llu epochs\n", duration,
              wall, wall > 0 ? duration / wall : 0.0, static_cast<unsigned long long>(n));
  return 0;
}

app::Registrar
    reg("filter", "Run the estimation pipeline (EKF or INS + complementary filter) on a recording",
        [](CLI::App& sub) {
          auto o = std::make_shared<Options>();
          auto* recording = sub.add_option("--recording", o->recording, "recording folder");
#ifdef ASVNAV_WITH_ROS
          sub.add_option("--bag", o->bag,
                         "a ROS 1 bag's sensor topics instead of a recording (docs/ros.md, "
                         "fusion-only mode; in builds with ROS only)")
              ->excludes(recording);
#else
          recording->required();
#endif
          sub.add_option("--config", o->files.config, "filter configuration YAML");
          sub.add_option("--vessel", o->files.vessel, "vessel parameter YAML");
          sub.add_option("--stim300", o->files.stim300, "STIM300 sensor YAML");
          sub.add_option("--gnss", o->files.gnss, "GNSS sensor YAML");
          sub.add_option("--estimator", o->estimator, "navigation estimator: ins (default) or ekf");
          sub.add_option("--decimate", o->decimate, "write every n-th epoch")
              ->check(CLI::PositiveNumber);
          sub.add_option("--out", o->out, "output folder")->required();
          return [o] { return run(*o); };
        });

} // namespace
} // namespace asvnav::app::filter_command
