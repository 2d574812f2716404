#include "asvnav/core/fix_quality.h"

namespace asvnav {

const char* fix_quality_name(FixQuality q) {
  switch (q) {
  case FixQuality::kNone:
    break;
  case FixQuality::kAutonomous:
    return "autonomous";
  case FixQuality::kDgps:
    return "dgps";
  case FixQuality::kRtkFloat:
    return "rtk_float";
  case FixQuality::kRtkFixed:
    return "rtk_fixed";
  }
  return "none";
}

std::optional<FixQuality> fix_quality_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kFixQualityCount; ++i) {
    const auto q = static_cast<FixQuality>(i);
    if (name == fix_quality_name(q))
      return q;
  }
  return std::nullopt;
}

} // namespace asvnav
