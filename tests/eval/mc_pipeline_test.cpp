// A Monte Carlo run uses the live pipeline: the raw streams of a run, written to a recording
// as `asvnav simulate --raw` writes it and fed back through eval::Pipeline the way
// `asvnav filter` reads a recording, give bit-identical EKF and complementary filter estimates
// to those inside montecarlo_run (whose extra sinks for residuals, NIS and the raw sensors must
// not change anything).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "asvnav/eval/mc_run.h"
#include "asvnav/io/recording.h"
#include "asvnav/io/scenario_config.h"
#include "asvnav/io/sensor_config.h"

using namespace asvnav;
using namespace asvnav::eval;

namespace {

MonteCarloSetup setup_30s() {
  MonteCarloSetup s;
  s.scenario = io::load_scenario_file(std::string(ASVNAV_TEST_DATA_DIR) + "/montecarlo-30s.yaml");
  const auto stim = io::default_stim300_config();
  const auto gnss = io::default_gnss_config();
  s.sensors.stim300 = stim.emulator;
  s.sensors.gnss = gnss.emulator;
  s.stim300_driver = stim.driver;
  s.gnss_driver = gnss.driver;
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
