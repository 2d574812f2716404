// A Monte Carlo run uses the live pipeline: the raw streams of a run, written to a recording
// as `asvnav simulate --raw` writes it and fed back through nav::Pipeline the way
// `asvnav filter` reads a recording, give bit-identical EKF and complementary filter estimates
// to those inside montecarlo_run (whose extra sinks for residuals, NIS and the raw sensors must
// not change anything). The threaded pipeline (decoder on its own thread) gives the same.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "asvnav/core/error.h"
#include "asvnav/eval/mc_run.h"
#include "asvnav/io/filter_config.h"
#include "asvnav/io/recording.h"
#include "asvnav/io/scenario_config.h"
#include "asvnav/io/sensor_config.h"
#include "default_setup.h"

using namespace asvnav;
using namespace asvnav::eval;
using namespace asvnav::nav;

namespace {

MonteCarloSetup setup_30s() {
  MonteCarloSetup s = asvnav::testing::default_setup(
      (std::filesystem::path(ASVNAV_TEST_DATA_DIR) / "montecarlo-30s.yaml").string());
  s.scenario.duration_s = 15.0; // long enough for several hundred GNSS epochs of residuals
  s.seed = 5;
  return s;
}

template <class M> bool same_bits(const M& a, const M& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

bool same_estimate(const filter::Estimate& a, const filter::Estimate& b) {
  const double na[] = {a.nis_imu,          a.nis_inclinometer,  a.nis_gnss_position,
                       a.nis_gnss_heading, a.nis_gnss_velocity, a.time_since_fix_s};
  const double nb[] = {b.nis_imu,          b.nis_inclinometer,  b.nis_gnss_position,
                       b.nis_gnss_heading, b.nis_gnss_velocity, b.time_since_fix_s};
  return a.t_ns == b.t_ns && a.mode == b.mode && same_bits(a.x, b.x) &&
         same_bits(a.sigma, b.sigma) && std::memcmp(na, nb, sizeof na) == 0;
}

} // namespace

TEST(MonteCarloPipeline, RunEqualsPipelineOnTheRecordedStreams) {
  const MonteCarloSetup S = setup_30s();
  const std::size_t run = 3;

  // mc_run's path, with residuals on (run 0's configuration).
  std::vector<PipelineEpoch> a;
  const RunRecord rec =
      montecarlo_run(S, run, true, [&](const PipelineEpoch& e) { a.push_back(e); });
  ASSERT_GT(a.size(), 2000u); // 15 s at 200 Hz, minus the wait for the first fix
  ASSERT_FALSE(rec.residuals.empty());
  EXPECT_GT(rec.residuals[0].values.size(), 50u); // 5 Hz GNSS

  // The same run's streams through a recording, read back as `asvnav filter` does.
  const RawStreams streams = montecarlo_simulate(S, run);
  const auto dir = std::filesystem::temp_directory_path() / "asvnav_mc_pipeline_rec";
  std::filesystem::remove_all(dir);
  {
    io::RecordingManifest m;
    m.software_version = "test";
    m.start_time_utc = "2026-06-01T10:00:00Z";
    m.devices = {{"stim300", "stim300.bin", "stim300-0x93", 921600},
                 {"gnss", "gnss.nmea", "nmea0183", 115200},
                 {"encoders", "encoders.txt", "asvnav-enc", 115200}};
    io::RecordingWriter w(dir.string(), m);
    for (std::size_t d = 0; d < 3; ++d)
      for (std::size_t i = 0; i < streams.device[d].t.size(); ++i)
        w.write(d, streams.device[d].t[i], streams.device[d].chunk(i));
    w.close();
  }
  std::vector<PipelineEpoch> b;
  {
    io::RecordingReader r(dir.string());
    Pipeline p(montecarlo_pipeline_options(S, streams.origin));
    p.set_epoch_sink([&](const PipelineEpoch& e) { b.push_back(e); });
    io::RecordingChunk c;
    while (r.next(c))
      p.feed(static_cast<PipelineDevice>(c.device), c.bytes, c.t_ns);
    p.finish();
  }
  std::filesystem::remove_all(dir);

  ASSERT_EQ(a.size(), b.size());
  std::size_t first_bad = a.size();
  for (std::size_t i = 0; i < a.size() && first_bad == a.size(); ++i)
    if (!same_estimate(a[i].ekf, b[i].ekf) ||
        !same_bits(a[i].complementary.x, b[i].complementary.x))
      first_bad = i;
  EXPECT_EQ(first_bad, a.size()) << "first differing epoch " << first_bad;

  // The comparison can fail: another run's streams give other estimates.
  std::vector<PipelineEpoch> c;
  montecarlo_run(S, run + 1, false, [&](const PipelineEpoch& e) { c.push_back(e); });
  ASSERT_FALSE(c.empty());
  bool any_diff = c.size() != a.size();
  for (std::size_t i = 0; !any_diff && i < a.size(); ++i)
    any_diff = !same_estimate(a[i].ekf, c[i].ekf);
  EXPECT_TRUE(any_diff);
}

TEST(MonteCarloPipeline, ChunksMergedInReceiveOrderTiesByDevice) {
  RawStreams s;
  auto add = [&](int d, TimeNs t, std::uint8_t v) {
    auto& dev = s.device[d];
    dev.bytes.push_back(v);
    dev.t.push_back(t);
    dev.end.push_back(static_cast<std::uint32_t>(dev.bytes.size()));
  };
  add(0, 10, 1);
  add(0, 20, 2);
  add(1, 10, 3);
  add(1, 15, 4);
  add(2, 5, 5);
  add(2, 20, 6);
  std::vector<int> order;
  s.for_each_chunk([&](PipelineDevice, TimeNs, std::span<const std::uint8_t> b) {
    ASSERT_EQ(b.size(), 1u);
    order.push_back(b[0]);
  });
  EXPECT_EQ(order, (std::vector<int>{5, 1, 3, 4, 2, 6}));
}

namespace {

struct PipelineRun {
  std::vector<PipelineEpoch> epochs;
  PipelineStats stats;
  std::optional<geo::GeodeticPoint> gnss_reference;
};

void expect_same_runs(const PipelineRun& a, const PipelineRun& b) {
  ASSERT_EQ(a.epochs.size(), b.epochs.size());
  std::size_t first_bad = a.epochs.size();
  for (std::size_t i = 0; i < a.epochs.size() && first_bad == a.epochs.size(); ++i)
    if (!same_estimate(a.epochs[i].ekf, b.epochs[i].ekf) ||
        !same_bits(a.epochs[i].complementary.x, b.epochs[i].complementary.x))
      first_bad = i;
  EXPECT_EQ(first_bad, a.epochs.size()) << "first differing epoch " << first_bad;
  EXPECT_EQ(a.stats.imu_samples, b.stats.imu_samples);
  EXPECT_EQ(a.stats.gnss_epochs, b.stats.gnss_epochs);
  EXPECT_EQ(a.stats.encoder_lines, b.stats.encoder_lines);
  for (int d = 0; d < 3; ++d)
    EXPECT_EQ(a.stats.bytes[d], b.stats.bytes[d]);
  EXPECT_EQ(a.stats.first_t_ns, b.stats.first_t_ns);
  EXPECT_EQ(a.stats.last_t_ns, b.stats.last_t_ns);
  ASSERT_TRUE(a.gnss_reference && b.gnss_reference);
  EXPECT_EQ(a.gnss_reference->lat_deg, b.gnss_reference->lat_deg);
  EXPECT_EQ(a.gnss_reference->lon_deg, b.gnss_reference->lon_deg);
  EXPECT_EQ(a.gnss_reference->h_m, b.gnss_reference->h_m);
}

} // namespace

// run_threaded (decoder on a second thread) gives the same estimates, bit for bit, and the
// same counts as feed() on one thread; errors on either side come back to the caller.
TEST(MonteCarloPipeline, ThreadedRunEqualsFeedAndPassesErrorsOn) {
  const MonteCarloSetup S = setup_30s();
  const RawStreams streams = montecarlo_simulate(S, 2);
  std::vector<DeviceChunk> chunks;
  streams.for_each_chunk([&](PipelineDevice d, TimeNs t, std::span<const std::uint8_t> b) {
    chunks.push_back({d, t, std::vector<std::uint8_t>(b.begin(), b.end())});
  });
  ASSERT_GT(chunks.size(), 1000u);
  const PipelineOptions po = montecarlo_pipeline_options(S, streams.origin);

  PipelineRun a;
  {
    Pipeline p(po);
    p.set_epoch_sink([&](const PipelineEpoch& e) { a.epochs.push_back(e); });
    for (const DeviceChunk& c : chunks)
      p.feed(c.device, c.bytes, c.t_ns);
    p.finish();
    a.stats = p.stats();
    a.gnss_reference = p.gnss_reference();
  }
  ASSERT_GT(a.epochs.size(), 2000u);

  auto source_from = [&](std::size_t& i, std::size_t throw_at) {
    return [&chunks, &i, throw_at](DeviceChunk& c) {
      if (i == throw_at)
        throw FileError("test source: read failed");
      if (i == chunks.size())
        return false;
      c = chunks[i++];
      return true;
    };
  };
  PipelineRun b;
  {
    Pipeline p(po);
    std::optional<geo::GeodeticPoint> ref_in_sink;
    p.set_epoch_sink([&](const PipelineEpoch& e) {
      b.epochs.push_back(e);
      if (p.gnss_reference())
        ref_in_sink = p.gnss_reference();
    });
    std::size_t i = 0;
    run_threaded(p, source_from(i, SIZE_MAX));
    EXPECT_EQ(i, chunks.size());
    b.stats = p.stats();
    b.gnss_reference = p.gnss_reference();
    // The reference reaches the estimator side with the events (read in the sink).
    ASSERT_TRUE(ref_in_sink);
    EXPECT_EQ(ref_in_sink->lat_deg, b.gnss_reference->lat_deg);
  }
  expect_same_runs(a, b);

  // A failing source: its error is rethrown once the decoder thread has ended, after the
  // events decoded before it were applied.
  {
    Pipeline p(po);
    std::size_t n = 0, i = 0;
    p.set_epoch_sink([&](const PipelineEpoch&) { ++n; });
    EXPECT_THROW(run_threaded(p, source_from(i, chunks.size() / 2)), FileError);
    EXPECT_EQ(i, chunks.size() / 2);
    EXPECT_GT(n, a.epochs.size() / 4);
    EXPECT_LT(n, a.epochs.size());
  }
  // A failing sink on the estimator side: its error is rethrown, the decoder stops.
  {
    Pipeline p(po);
    std::size_t n = 0, i = 0;
    p.set_epoch_sink([&](const PipelineEpoch&) {
      if (++n == 100)
        throw Error("test sink: output failed");
    });
    EXPECT_THROW(run_threaded(p, source_from(i, SIZE_MAX)), Error);
    EXPECT_EQ(n, 100u);
    EXPECT_LT(i, chunks.size());
  }
  // stop() ends the run early.
  {
    Pipeline p(po);
    std::size_t n = 0, i = 0;
    p.set_epoch_sink([&](const PipelineEpoch&) { ++n; });
    run_threaded(p, source_from(i, SIZE_MAX), [&] { return n >= 500; });
    EXPECT_GE(n, 500u);
    EXPECT_LT(n, a.epochs.size());
  }
}

// The EKF predicts one filter period per 200 Hz IMU sample and stamps the result with the
// sample's time, so every output must follow its predecessor by one period (the STIM300 block
// means of thesis 4.2). The stream ends with the scenario's last 2 kHz sample: a block the end
// of the stream cut short is not a 200 Hz sample, and an output made from it is a period of
// prediction stamped a fraction of a period later (in waves: the attitude error of the last
// evaluation epoch four times its neighbours').
TEST(MonteCarloPipeline, EveryEkfOutputFollowsItsPredecessorByOnePeriod) {
  MonteCarloSetup S = setup_30s();
  S.scenario.duration_s = 3.0; // ends with one 2 kHz sample after the last complete block
  std::vector<TimeNs> t;
  const RunRecord rec =
      montecarlo_run(S, 0, false, [&](const PipelineEpoch& e) { t.push_back(e.ekf.t_ns); });
  ASSERT_GT(t.size(), 100u);
  const TimeNs Ts = s_to_ns(S.ekf.Ts_s);
  std::size_t off_grid = 0;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (std::llabs(t[i] - t[i - 1] - Ts) > Ts / 100) {
      ++off_grid;
      ADD_FAILURE() << "output " << i << " at " << ns_to_s(t[i]) << " s, "
                    << ns_to_s(t[i] - t[i - 1]) * 1e3 << " ms after the previous one";
    }
  EXPECT_EQ(off_grid, 0u);
  // The last evaluation epoch (t = duration) still has the EKF's error: the last output is
  // within one period before it.
  EXPECT_GE(t.back(), s_to_ns(S.scenario.duration_s) - Ts);
  ASSERT_EQ(rec.epochs, montecarlo_epochs(S));
  EXPECT_TRUE(std::isfinite(rec.estimators.at(0).err[(rec.epochs - 1) * kStateChannels]));
}

// The residuals of thesis app. H are the EKF's innovations z - h(x_{k|k-1}) (thesis eq. 4.13):
// in waves, a residual formed from the previous epoch's posterior instead carries the rate
// change over one period, omega_dot * Ts (several mrad/s against a gyro noise of about
// 0.6 mrad/s), so it would differ from the innovation at every epoch.
TEST(MonteCarloPipeline, ResidualsAreTheEkfInnovations) {
  MonteCarloSetup S = setup_30s();
  S.scenario = io::load_scenario_file(
      (std::filesystem::path(ASVNAV_SOURCE_DIR) / "config/scenarios/reference-disturbed.yaml")
          .string());
  S.scenario.duration_s = 8.0;
  const RawStreams streams = montecarlo_simulate(S, 2);
  Pipeline p(montecarlo_pipeline_options(S, streams.origin));
  struct Residual {
    ResidualChannel c;
    TimeNs t;
    std::vector<double> v;
  };
  std::vector<Residual> res;
  p.set_residual_sink([&](ResidualChannel c, TimeNs t, std::span<const double> v) {
    res.push_back({c, t, {v.begin(), v.end()}});
  });
  std::vector<filter::Estimate> epochs;
  p.set_epoch_sink([&](const PipelineEpoch& e) { epochs.push_back(e.ekf); });
  streams.for_each_chunk(
      [&](PipelineDevice d, TimeNs t, std::span<const std::uint8_t> b) { p.feed(d, b, t); });
  p.finish();
  ASSERT_GT(epochs.size(), 1000u);

  // Every epoch's IMU innovation is the gyro and accelerometer residual at its time, bit for
  // bit, in the order of the epochs.
  std::vector<const Residual*> gyro, accel;
  std::size_t position = 0;
  for (const Residual& r : res) {
    if (r.c == ResidualChannel::kGyro)
      gyro.push_back(&r);
    if (r.c == ResidualChannel::kAccel)
      accel.push_back(&r);
    if (r.c == ResidualChannel::kGnssPosition)
      position += 1;
  }
  std::vector<const filter::Estimate*> with_imu;
  for (const filter::Estimate& e : epochs)
    if (e.innovation_imu.allFinite())
      with_imu.push_back(&e);
  ASSERT_GT(with_imu.size(), epochs.size() / 2);
  ASSERT_EQ(gyro.size(), with_imu.size());
  ASSERT_EQ(accel.size(), with_imu.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < gyro.size(); ++i) {
    const filter::Estimate& e = *with_imu[i];
    bool same = gyro[i]->t == e.t_ns && accel[i]->t == e.t_ns;
    for (int k = 0; k < 3; ++k)
      same =
          same && gyro[i]->v[k] == e.innovation_imu(k) && accel[i]->v[k] == e.innovation_imu(3 + k);
    differ += same ? 0 : 1;
  }
  EXPECT_EQ(differ, 0u);

  // One GNSS position residual per update the EKF made (accepted or gated), the initialising
  // fix not counted.
  const filter::ChannelCounters& c = p.ekf().counters().gnss_position;
  ASSERT_GT(c.applied, 20u);
  EXPECT_EQ(position, c.applied + c.rejected_gate - 1);
}
