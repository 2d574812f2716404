#include "asvnav/geo/local_ned.h"

#include <GeographicLib/Geocentric.hpp>

#include <cmath>

namespace asvnav::geo {

LocalNed::LocalNed(const GeodeticPoint& reference)
    : ref_(reference),
      lc_(reference.lat_deg, reference.lon_deg, reference.h_m, GeographicLib::Geocentric::WGS84()) {
}

Vector3d LocalNed::to_ned(const GeodeticPoint& p) const {
  double e = 0, n = 0, u = 0;
  lc_.Forward(p.lat_deg, p.lon_deg, p.h_m, e, n, u);
  return {n, e, -u};
}

GeodeticPoint LocalNed::to_geodetic(const Vector3d& p_n) const {
  GeodeticPoint g;
  lc_.Reverse(p_n.y(), p_n.x(), -p_n.z(), g.lat_deg, g.lon_deg, g.h_m);
  return g;
}

NedTransform::NedTransform(const LocalNed& from, const LocalNed& to) {
  // The images of the origin and of points 1 km along each axis give t and the columns of R
  // (the map is affine; 1 km keeps the rounding of the differences at 1e-12 relative).
  constexpr double L = 1000.0;
  t = to.to_ned(from.to_geodetic(Vector3d::Zero()));
  for (int i = 0; i < 3; ++i)
    R.col(i) = (to.to_ned(from.to_geodetic(L * Vector3d::Unit(i))) - t) / L;
}

Vector2d velocity_ne_from_sog_cog(double speed_m_per_s, double course_rad) {
  return {speed_m_per_s * std::cos(course_rad), speed_m_per_s * std::sin(course_rad)};
}

} // namespace asvnav::geo
