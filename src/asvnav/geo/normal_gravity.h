#pragma once
// WGS84 normal gravity (the gravity of the reference ellipsoid, centrifugal part included):
// the value of g for the truth simulation and the filter at the survey site, in place of the
// thesis's rounded 9.81 m/s^2 (docs/deviations.md).
#include "asvnav/geo/local_ned.h"

namespace asvnav::geo {

/// Magnitude of WGS84 normal gravity [m/s^2] at a geodetic point (latitude [deg], height above
/// the ellipsoid [m]), from GeographicLib::NormalGravity::WGS84(): on the ellipsoid the closed
/// Somigliana formula, above it the exact normal field. About 9.8167 m/s^2 at 57.05 N, 40 m.
double normal_gravity_m_s2(const GeodeticPoint& p);

} // namespace asvnav::geo
