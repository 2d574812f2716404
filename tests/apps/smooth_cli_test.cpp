// `asvnav smooth` end to end on a recording made by `asvnav simulate --raw`: the smoothed
// solution against the truth and the forward filter, the delayed heave against its
// specification, the output files, and the bad-input exits.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <string>

#include "cli_util.h"

// Its own namespace: the CLI tests are compiled as unity files (tests/CMakeLists.txt).
namespace smooth_cli_test {

namespace {

using asvnav::testing::load_json;
using asvnav::testing::read_csv;
using asvnav::testing::run;
using asvnav::testing::source;
using asvnav::testing::tmp_path;
using asvnav::testing::tmpdir;
using asvnav::testing::write;

// heave-disturbed (300 s of waves of about 0.4 m significant heave), simulated once.
const std::string& heave_recording() {
  static const std::string dir = [] {
    const std::string d = tmp_path("smooth_heave");
    EXPECT_EQ(run("simulate --scenario " + source("config/scenarios/heave-disturbed.yaml") +
                  " --raw --out " + d)
                  .rc,
              0);
    return d + "/recording";
  }();
  return dir;
}

} // namespace

TEST(SmoothCli, BeatsTheForwardFilterAndMeetsTheDelayedHeaveSpecification) {
  const std::string out = tmp_path("smooth_out");
  const auto r = run("smooth --recording " + heave_recording() + " --out " + out);
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto s = load_json(out + "/summary.json");
  ASSERT_TRUE(s.contains("roll_error_p95_deg")) << "no truth comparison";
  // The smoother has every measurement the forward filter had at each node and those after it:
  // its errors at the nodes are smaller.
  for (const char* k : {"roll_error_p95_deg", "pitch_error_p95_deg", "heading_error_p95_deg",
                        "horizontal_error_p95_m", "roll_error_rmse_deg", "horizontal_error_rmse_m"})
    EXPECT_LT(s[k].get<double>(), s[std::string("filter_") + k].get<double>()) << k;
  // The delayed-heave specification: RMS error at most 2 cm or 2 % of the significant heave.
  EXPECT_GT(s["significant_heave_m"].get<double>(), 0.2); // the scenario has waves
  EXPECT_LE(s["delayed_heave_error_rms_m"].get<double>(),
            s["delayed_heave_target_m"].get<double>());
  // One row per node, 10 a second, in the columns of `asvnav filter`; nothing else left behind.
  const auto csv = read_csv(out + "/estimates.csv");
  EXPECT_EQ(csv.header.front(), "t_s");
  EXPECT_EQ(csv.header.back(), "heave_m");
  EXPECT_EQ(csv.header.size(), 36u);
  EXPECT_EQ(csv.rows.size(), s["nodes"].get<std::size_t>());
  const double duration = s["duration_s"].get<double>();
  EXPECT_GT(static_cast<double>(csv.rows.size()), 9.5 * duration - 50.0);
  EXPECT_LT(static_cast<double>(csv.rows.size()), 10.0 * duration + 2.0);
  double t_prev = -1.0;
  for (const auto& row : csv.rows) {
    const double t = std::stod(row[0]);
    ASSERT_GT(t, t_prev);
    t_prev = t;
    ASSERT_TRUE(std::isfinite(std::stod(row[35]))) << "heave at " << t;
  }
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& f : std::filesystem::directory_iterator(out))
    ++files;
  EXPECT_EQ(files, 3u); // estimates.csv, summary.json, config.used.yaml
}

TEST(SmoothCli, BadInputStopsWithAClearErrorAndNoOutput) {
  const std::string d = tmpdir("smooth_bad");
  // An absent recording.
  auto r = run("smooth --recording " + d + "/none --out " + d + "/o1");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find(d + "/none"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d + "/o1"));
  // A node interval out of range is a configuration error, before any output.
  write(d + "/bad.yaml", "ins:\n  smoother:\n    node_interval_s: 0.0\n");
  r = run("smooth --recording " + heave_recording() + " --config " + d + "/bad.yaml --out " + d +
          "/o2");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("smoother.node_interval_s"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d + "/o2"));
  // An output folder that cannot be made.
  write(d + "/file", "x");
  r = run("smooth --recording " + heave_recording() + " --out " + d + "/file/o3");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find(d + "/file/o3"), std::string::npos) << r.err;
}

} // namespace smooth_cli_test
