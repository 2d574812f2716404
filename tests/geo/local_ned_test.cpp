#include "asvnav/geo/local_ned.h"

#include "asvnav/core/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

using asvnav::Matrix3d;
using asvnav::Vector3d;
using asvnav::core::RandomStream;
using asvnav::geo::GeodeticPoint;
using asvnav::geo::LocalNed;
using asvnav::geo::NedTransform;

namespace {

struct Row {
  GeodeticPoint ref, p;
  double e, n, u;
};

std::vector<Row> load_rows() {
  std::ifstream f(std::string(ASVNAV_TEST_DATA_DIR) + "/geodesy/cartconvert_enu.txt");
  std::vector<Row> rows;
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#')
      continue;
    std::istringstream is(line);
    Row r;
    is >> r.ref.lat_deg >> r.ref.lon_deg >> r.ref.h_m >> r.p.lat_deg >> r.p.lon_deg >> r.p.h_m >>
        r.e >> r.n >> r.u;
    if (is)
      rows.push_back(r);
  }
  return rows;
}

} // namespace

// Reference values from GeographicLib's CartConvert tool (tests/data/geodesy); 1 mm tolerance.
TEST(LocalNed, MatchesCartConvertWithinOneMillimetre) {
  const auto rows = load_rows();
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& r : rows) {
    const LocalNed ned(r.ref);
    const Vector3d p = ned.to_ned(r.p);
    EXPECT_NEAR(p.x(), r.n, 1e-3);
    EXPECT_NEAR(p.y(), r.e, 1e-3);
    EXPECT_NEAR(p.z(), -r.u, 1e-3);
    const GeodeticPoint back = ned.to_geodetic(p);
    EXPECT_NEAR(back.lat_deg, r.p.lat_deg, 1e-10); // 1e-10 deg ~ 11 um
    EXPECT_NEAR(back.lon_deg, r.p.lon_deg, 1e-10);
    EXPECT_NEAR(back.h_m, r.p.h_m, 1e-6);
  }
}

// Independent check at Limfjord: a small northward step equals the meridian radius of
// curvature times the latitude step; the neglected terms are O(dphi^2 M) ~ 0.3 mm for 10 m.
TEST(LocalNed, SmallNorthStepMatchesMeridianRadius) {
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2 - f);
  const GeodeticPoint ref{57.05, 9.92, 30.0};
  const double phi = ref.lat_deg * M_PI / 180.0;
  const double M = a * (1 - e2) / std::pow(1 - e2 * std::sin(phi) * std::sin(phi), 1.5);
  const double dphi = 10.0 / M; // ~10 m north
  const LocalNed ned(ref);
  const Vector3d p = ned.to_ned({ref.lat_deg + dphi * 180.0 / M_PI, ref.lon_deg, ref.h_m});
  EXPECT_NEAR(p.x(), 10.0, 1e-3);
  EXPECT_NEAR(p.y(), 0.0, 1e-9);
  EXPECT_NEAR(p.z(), 0.0, 1e-4); // curvature drop 10^2/(2R) ~ 8 um
  // Eastward step: prime-vertical radius N cos(phi).
  const double N = a / std::sqrt(1 - e2 * std::sin(phi) * std::sin(phi));
  const double dlam = 10.0 / (N * std::cos(phi));
  const Vector3d q = ned.to_ned({ref.lat_deg, ref.lon_deg + dlam * 180.0 / M_PI, ref.h_m});
  EXPECT_NEAR(q.y(), 10.0, 1e-3);
  EXPECT_NEAR(q.x(), 0.0, 1e-3); // meridian convergence of a 10 m step ~ 10*10*tan/R ~ 20 um
}

TEST(LocalNed, OriginMapsToZeroAndDownIsMinusUp) {
  const GeodeticPoint ref{57.05, 9.92, 30.0};
  const LocalNed ned(ref);
  EXPECT_LT(ned.to_ned(ref).norm(), 1e-9);
  const Vector3d up = ned.to_ned({ref.lat_deg, ref.lon_deg, ref.h_m + 5.0});
  EXPECT_NEAR(up.z(), -5.0, 1e-9);
}

// The NED-to-NED map as a rotation and translation against the two geodetic conversions it
// replaces, for frames 3 km apart (their axes differ by about 3 km / 6400 km = 5e-4 rad, so a
// map that only translated would be off by metres at 5 km). The tolerance is rounding: each
// conversion rounds ECEF coordinates of 6.4e6 m at 1e-9 m, and R's columns come from 1 km
// differences (1e-12 relative, 5e-9 m at 5 km); 1e-6 m leaves a wide margin.
TEST(NedTransform, EqualsTheGeodeticRoundTrip) {
  const LocalNed a({57.05, 9.92, 40.0});
  const LocalNed b({57.07, 9.95, 12.0});
  const NedTransform T(a, b);
  EXPECT_LT((T.R.transpose() * T.R - Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT((T.R - Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-4); // really rotated
  RandomStream rs(31);
  for (int k = 0; k < 200; ++k) {
    const Vector3d p(rs.uniform(-5000, 5000), rs.uniform(-5000, 5000), rs.uniform(-50, 50));
    EXPECT_LT((T(p) - b.to_ned(a.to_geodetic(p))).norm(), 1e-6) << p.transpose();
  }
  const NedTransform I(a, a);
  EXPECT_LT((I(Vector3d(100, -200, 3)) - Vector3d(100, -200, 3)).norm(), 1e-6);
}

TEST(VelocityFromSogCog, CourseEastGivesEastVelocity) {
  const auto v = asvnav::geo::velocity_ne_from_sog_cog(2.0, M_PI / 2);
  EXPECT_NEAR(v.x(), 0.0, 1e-12);
  EXPECT_NEAR(v.y(), 2.0, 1e-12);
}
