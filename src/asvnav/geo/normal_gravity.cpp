#include "asvnav/geo/normal_gravity.h"

#include <GeographicLib/NormalGravity.hpp>

#include <cmath>

namespace asvnav::geo {

double normal_gravity_m_s2(const GeodeticPoint& p) {
  double gamma_north = 0.0, gamma_up = 0.0;
  GeographicLib::NormalGravity::WGS84().Gravity(p.lat_deg, p.h_m, gamma_north, gamma_up);
  return std::hypot(gamma_north, gamma_up);
}

} // namespace asvnav::geo
