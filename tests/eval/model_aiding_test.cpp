// The INS's vessel-model aiding bridges a GNSS outage (docs/filter.md, "Vessel-model aiding"):
// on the same runs, the horizontal drift at the end of a 30 s outage is at most half of what
// the INS has without the aiding. The check fails when the aiding is off or does nothing (the
// two studies are then the same, ratio 1). And its covariance covers the hull's parameter
// errors only with their sensitivity noise: without it the velocity NEES leaves its bounds in
// the 60 s outage of outage-60s.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "asvnav/eval/mc_run.h"
#include "asvnav/eval/study.h"
#include "default_setup.h"

using namespace asvnav;
using namespace asvnav::eval;

namespace {

// Six runs of reference-disturbed (waves, current), GNSS lost from 60 s to 90 s; the INS's
// drift p95 over them.
double ins_outage_drift_p95(bool model_aiding) {
  MonteCarloSetup S = asvnav::testing::default_setup(
      (std::filesystem::path(ASVNAV_SOURCE_DIR) / "config/scenarios/reference-disturbed.yaml")
          .string());
  S.scenario.duration_s = 95.0;
  S.scenario.gnss_outages = {{60.0, 90.0}};
  S.study.gnss_outages = S.scenario.gnss_outages;
  S.ins.model_aiding = model_aiding;
  const StudyResult R = asvnav::testing::run_study_here(S, 6);
  const EstimatorResult* ins = asvnav::testing::estimator_result(R, "ins");
  if (!ins) {
    ADD_FAILURE() << "no ins estimator in the study";
    return kNaN;
  }
  return ins->outage_drift_p95_m;
}

// Eight runs of the first 90 s of outage-60s (GNSS lost from 25 s to 85 s, the truth
// perturbation on); the fraction of epochs after the convergence time with the INS's
// run-averaged velocity NEES inside its 95 % bounds. `parameter_noise`: with the hull's
// parameter uncertainty of the defaults, else none.
double ins_velocity_nees_fraction_in_outage(bool parameter_noise) {
  MonteCarloSetup S = asvnav::testing::default_setup(
      (std::filesystem::path(ASVNAV_SOURCE_DIR) / "config/scenarios/outage-60s.yaml").string());
  S.scenario.duration_s = 90.0;
  if (!parameter_noise) {
    S.ins.model_mass_sigma_kg = 0.0;
    S.ins.model_added_mass_sigma_rel = S.ins.model_damping_sigma_rel = 0.0;
    S.ins.model_thrust_sigma_rel = 0.0;
  }
  return asvnav::testing::nees_fraction_inside(asvnav::testing::run_study_here(S, 8), "ins",
                                               "velocity");
}

} // namespace

// Bound: the velocity error in the outage is correlated over the hull's damping time (about
// 10 s), so the 80 s after convergence are some 8 independent samples; their fraction inside
// has a binomial sigma of sqrt(0.95 * 0.05 / 8) = 0.077: 0.72 is 3 sigma below 0.95.
TEST(ModelAiding, ParameterNoiseCoversTheHullsErrorsInAnOutage) {
  const double without = ins_velocity_nees_fraction_in_outage(false);
  const double with = ins_velocity_nees_fraction_in_outage(true);
  EXPECT_LT(without, 0.72) << "the parameter errors are covered without their noise";
  EXPECT_GE(with, 0.72);
}

TEST(ModelAiding, HalvesTheInsDriftInAGnssOutage) {
  const double aided = ins_outage_drift_p95(true), alone = ins_outage_drift_p95(false);
  ASSERT_TRUE(std::isfinite(aided) && std::isfinite(alone));
  EXPECT_LT(aided, 0.5 * alone) << "aided " << aided << " m, alone " << alone << " m";
}
