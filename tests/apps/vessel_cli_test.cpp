// `asvnav simulate` and `asvnav verify-model` end to end through the binary (ASVNAV_BIN).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "asvnav/io/output.h"
#include "cli_util.h"

// Its own namespace: the CLI tests are compiled as unity files (tests/CMakeLists.txt).
namespace vessel_cli_test {

namespace fs = std::filesystem;
using asvnav::io::read_text;

namespace {

const std::string kSrc = ASVNAV_SOURCE_DIR;

// `ENV asvnav ARGS` through the shared helper (cli_util.h): the exit status, and the standard
// error written to err_file.
int run(const std::string& args, const std::string& err_file = "/dev/null",
        const std::string& env = "") {
  const auto r = asvnav::testing::run(args, "/dev/null", env);
  asvnav::testing::write(err_file, r.err);
  return r.rc;
}

std::string tmp(const std::string& name) {
  return asvnav::testing::tmp_path("vessel_" + name);
}

/// The disturbed reference scenario shortened to `seconds`.
std::string short_disturbed(const std::string& dir, double seconds) {
  fs::create_directories(dir);
  std::string t = read_text(kSrc + "/config/scenarios/reference-disturbed.yaml");
  const std::string from = "duration_s: 120.0";
  t.replace(t.find(from), from.size(), "duration_s: " + std::to_string(seconds));
  const std::string path = dir + "/scenario.yaml";
  asvnav::io::write_text(path, t);
  return path;
}

} // namespace

TEST(SimulateCli, SameSeedGivesBitIdenticalTruth) {
  const std::string d = tmp("seed");
  const std::string sc = short_disturbed(d, 10.0);
  ASSERT_EQ(run("simulate --scenario " + sc + " --seed 7 --out " + d + "/a"), 0);
  ASSERT_EQ(run("simulate --scenario " + sc + " --seed 7 --out " + d + "/b"), 0);
  ASSERT_EQ(run("simulate --scenario " + sc + " --seed 8 --out " + d + "/c"), 0);
  const std::string a = read_text(d + "/a/truth.csv"), b = read_text(d + "/b/truth.csv"),
                    c = read_text(d + "/c/truth.csv");
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c); // the seed draws the waves
  // 10 s at 200 Hz plus t = 0, and the header.
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 2002);
  EXPECT_EQ(a.substr(0, a.find(',')), "t_s");
  const auto j = nlohmann::json::parse(read_text(d + "/a/summary.json"));
  for (const char* k : {"duration_s", "wall_time_s", "max_speed_m_per_s", "max_abs_roll_deg",
                        "max_abs_pitch_deg", "final_x_n_m", "final_y_n_m"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_DOUBLE_EQ(j["duration_s"].get<double>(), 10.0);
  EXPECT_EQ(j["seed"].get<int>(), 7);
  const std::string used = read_text(d + "/a/config.used.yaml");
  EXPECT_NE(used.find("seed: 7"), std::string::npos);
  EXPECT_NE(used.find("B_phi_per_s2: 23.269"), std::string::npos);
}

TEST(SimulateCli, BadScenarioIsAConfigurationError) {
  const std::string d = tmp("bad");
  fs::create_directories(d);
  std::string t = read_text(kSrc + "/config/scenarios/reference-calm.yaml");
  t.replace(t.find("thrust_N: 30.0"), 14, "thrust_N: lots");
  asvnav::io::write_text(d + "/bad.yaml", t);
  EXPECT_EQ(run("simulate --scenario " + d + "/bad.yaml --out " + d + "/o", d + "/err"), 2);
  const std::string err = read_text(d + "/err");
  EXPECT_NE(err.find(d + "/bad.yaml:"), std::string::npos) << err;
  EXPECT_NE(err.find("key 'inputs[0].thrust_N': expected a number, got 'lots'"), std::string::npos)
      << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_EQ(run("simulate --scenario " + d + "/absent.yaml --out " + d + "/o"), 1);
  EXPECT_EQ(run("simulate --out " + d + "/o"), 2); // --scenario missing
}

TEST(VerifyModelCli, WritesCsvSummaryAndSurvivesMissingFigureScript) {
  const std::string d = tmp("verify");
  ASSERT_EQ(
      run("verify-model --duration 10 --out " + d, d + ".err", "ASVNAV_PYTHON_DIR=/nonexistent"),
      0);
  const std::string err = read_text(d + ".err");
  EXPECT_NE(err.find("figures not drawn"), std::string::npos) << err;
  EXPECT_TRUE(fs::exists(d + "/continuous.csv"));
  EXPECT_TRUE(fs::exists(d + "/discrete.csv"));
  EXPECT_TRUE(fs::exists(d + "/config.used.yaml"));
  EXPECT_TRUE(fs::exists(d + "/report.md"));
  const auto j = nlohmann::json::parse(read_text(d + "/summary.json"));
  EXPECT_TRUE(j["stable"].get<bool>());
  EXPECT_EQ(j["stability_verdict"], "stable");
  for (const char* k : {"max_dev_translational_velocity_m_per_s",
                        "max_dev_roll_pitch_acceleration_rad_per_s2", "max_dev_position_m"})
    EXPECT_GE(j[k].get<double>(), 0.0) << k;
}

} // namespace vessel_cli_test
