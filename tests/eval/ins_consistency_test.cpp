// The INS's covariance covers the errors the truth has only with the states chosen for them:
// - the STIM300 draw (docs/filter.md, "The gyro's z column"): on a survey with turns and the
//   truth perturbation on, its attitude NEES leaves the 95 % bounds on most epochs when the
//   gyro's error per unit z rate is not estimated, and stays inside when it is;
// - the gyro's cross-axis errors of its x and y rates (docs/filter.md, "The gyro's cross-axis
//   errors"): on rough (roll up to about 15 deg) its attitude NEES leaves the bounds without
//   them and stays inside with them;
// - the GNSS receiver's correlated position error (docs/filter.md, "Correlated GNSS error"): on
//   rtk-degraded its position NEES leaves the bounds without the Gauss-Markov states and stays
//   inside with the values of config/filter/near-structures.yaml.
// Each check fails when the remedy is missing: that is the first half of each test.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "asvnav/eval/mc_run.h"
#include "asvnav/eval/study.h"
#include "asvnav/io/filter_config.h"
#include "default_setup.h"

using namespace asvnav;
using namespace asvnav::eval;

namespace {

// Four runs of the first 180 s of a survey scenario (survey-lines: two turns) with its truth
// perturbation; the fraction of epochs after the convergence time with the INS's run-averaged
// attitude NEES inside its 95 % bounds.
double ins_attitude_nees_fraction(double init_sigma_gyro_z_column,
                                  double init_sigma_gyro_cross_axis = 1e-3,
                                  const char* scenario = "survey-lines") {
  MonteCarloSetup S =
      asvnav::testing::default_setup((std::filesystem::path(ASVNAV_SOURCE_DIR) /
                                      "config/scenarios" / (std::string(scenario) + ".yaml"))
                                         .string());
  S.scenario.duration_s = 180.0;
  S.ins.init_sigma_gyro_z_column = init_sigma_gyro_z_column;
  S.ins.init_sigma_gyro_cross_axis = init_sigma_gyro_cross_axis;
  return asvnav::testing::nees_fraction_inside(asvnav::testing::run_study_here(S, 4), "ins",
                                               "attitude");
}

// Four runs of the first 180 s of rtk-degraded (RTK fixed throughout, the correlated error of
// 1.5 cm horizontal and 3 cm vertical over 30 s, multipath outliers, latency jitter, the truth
// perturbation on); the fraction of epochs after the convergence time with the INS's
// run-averaged position NEES inside its 95 % bounds. `model_error`: with the states of
// config/filter/near-structures.yaml, else the default's (none).
double ins_position_nees_fraction(bool model_error) {
  const std::filesystem::path src(ASVNAV_SOURCE_DIR);
  MonteCarloSetup S =
      asvnav::testing::default_setup((src / "config/scenarios/rtk-degraded.yaml").string());
  S.scenario.duration_s = 180.0;
  if (model_error) {
    io::FilterConfig base;
    base.ekf = S.ekf;
    base.complementary = S.complementary;
    base.ins = S.ins;
    S.ins = io::load_filter_config((src / "config/filter/near-structures.yaml").string(), base).ins;
    if (!(S.ins.gnss_correlated_sigma_horizontal_m > 0.0)) {
      ADD_FAILURE() << "near-structures.yaml sets no correlated GNSS error";
      return 0.0;
    }
  }
  return asvnav::testing::nees_fraction_inside(asvnav::testing::run_study_here(S, 4), "ins",
                                               "position");
}

} // namespace

// Bound: a consistent filter has 95 % of its epochs inside; its epochs are correlated over
// about 10 s (the attitude's correction time), so the 170 s after convergence are some 17
// independent samples, whose fraction has a binomial sigma of sqrt(0.95 * 0.05 / 17) = 0.053:
// 0.79 is 3 sigma below 0.95.
TEST(InsConsistency, TheGyroZColumnStatesCoverTheStim300Draw) {
  const double without = ins_attitude_nees_fraction(0.0);
  const double with = ins_attitude_nees_fraction(1e-3);
  EXPECT_LT(without, 0.79) << "the model error is covered without the remedy";
  EXPECT_GE(with, 0.79);
}

// The same bound as above (the attitude's correction time, 170 s after convergence), on the
// first 180 s of rough.
TEST(InsConsistency, TheGyroCrossAxisStatesCoverTheStim300DrawInWaves) {
  const double without = ins_attitude_nees_fraction(1e-3, 0.0, "rough");
  const double with = ins_attitude_nees_fraction(1e-3, 1e-3, "rough");
  EXPECT_LT(without, 0.79) << "the cross-axis error is covered without the remedy";
  EXPECT_GE(with, 0.79);
}

// Bound: the position error is correlated over the GNSS error's 30 s, so the 170 s after
// convergence are some 6 independent samples; their fraction inside has a binomial sigma of
// sqrt(0.95 * 0.05 / 6) = 0.089: 0.68 is 3 sigma below 0.95.
TEST(InsConsistency, TheGnssErrorStatesCoverACorrelatedGnssError) {
  const double without = ins_position_nees_fraction(false);
  const double with = ins_position_nees_fraction(true);
  EXPECT_LT(without, 0.68) << "the correlated error is covered without the remedy";
  EXPECT_GE(with, 0.68);
}
