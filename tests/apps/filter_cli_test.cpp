// `asvnav filter` end to end on a recording made by `asvnav simulate --raw`: the whole live
// pipeline (framing, decoding, averaging, conversion, EKF, complementary filter) against the
// truth, plus its bad-input exits.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_util.h"

// Its own namespace: the CLI tests are compiled as unity files (tests/CMakeLists.txt).
namespace filter_cli_test {

namespace {

using asvnav::testing::load_json;
using asvnav::testing::run;
using asvnav::testing::source;
using asvnav::testing::tmp_path;

// One simulated recording of reference-disturbed, shared by the tests of this file.
const std::string& disturbed_recording() {
  static const std::string dir = [] {
    const std::string d = tmp_path("disturbed");
    const int rc = run("simulate --scenario " +
                       source("config/scenarios/reference-disturbed.yaml") + " --raw --out " + d)
                       .rc;
    EXPECT_EQ(rc, 0);
    return d;
  }();
  return dir;
}

// `asvnav filter` on d/recording into d/o: its exit status (-1 if it did not exit), and its
// standard error in err.
int filter_with_stderr(const std::string& d, std::string& err) {
  const auto r = run("filter --recording " + d + "/recording --out " + d + "/o");
  err = r.err;
  return r.rc;
}

} // namespace

TEST(FilterCli, EkfBeatsComplementaryOnReferenceDisturbed) {
  const std::string out = tmp_path("disturbed_out");
  ASSERT_EQ(
      run("filter --recording " + disturbed_recording() + "/recording --estimator ekf --out " + out)
          .rc,
      0);
  const auto s = load_json(out + "/summary.json");
  ASSERT_TRUE(s.contains("roll_error_p95_deg")) << "no truth comparison";
  // Issue 4 section 8: the EKF's 95th-percentile roll and pitch errors are smaller than the
  // complementary filter's on reference-disturbed.
  EXPECT_LT(s["roll_error_p95_deg"].get<double>(),
            s["complementary_roll_error_p95_deg"].get<double>());
  EXPECT_LT(s["pitch_error_p95_deg"].get<double>(),
            s["complementary_pitch_error_p95_deg"].get<double>());
  // The RTK fixes have 24 mm per horizontal axis (mb-two.yaml): the p95 of their horizontal
  // error alone is 2.4477 x 24 mm = 59 mm (Rayleigh). The EKF, which also has the IMU, must
  // not be worse; a wrong lever arm or frame gives decimetres.
  EXPECT_LT(s["horizontal_error_p95_m"].get<double>(), 2.4477 * 0.024);
  // With a 99.99 % gate a consistent filter rejects about 0.01 % of the fixes; a lever arm
  // left out of the model (1 m mast, 10 deg waves) rejected half of them.
  const auto& pos = s["updates"]["gnss_position"];
  EXPECT_LT(pos["rejected_gate"].get<double>(), 0.01 * pos["received"].get<double>());
  EXPECT_EQ(s["stim300_crc_failures"], 0);
  // The scenario's current, (0.3, 0.2, 0) m/s in {n} (reference-disturbed.yaml), is found
  // within 3 sigma of the filter's own uncertainty, and the uncertainty has come down from its
  // initial 0.5 m/s.
  const double truth_current[2] = {0.3, 0.2};
  for (int i = 0; i < 2; ++i) {
    const double c = s["water_current_n_m_per_s"][i].get<double>();
    const double sc = s["water_current_sigma_m_per_s"][i].get<double>();
    EXPECT_LT(std::abs(c - truth_current[i]), 3.0 * sc) << i << ": " << c << " +- " << sc;
    EXPECT_LT(sc, 0.1) << i;
  }
  // The heave figures are reported (docs/outputs.md, "Heave") once the heave has settled,
  // which it has not in the 120 s of this scenario: no epochs, no figures, the 5 cm floor.
  EXPECT_EQ(s["heave_epochs"].get<int>(), 0);
  EXPECT_TRUE(s["heave_error_rms_m"].is_null());
  EXPECT_EQ(s["heave_target_m"].get<double>(), 0.05);
  EXPECT_TRUE(std::filesystem::exists(out + "/estimates.csv"));
  ASSERT_TRUE(std::filesystem::exists(out + "/config.used.yaml"));
  // config.used.yaml is a valid --config and gives the same estimates (to the rounding of the
  // degree-valued keys written in it).
  const std::string again = tmp_path("again");
  ASSERT_EQ(run("filter --recording " + disturbed_recording() +
                "/recording --estimator ekf --config " + out + "/config.used.yaml --out " + again)
                .rc,
            0);
  const auto s2 = load_json(again + "/summary.json");
  for (const char* k : {"roll_error_p95_deg", "pitch_error_p95_deg", "horizontal_error_p95_m"})
    EXPECT_NEAR(s[k].get<double>(), s2[k].get<double>(), 1e-9 * s[k].get<double>()) << k;
  // The CPU time of each of the three threads: positive, and none longer than the run.
  const double wall = s["wall_time_s"].get<double>();
  for (const char* k : {"decoding", "estimators", "output"}) {
    const double c = s["cpu_time_s"][k].get<double>();
    EXPECT_GT(c, 0.0) << k;
    EXPECT_LE(c, wall) << k;
  }
  // Every fix is replayed (each completes after its time of validity).
  EXPECT_GT(s["replays"].get<double>(), 0.9 * pos["applied"].get<double>());
  // Each replay re-runs the epochs from its fix's time to the present, at least the receiver's
  // 20 ms latency (config/sensors/mb-two.yaml) of 5 ms epochs and the fix's own.
  EXPECT_GE(s["replayed_epochs"].get<double>(), 5.0 * s["replays"].get<double>());
}

// The strapdown INS (`--estimator ins`) on the same recording: the same bounds from the
// sensors, the current found by its model aiding, and its own updates counted.
TEST(FilterCli, InsOnReferenceDisturbed) {
  const std::string out = tmp_path("disturbed_ins");
  ASSERT_EQ(
      run("filter --recording " + disturbed_recording() + "/recording --estimator ins --out " + out)
          .rc,
      0);
  const auto s = load_json(out + "/summary.json");
  EXPECT_EQ(s["estimator"], "ins");
  // The RTK bound of the EKF's test: the p95 of the fixes' own horizontal error (Rayleigh).
  EXPECT_LT(s["horizontal_error_p95_m"].get<double>(), 2.4477 * 0.024);
  // Better than the complementary filter in roll and pitch, as the EKF is.
  EXPECT_LT(s["roll_error_p95_deg"].get<double>(),
            s["complementary_roll_error_p95_deg"].get<double>());
  EXPECT_LT(s["pitch_error_p95_deg"].get<double>(),
            s["complementary_pitch_error_p95_deg"].get<double>());
  const auto& pos = s["updates"]["gnss_position"];
  EXPECT_LT(pos["rejected_gate"].get<double>(), 0.01 * pos["received"].get<double>());
  // The model aiding ran once a second (120 s) and found the scenario's current, (0.3, 0.2, 0)
  // m/s, within 3 sigma.
  EXPECT_GT(s["updates"]["vessel_model"]["applied"].get<double>(), 100.0);
  const double truth_current[2] = {0.3, 0.2};
  for (int i = 0; i < 2; ++i) {
    const double c = s["water_current_n_m_per_s"][i].get<double>();
    const double sc = s["water_current_sigma_m_per_s"][i].get<double>();
    EXPECT_LT(std::abs(c - truth_current[i]), 3.0 * sc) << i << ": " << c << " +- " << sc;
    EXPECT_LT(sc, 0.5) << i;
  }
  // An unknown estimator is a configuration error.
  EXPECT_EQ(run("filter --recording " + disturbed_recording() + "/recording --estimator kf --out " +
                out + "_bad")
                .rc,
            2);
}

// The real-time heave target (issue's section 4, the usual marine INS specification): RMS error
// at most 5 cm or 5 % of the significant heave, whichever is larger, once settled, in
// heave-disturbed (a significant heave of about 0.4 m), on each of three seeds.
TEST(FilterCli, HeaveMeetsTheRealTimeTargetInWaves) {
  for (int seed : {1, 2, 3}) {
    const std::string d = tmp_path("heave" + std::to_string(seed));
    ASSERT_EQ(run("simulate --scenario " + source("config/scenarios/heave-disturbed.yaml") +
                  " --seed " + std::to_string(seed) + " --raw --out " + d)
                  .rc,
              0);
    ASSERT_EQ(run("filter --recording " + d + "/recording --out " + d + "/o").rc, 0);
    const auto s = load_json(d + "/o/summary.json");
    EXPECT_GT(s["heave_epochs"].get<int>(), 150 * 200 * 0.99) << seed;
    EXPECT_GT(s["significant_heave_m"].get<double>(), 0.2) << seed; // there is heave to find
    EXPECT_LE(s["heave_error_rms_m"].get<double>(), s["heave_target_m"].get<double>()) << seed;
  }
}

TEST(FilterCli, CorruptTruthIsAClearErrorBeforeAnyOutput) {
  // A copy of the simulated recording whose truth.csv has a non-numeric cell on line 3: exit 1
  // with the file and line in the message, and no estimates written.
  namespace fs = std::filesystem;
  const std::string d = tmp_path("badtruth");
  fs::create_directories(d);
  fs::copy(disturbed_recording() + "/recording", d + "/recording", fs::copy_options::recursive);
  {
    std::ifstream in(disturbed_recording() + "/truth.csv");
    std::ofstream outf(d + "/truth.csv");
    std::string line;
    for (int i = 1; std::getline(in, line) && i <= 10; ++i)
      outf << (i == 3 ? "0.01,abc" + line.substr(line.find(',', line.find(',') + 1)) : line)
           << "\n";
  }
  std::string err;
  EXPECT_EQ(filter_with_stderr(d, err), 1);
  EXPECT_NE(err.find("truth.csv:3"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(d + "/o/estimates.csv"));
}

TEST(FilterCli, CorruptIndexIsAClearErrorBeforeAnyOutput) {
  // A copy of the simulated recording with one STIM300 index record (half-way through) whose
  // receive time goes back to 0: the index is checked on the output thread while decoding runs
  // (io::RecordingReader::IndexCheck::kDeferred); the run must still stop with exit 1, the
  // record in the message, and no file written.
  namespace fs = std::filesystem;
  const std::string d = tmp_path("badindex");
  fs::remove_all(d);
  fs::create_directories(d);
  fs::copy(disturbed_recording() + "/recording", d + "/recording", fs::copy_options::recursive);
  const std::string idx = d + "/recording/stim300.bin.idx";
  const std::size_t records = (fs::file_size(idx) - 8) / 16, bad = records / 2;
  {
    std::fstream f(idx, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(8 + 16 * bad + 8));
    const char zero[8] = {};
    f.write(zero, 8);
  }
  std::string err;
  EXPECT_EQ(filter_with_stderr(d, err), 1);
  EXPECT_NE(err.find("corrupt index"), std::string::npos) << err;
  EXPECT_NE(err.find("at record " + std::to_string(bad)), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(d + "/o/estimates.csv"));
  EXPECT_FALSE(fs::exists(d + "/o/summary.json"));
  EXPECT_FALSE(fs::exists(d + "/o/config.used.yaml"));
}

TEST(FilterCli, BadInputExits) {
  const std::string out = tmp_path("bad");
  EXPECT_EQ(run("filter --recording /nonexistent/recording --out " + out).rc, 1);
  std::filesystem::create_directories(out);
  {
    std::ofstream f(out + "/bad.yaml");
    f << "ekf:\n  process_noise:\n    accel_disturbance_m_s2: -1\n";
  }
  EXPECT_EQ(run(std::string("filter --recording /nonexistent --config ") + out +
                "/bad.yaml --out " + out + "/o")
                .rc,
            2);
  {
    std::ofstream f(out + "/unknown.yaml");
    f << "ekf:\n  no_such_key: 1\n";
  }
  EXPECT_EQ(run(std::string("filter --recording /nonexistent --config ") + out +
                "/unknown.yaml --out " + out + "/o")
                .rc,
            2);
  EXPECT_EQ(run(std::string("filter --recording /nonexistent --config ") + out +
                "/absent.yaml --out " + out + "/o")
                .rc,
            1);
}

} // namespace filter_cli_test
