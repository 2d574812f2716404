// Throttle lever -> thrust table (thesis app. C) against the thesis's table C.1. The pull test
// starts at the idle lever angle, 45 deg, where the thruster gives no thrust (app. C.0.3): the
// reading there is the baseline (external forces on the line), and every force is measured from
// it.
#include "asvnav/analysis/thrust_table.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "asvnav/core/error.h"
#include "asvnav/core/units.h"
#include "asvnav/vessel/params.h"

using namespace asvnav;
using namespace asvnav::analysis;

namespace {

// Table C.1: lever angle [deg], measured height [px], force [N].
constexpr std::array<double, 6> kLever{40, 35, 30, 25, 20, 15};
constexpr std::array<double, 6> kHeightPx{90.72, 171.57, 229.33, 235.35, 247.02, 259.94};
constexpr std::array<double, 6> kForceN{32.905, 62.230, 83.181, 85.365, 89.597, 94.284};
// Eq. C.1, from the 15 deg row.
constexpr double kScaleNPerPx = 94.284 / 259.94;
// The heights are printed to 0.01 px (0.005 px * 0.363 N/px = 0.0018 N) and the forces to
// 0.001 N (0.0005 N): a force recomputed from a height agrees to 0.0023 N.
constexpr double kTolN = 0.003;
// The idle lever angle of app. C.0.3.
constexpr double kIdle = 45.0;

TEST(ThrustTable, HeightsFromTheGraphAxisAreMeasuredFromTheIdleBaseline) {
  // The same graph read from its axis instead of from the 45 deg reading: every height,
  // the idle one included, is 14.5 px larger (the external force on the line).
  const double offset_px = 14.5;
  std::vector<double> lever{kIdle}, force{offset_px * kScaleNPerPx};
  for (std::size_t i = 0; i < kLever.size(); ++i) {
    lever.push_back(kLever[i]);
    force.push_back((kHeightPx[i] + offset_px) * kScaleNPerPx);
  }
  const auto t = thrust_table(lever, force);
  ASSERT_EQ(t.size(), 7u);
  for (std::size_t i = 0; i < kLever.size(); ++i) {
    const ThrustPoint& p = t[kLever.size() - 1 - i]; // sorted by increasing angle
    EXPECT_EQ(p.lever_deg, kLever[i]);
    EXPECT_NEAR(p.force_N, kForceN[i], kTolN) << kLever[i] << " deg";
  }
  EXPECT_EQ(t.back().lever_deg, kIdle);
  EXPECT_EQ(t.back().force_N, 0.0);
  EXPECT_EQ(thrust_at(t, kIdle), 0.0);
}

TEST(ThrustTable, TableC1WithoutAnIdleRowGetsTheBaselinePoint) {
  const std::vector<double> lever(kLever.begin(), kLever.end());
  const std::vector<double> force(kForceN.begin(), kForceN.end());
  const auto t = thrust_table(lever, force);
  ASSERT_EQ(t.size(), 7u);
  EXPECT_EQ(t.back().lever_deg, 45.0);
  EXPECT_EQ(t.back().force_N, 0.0);
  EXPECT_EQ(t.back().pulls, 0u); // not measured: the baseline by definition
  // Between the idle angle and the first measured one the force is interpolated from 0 N.
  EXPECT_NEAR(thrust_at(t, 42.5), 0.5 * 32.905, 1e-12);
  // The table equals the vessel file's (config/vessels/falcon360t.yaml, table C.1 with idle).
  const auto vessel_table = vessel::default_throttle_table();
  ASSERT_EQ(vessel_table.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(rad2deg(vessel_table[i].first), t[i].lever_deg, 1e-9);
    EXPECT_NEAR(vessel_table[i].second, t[i].force_N, 1e-9);
  }
}

TEST(ThrustTable, RepeatedIdlePullsAreAveragedIntoTheBaseline) {
  // Two pulls at idle (2 N and 4 N of external force) and two at 30 deg (85 N and 87 N).
  const std::vector<double> lever{45, 30, 45, 30};
  const std::vector<double> force{2, 85, 4, 87};
  const auto t = thrust_table(lever, force);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t[0].force_N, 83.0);
  // Standard errors of the two means (1 N each) add in quadrature.
  EXPECT_NEAR(t[0].force_stderr_N, std::sqrt(2.0), 1e-12);
  EXPECT_EQ(t[1].force_N, 0.0);
  EXPECT_EQ(t[1].pulls, 2u);
}

TEST(ThrustTable, RejectsAnglesBeyondIdleAndForcesBelowTheBaseline) {
  EXPECT_THROW(thrust_table(std::vector<double>{50, 30}, std::vector<double>{0, 80}), UsageError);
  EXPECT_THROW(thrust_table(std::vector<double>{45, 30}, std::vector<double>{5, 3}), UsageError);
  EXPECT_THROW(thrust_table(std::vector<double>{45}, std::vector<double>{0}), UsageError);
}

} // namespace
