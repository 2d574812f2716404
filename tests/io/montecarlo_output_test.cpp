// summary.json and the CSV files of `asvnav montecarlo` for a study of two full estimators:
// each estimator's figures under its own prefix, the EKF's under today's names, the verdict
// estimator's under the unprefixed consistency keys.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "asvnav/eval/study.h"
#include "asvnav/io/montecarlo_output.h"

using namespace asvnav;
using namespace asvnav::eval;
namespace fs = std::filesystem;

namespace {

// One run of 21 epochs at 10 Hz of "ekf" and "ins": the EKF without error, the INS 3 cm north
// and 4 cm east off (5 cm horizontally) at every epoch; the EKF's NEES 0 (outside the 95 %
// bounds of one chi-square(3) value, [0.216, 9.35]), the INS's 3 (inside).
StudyResult two_estimator_study(const std::string& verdict) {
  constexpr std::size_t K = 21;
  StudyOptions opt;
  opt.convergence_time_s = 0.0;
  opt.estimators = {std::string("ekf"), std::string("ins")};
  opt.verdict_estimator = verdict;
  opt.gnss_outages = {sim::TimeWindow{0.5, 1.0}};
  RunRecord r;
  r.allocate(K, 2);
  for (std::size_t k = 0; k < K; ++k)
    for (std::size_t e = 0; e < 2; ++e) {
      EstimatorRecord& E = r.estimators[e];
      for (int c = 0; c < kStateChannels; ++c) {
        E.err[k * kStateChannels + c] = 0.0;
        E.sigma[k * kStateChannels + c] = 0.01;
      }
      if (e == 1) {
        E.err[k * kStateChannels + ch::kX] = 0.03;
        E.err[k * kStateChannels + ch::kY] = 0.04;
      }
      E.cov_xy[k] = 0.0;
      for (int b = 0; b < kNeesBlocks; ++b)
        E.nees[b][k] = e == 0 ? 0.0 : 3.0;
    }
  StudyAccumulator acc(opt, K, 1);
  acc.add(0, std::move(r));
  return acc.finish();
}

std::string first_line(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  return line;
}

} // namespace

TEST(MonteCarloOutput, SummaryHasEachEstimatorUnderItsPrefix) {
  const io::Json j = io::montecarlo_summary(two_estimator_study("ekf"), {}, {});
  EXPECT_EQ(j["estimators"], io::Json::array({"ekf", "ins"}));
  EXPECT_EQ(j["verdict_estimator"], "ekf");
  EXPECT_EQ(j["ekf_horizontal_error_p95_m"].get<double>(), 0.0);
  EXPECT_NEAR(j["ins_horizontal_error_p95_m"].get<double>(), 0.05, 1e-15);
  EXPECT_EQ(j["ekf_thu95_m"].get<double>(), 0.0);
  EXPECT_NEAR(j["ins_thu95_m"].get<double>(), 0.05, 1e-15); // attitude errors 0: THU = e_h
  EXPECT_NEAR(j["ins_thu99_m"].get<double>(), 0.05, 1e-15);
  EXPECT_EQ(j["ekf_nees_fraction_inside"].get<double>(), 0.0);
  EXPECT_EQ(j["ins_nees_fraction_inside"].get<double>(), 1.0);
  EXPECT_EQ(j["nees_fraction_inside"].get<double>(), 0.0); // the verdict estimator's
  EXPECT_EQ(j["gnss_outages"], 1);
  EXPECT_EQ(j["ekf_outage_drift_p95_m"].get<double>(), 0.0);
  EXPECT_NEAR(j["ins_outage_drift_max_m"].get<double>(), 0.05, 1e-15);
  for (const char* p : {"ekf", "ins"}) {
    const std::string s = p;
    for (const std::string& key :
         {s + "_thu95_m", s + "_roll_error_p95_deg", s + "_pitch_error_p95_deg",
          s + "_heading_error_p95_deg", s + "_iho_s44_order", s + "_outage_drift_p95_m",
          s + "_outage_reconvergence_p95_s"}) {
      EXPECT_TRUE(j.contains(key)) << key;
    }
    EXPECT_EQ(j[s + "_states"].size(), std::size_t(kStateChannels)) << s;
    EXPECT_EQ(j[s + "_nees"].size(), std::size_t(kNeesBlocks)) << s;
    EXPECT_EQ(j[s + "_nis"].size(), std::size_t(kNisChannels)) << s;
    EXPECT_TRUE(j["thu"].contains(s)) << s;
    EXPECT_TRUE(j["thu"].contains(s + "_covariance_thu95_mean_m")) << s;
  }
  EXPECT_NEAR(j["ins_states"][ch::kY]["abs_error_max"].get<double>(), 0.04, 1e-15);
  EXPECT_EQ(j["ekf_states"][ch::kY]["abs_error_max"].get<double>(), 0.0);
  EXPECT_EQ(j["nees"][0]["fraction_inside"].get<double>(), 0.0);
  EXPECT_EQ(j["ins_nees"][0]["fraction_inside"].get<double>(), 1.0);
  EXPECT_TRUE(j["all_requirements_pass"].get<bool>());
}

