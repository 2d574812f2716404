// The EKF's mode at a fix: a fix keeps an initialising filter initialising until its attitude
// has settled (update_mode decides at every fix as at every epoch).
#include <gtest/gtest.h>

#include "asvnav/core/units.h"
#include "asvnav/filter/ekf.h"
#include "model_sim.h"

namespace asvnav::filter {
namespace {

TEST(EkfMode, AFixDoesNotEndTheInitialisationBeforeTheAttitudeHasSettled) {
  EkfOptions o = test::matched_options();
  // Below the attitude sigma the first measurements give, so that the filter starts
  // initialising and stays so for the fixes of this run.
  o.init_sigma_roll_pitch_rad = deg2rad(1e-4);
  test::SimConfig c;
  c.duration_s = 2.0;
  const auto sim = test::simulate(o, c);
  Ekf f(vessel::falcon360t_defaults(), o);
  int fixes = 0;
  for (const test::SimEpoch& e : sim) {
    test::feed(f, e);
    if (f.initialised() && e.has_gnss) {
      ++fixes;
      EXPECT_EQ(f.mode(), Mode::kInitialising) << "after the fix at " << ns_to_s(e.t_ns) << " s";
      EXPECT_EQ(f.estimate().mode, Mode::kInitialising);
    }
  }
  EXPECT_GT(fixes, 5);
}

} // namespace
} // namespace asvnav::filter
