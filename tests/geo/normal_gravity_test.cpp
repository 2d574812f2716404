// WGS84 normal gravity against the closed formulas of NIMA TR8350.2 (3rd ed., eq. 4-1 and 4-3)
// with its published constants, evaluated here independently of GeographicLib.
#include "asvnav/geo/normal_gravity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace asvnav::geo {
namespace {

constexpr double kGammaE = 9.7803253359;   // normal gravity at the equator [m/s^2]
constexpr double kK = 0.00193185265241;    // Somigliana's constant
constexpr double kE2 = 0.00669437999013;   // first eccentricity squared
constexpr double kA = 6378137.0;           // semi-major axis [m]
constexpr double kF = 1.0 / 298.257223563; // flattening
constexpr double kM = 0.00344978650684;    // omega^2 a^2 b / GM

double somigliana(double lat_deg) {
  const double s2 = std::pow(std::sin(lat_deg * std::numbers::pi / 180.0), 2);
  return kGammaE * (1.0 + kK * s2) / std::sqrt(1.0 - kE2 * s2);
}

// TR8350.2 eq. 4-3: second-order expansion in the height above the ellipsoid.
double free_air(double lat_deg, double h) {
  const double s2 = std::pow(std::sin(lat_deg * std::numbers::pi / 180.0), 2);
  return somigliana(lat_deg) *
         (1.0 - 2.0 / kA * (1.0 + kF + kM - 2.0 * kF * s2) * h + 3.0 * h * h / (kA * kA));
}

TEST(NormalGravity, OnTheEllipsoidIsSomigliana) {
  // gamma_e is published to 1e-10 m/s^2 (11 digits), k and e^2 to 1e-14: the formula is known
  // to about 1e-10 m/s^2, so 1e-9 leaves room only for rounding.
  for (double lat : {0.0, 15.0, 30.0, 45.0, 57.05, 60.0, 75.0, 90.0, -33.9}) {
    EXPECT_NEAR(normal_gravity_m_s2({lat, 10.0, 0.0}), somigliana(lat), 1e-9) << lat;
  }
  EXPECT_NEAR(normal_gravity_m_s2({0.0, 0.0, 0.0}), 9.7803253359, 1e-9);
  EXPECT_NEAR(normal_gravity_m_s2({90.0, 0.0, 0.0}), 9.8321849378, 1e-9); // TR8350.2 table 3.4
}

// Bound on what eq. 4-3 leaves out: it is first order in the flattening f and m, so its height
// term is off by order f^2 (2 h / a) gamma (1e-7 m/s^2 at 1 km); 10 times that, plus the
// ellipsoid test's 1e-9. A height wrong by 1 m changes gamma by 3e-6 m/s^2, well outside.
double free_air_tolerance(double h) {
  return 10.0 * kF * kF * 2.0 * std::abs(h) / kA * kGammaE + 1e-9;
}

TEST(NormalGravity, AboveTheEllipsoidFollowsTheFreeAirTerm) {
  for (double lat : {0.0, 30.0, 57.05, 80.0}) {
    for (double h : {40.0, 500.0, 1000.0, -50.0}) {
      EXPECT_NEAR(normal_gravity_m_s2({lat, 0.0, h}), free_air(lat, h), free_air_tolerance(h))
          << lat << " " << h;
    }
  }
}

TEST(NormalGravity, AtTheSurveySiteDiffersFromTheThesisValue) {
  // Limfjord (57.05 N, 40 m above the ellipsoid): 9.8167, 0.68 mg above the thesis's 9.81.
  const double g = normal_gravity_m_s2({57.05, 9.92, 40.0});
  EXPECT_NEAR(g, free_air(57.05, 40.0), free_air_tolerance(40.0));
  EXPECT_GT((g - 9.81) / 9.80665e-3, 0.6);
}

} // namespace
} // namespace asvnav::geo
