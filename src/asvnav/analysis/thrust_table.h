#pragma once
// Throttle lever angle -> thruster force table from pull-test points (thesis app. C, table
// C.1). Forces may come from a digitised graph: force = height * scale (eq. C.1). As in the
// thesis's pull test (app. C.0.3), every force is measured from the baseline at the idle lever
// angle, 45 deg, where the thruster gives no thrust and the line carries only external forces.
#include <cstddef>
#include <span>
#include <vector>

namespace asvnav::analysis {

/// The throttle lever angle at which the thruster gives no thrust [deg] (thesis app. C.0.3).
inline constexpr double kIdleLeverDeg = 45.0;

struct ThrustPoint {
  double lever_deg = 0.0;
  double force_N = 0.0;        ///< mean of the pulls at this angle, less the idle baseline
  double force_stderr_N = 0.0; ///< standard error of that difference (0 for single pulls)
  std::size_t pulls = 0;       ///< pulls at this angle (0 for an idle point not measured)
};

/// Groups pulls by lever angle (equal within 1e-9 deg), averages them, subtracts the idle
/// baseline and sorts by increasing angle. The baseline is the mean of the pulls at
/// `idle_lever_deg`; without any there the forces are taken as measured from it already (as
/// in table C.1). The table always ends with the idle point at 0 N. Throws UsageError for
/// fewer than 2 distinct angles (the idle point counts), an angle beyond idle, a force below
/// the baseline, non-finite values, or different lengths.
std::vector<ThrustPoint> thrust_table(std::span<const double> lever_deg,
                                      std::span<const double> force_N,
                                      double idle_lever_deg = kIdleLeverDeg);

/// Linear interpolation in the table (clamped at the ends), as the vessel model uses it.
double thrust_at(const std::vector<ThrustPoint>& table, double lever_deg);

} // namespace asvnav::analysis
