#pragma once
// One-sigma GNSS position noise per fix quality: what the driver reports for a fix without a
// GST sentence, and what the simulator's error model (sensors/gnss_model) draws.
#include <array>

#include "asvnav/core/fix_quality.h"
#include "asvnav/core/types.h"

namespace asvnav::sensors {

/// One-sigma position noise north, east, down [m] for each FixQuality (index = enum value).
using FixSigmaTable = std::array<Vector3d, kFixQualityCount>;

/// The Trimble MB-Two's: none = large, autonomous from app. F, DGPS and RTK float assumed, RTK
/// fixed 24 mm horizontal (thesis 1.4) and 20 mm vertical (assumed; MB-Two 2 cm vertical).
FixSigmaTable default_fix_sigmas();

} // namespace asvnav::sensors
