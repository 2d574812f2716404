#pragma once
// Physical constants and unit conversions. SI inside; conversions happen once, on load.
#include <numbers>

namespace asvnav {

inline constexpr double kPi = std::numbers::pi;
/// Standard gravity [m/s^2]; the thesis uses g = 9.81 (thesis eq. 3.21).
inline constexpr double kGravity = 9.81;
/// Water density [kg/m^3] (thesis eq. 3.21).
inline constexpr double kRhoWater = 1025.0;

inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

constexpr double deg2rad(double deg) {
  return deg * kDegToRad;
}
constexpr double rad2deg(double rad) {
  return rad * kRadToDeg;
}

/// deg/sqrt(h) -> rad/sqrt(s) (angle random walk).
constexpr double deg_per_sqrt_h_to_rad_per_sqrt_s(double v) {
  return v * kDegToRad / 60.0;
}
/// m/s/sqrt(h) -> m/s/sqrt(s) (velocity random walk).
constexpr double m_per_s_per_sqrt_h_to_si(double v) {
  return v / 60.0;
}
/// deg/h -> rad/s.
constexpr double deg_per_h_to_rad_per_s(double v) {
  return v * kDegToRad / 3600.0;
}
/// milli-g -> m/s^2.
constexpr double mg_to_m_per_s2(double v) {
  return v * 1e-3 * kGravity;
}

} // namespace asvnav
