// The INS's vessel-model aiding bridges a GNSS outage (docs/filter.md, "Vessel-model aiding"):
// on the same runs, the horizontal drift at the end of a 30 s outage is at most half of what
// the INS has without the aiding. The check fails when the aiding is off or does nothing (the
// two studies are then the same, ratio 1).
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

} // namespace

TEST(ModelAiding, HalvesTheInsDriftInAGnssOutage) {
  const double aided = ins_outage_drift_p95(true), alone = ins_outage_drift_p95(false);
  ASSERT_TRUE(std::isfinite(aided) && std::isfinite(alone));
  EXPECT_LT(aided, 0.5 * alone) << "aided " << aided << " m, alone " << alone << " m";
}
