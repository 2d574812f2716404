#pragma once
// GNSS fix quality on one receiver-independent scale, shared by the codecs (protocol/nmea maps
// each sentence's own codes onto it), the drivers, the simulator's error model, the
// estimators (which choose R by it, thesis 3.5) and the configuration files.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace asvnav {

/// Ordered from worst to best, so `q >= min_fix` reads as "at least as good as".
enum class FixQuality : std::uint8_t { kNone = 0, kAutonomous, kDgps, kRtkFloat, kRtkFixed };

/// Number of FixQuality values (tables indexed by the enum value have this size).
inline constexpr std::size_t kFixQualityCount = 5;

/// Name in configs and outputs: "none", "autonomous", "dgps", "rtk_float", "rtk_fixed".
const char* fix_quality_name(FixQuality q);

/// Inverse of fix_quality_name; nullopt for any other text.
std::optional<FixQuality> fix_quality_from_name(std::string_view name);

} // namespace asvnav