TEST(MonteCarloOutput, UnprefixedConsistencyIsTheVerdictEstimators) {
  const io::Json j = io::montecarlo_summary(two_estimator_study("ins"), {}, {});
  EXPECT_EQ(j["verdict_estimator"], "ins");
  EXPECT_EQ(j["nees_fraction_inside"].get<double>(), 1.0);
  EXPECT_EQ(j["nees"][0]["fraction_inside"].get<double>(), 1.0);
  EXPECT_EQ(j["ekf_nees_fraction_inside"].get<double>(), 0.0);
  // Requirement B is the INS's THU95 (5 cm, passes).
  ASSERT_EQ(j["requirements"].size(), 4u);
  EXPECT_NEAR(j["requirements"][1]["value"].get<double>(), 0.05, 1e-15);
}

TEST(MonteCarloOutput, CsvFilesOfTheEkfKeepTheirNamesOthersArePrefixed) {
  const fs::path dir = fs::temp_directory_path() / "asvnav_mc_output_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  io::MonteCarloMeta meta;
  meta.scenario_name = "synthetic";
  io::write_montecarlo_outputs(dir.string(), two_estimator_study("ekf"), meta, {});
  for (const char* f : {"error_position", "nees", "nis"}) {
    EXPECT_TRUE(fs::exists(dir / "csv" / (std::string(f) + ".csv"))) << f;
    EXPECT_TRUE(fs::exists(dir / "csv" / ("ins_" + std::string(f) + ".csv"))) << f;
  }
  EXPECT_EQ(first_line((dir / "csv/thu_over_time.csv").string()),
            "t_s,ekf_thu95_m,ins_thu95_m,complementary_thu95_m,raw_thu95_m,"
            "ekf_covariance_thu95_m,ekf_covariance_thu99_m,ins_covariance_thu95_m,"
            "ins_covariance_thu99_m,limit_m");
  const std::string runs = first_line((dir / "csv/runs.csv").string());
  EXPECT_EQ(runs.rfind("run,ekf_horizontal_error_p95_m,", 0), 0u) << runs;
  EXPECT_NE(runs.find(",ins_horizontal_error_p95_m,"), std::string::npos) << runs;
  EXPECT_NE(runs.find(",ins_outage_drift_max_m,"), std::string::npos) << runs;
  const std::string att = first_line((dir / "csv/attitude_comparison.csv").string());
  EXPECT_EQ(att.rfind("t_s,ekf_roll_mean_deg,", 0), 0u) << att;
  EXPECT_NE(att.find(",ins_yaw_std_deg,complementary_roll_mean_deg,"), std::string::npos) << att;
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  fs::remove_all(dir);
}
