#pragma once
// WGS84 geodetic coordinates <-> a local north-east-down frame about a reference point, with
// GeographicLib's LocalCartesian (an exact ECEF-based tangent-plane projection), replacing the
// haversine distance of thesis eq. 2.13-2.15 (see docs/deviations.md).
#include <GeographicLib/LocalCartesian.hpp>

#include "asvnav/core/types.h"

namespace asvnav::geo {

/// A WGS84 geodetic position. Latitude and longitude in degrees (as NMEA and GeographicLib
/// give them), height above the ellipsoid in metres (MSL altitude + geoid separation).
struct GeodeticPoint {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double h_m = 0.0;
};

/// Local NED frame {n} with its origin at a geodetic reference point.
class LocalNed {
public:
  explicit LocalNed(const GeodeticPoint& reference);

  /// NED position [m] of a geodetic point (north, east, down = -up).
  Vector3d to_ned(const GeodeticPoint& p) const;
  /// Geodetic point of a NED position [m].
  GeodeticPoint to_geodetic(const Vector3d& p_n) const;
  const GeodeticPoint& reference() const { return ref_; }

private:
  GeodeticPoint ref_;
  GeographicLib::LocalCartesian lc_;
};

/// The map from the NED coordinates of one LocalNed frame to those of another. Both frames are
/// Cartesian frames fixed to the Earth (ECEF rotated and shifted), so the map is exactly a
/// rotation and a translation: p_to = R p_from + t. Evaluating it costs a few multiplications
/// instead of the two geodetic conversions of to.to_ned(from.to_geodetic(p)), and agrees with
/// them to rounding.
struct NedTransform {
  Matrix3d R = Matrix3d::Identity();
  Vector3d t = Vector3d::Zero();
  NedTransform() = default;
  NedTransform(const LocalNed& from, const LocalNed& to);
  Vector3d operator()(const Vector3d& p_from) const { return R * p_from + t; }
};

/// Horizontal velocity in NED [m/s] from speed over ground [m/s] and course over ground [rad]
/// (clockwise from true north).
Vector2d velocity_ne_from_sog_cog(double speed_m_per_s, double course_rad);

} // namespace asvnav::geo
