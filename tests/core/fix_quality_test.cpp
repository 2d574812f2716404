#include "asvnav/core/fix_quality.h"

#include <gtest/gtest.h>

#include <string>

namespace asvnav {
namespace {

TEST(FixQuality, OrderedFromWorstToBest) {
  EXPECT_LT(FixQuality::kNone, FixQuality::kAutonomous);
  EXPECT_LT(FixQuality::kAutonomous, FixQuality::kDgps);
  EXPECT_LT(FixQuality::kDgps, FixQuality::kRtkFloat);
  EXPECT_LT(FixQuality::kRtkFloat, FixQuality::kRtkFixed);
  EXPECT_EQ(static_cast<std::size_t>(FixQuality::kRtkFixed) + 1, kFixQualityCount);
}

TEST(FixQuality, NamesRoundTrip) {
  const char* names[] = {"none", "autonomous", "dgps", "rtk_float", "rtk_fixed"};
  for (std::size_t i = 0; i < kFixQualityCount; ++i) {
    const auto q = static_cast<FixQuality>(i);
    EXPECT_EQ(std::string(fix_quality_name(q)), names[i]);
    EXPECT_EQ(fix_quality_from_name(names[i]), q) << names[i];
  }
  EXPECT_FALSE(fix_quality_from_name("invalid"));
  EXPECT_FALSE(fix_quality_from_name("RTK_FIXED"));
  EXPECT_FALSE(fix_quality_from_name(""));
}

} // namespace
} // namespace asvnav
