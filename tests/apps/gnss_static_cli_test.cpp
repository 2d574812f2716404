// `asvnav gnss-static` end to end: a seeded synthetic static NMEA log written with the
// project's encoders (known N/E/U and heading sigmas about a known point), the geodesy against
// GeographicLib's CartConvert, the mb-two.yaml fragment through the real loader, bad input.
#include <gtest/gtest.h>

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "asvnav/core/random.h"
#include "asvnav/geo/local_ned.h"
#include "asvnav/io/sensor_config.h"
#include "asvnav/protocol/nmea.h"
#include "cli_util.h"

// Its own namespace: the CLI tests are compiled as unity files (tests/CMakeLists.txt).
namespace gnss_static_cli_test {

using namespace asvnav;
namespace fs = std::filesystem;
using asvnav::testing::data;
using asvnav::testing::read_csv;
using asvnav::testing::run;
using asvnav::testing::tmpdir;
using asvnav::testing::write;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const geo::GeodeticPoint kTruth{57.05, 9.92, 45.3};
constexpr double kSep = 40.0;                           // geoid separation written in GGA
const Eigen::Vector3d kSigmaFixed(0.024, 0.018, 0.035); // N, E, U [m]
constexpr double kSigmaFloat = 0.3;
constexpr double kHeadingDeg = 0.02, kHeadingSigmaDeg = 0.05; // straddles 0/360
constexpr int kSettle = 200, kMain = 3000, kInvalid = 5, kBadChecksum = 20;

bool is_float(int k) {
  return k % 50 == 25;
}
// Corrupted GGA lines: only after the settling period (so --drop-samples 200 drops exactly the
// settling epochs) and never a float fix (k % 150 == 7 implies k % 50 == 7).
bool is_bad(int i) {
  const int k = i - kSettle;
  return k >= 0 && k % 150 == 7 && k / 150 < kBadChecksum;
}

std::string gga(double tod, const geo::GeodeticPoint& p, int quality) {
  protocol::Gga g;
  g.talker = protocol::make_talker("GN");
  g.time_utc_s = std::fmod(tod, 86400.0);
  g.lat_deg = p.lat_deg;
  g.lon_deg = p.lon_deg;
  g.quality = quality;
  g.satellites = 14;
  g.hdop = 0.8;
  g.alt_msl_m = p.h_m - kSep;
  g.geoid_sep_m = kSep;
  return protocol::encode_nmea(g);
}

std::string hdt(double deg) {
  protocol::Hdt h;
  h.talker = protocol::make_talker("GN");
  h.heading_deg = std::fmod(deg + 360.0, 360.0);
  return protocol::encode_nmea(h);
}

// 5 Hz from 23:59:40 UTC (the log crosses midnight): kSettle settling epochs (heading 3 deg
// off), then kMain epochs of RTK fixed with every 50th an RTK float fix; kInvalid GGAs with
// quality 0, kBadChecksum corrupted lines and a NaN field.
std::string synthetic_log() {
  const geo::LocalNed ned(kTruth);
  core::RandomStream rs(4242);
  std::ostringstream o;
  const double t0 = 86380.0;
  for (int i = 0; i < kSettle + kMain; ++i) {
    const double t = t0 + 0.2 * i;
    const int k = i - kSettle;
    const bool fl = k >= 0 && is_float(k);
    Eigen::Vector3d dev;
    for (int a = 0; a < 3; ++a)
      dev[a] = (fl ? kSigmaFloat : kSigmaFixed[a]) * rs.normal();
    const auto p = ned.to_geodetic(Eigen::Vector3d(dev.x(), dev.y(), -dev.z()));
    std::string line = gga(t, p, fl ? 5 : 4);
    if (is_bad(i)) // corrupt a digit: bad checksum, counted
      line[20] = line[20] == '1' ? '2' : '1';
    o << line;
    const double h = kHeadingDeg + (k < 0 ? 3.0 : 0.0) + kHeadingSigmaDeg * rs.normal();
    o << hdt(h);
    if (i % 600 == 300 && i / 600 < kInvalid)
      o << gga(t + 0.1, kTruth, 0);
  }
  char cs[8];
  std::snprintf(cs, sizeof cs, "*%02X\r\n", protocol::nmea_checksum("GNHDT,nan,T"));
  o << "$GNHDT,nan,T" << cs; // valid checksum, NaN field: malformed
  o << "garbage line\r\n";
  return o.str();
}

int bad_checksum_lines() {
  int n = 0;
  for (int i = 0; i < kSettle + kMain; ++i)
    n += is_bad(i);
  return n;
}

struct Bounds {
  double lo, hi;
};
// 99.9 % chi-square interval of a sample sd with n - 1 dof for true sigma s.
Bounds chi2_bounds(double s, std::size_t n) {
  const double dof = double(n - 1);
  const boost::math::chi_squared c(dof);
  return {s * std::sqrt(boost::math::quantile(c, 0.0005) / dof),
          s * std::sqrt(boost::math::quantile(c, 0.9995) / dof)};
}

nlohmann::json summary(const std::string& dir) {
  return asvnav::testing::load_json(dir + "/summary.json");
}

} // namespace

TEST(GnssStaticCli, SyntheticLogRecoversSigmasMeanAndHeading) {
  const auto d = tmpdir("gnss_static");
  write(d + "/static.nmea", synthetic_log());
  const auto r =
      run("gnss-static " + d + "/static.nmea --drop-samples 200 --no-figures --out " + d + "/out");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto s = summary(d + "/out");
  ASSERT_EQ(bad_checksum_lines(), kBadChecksum);
  EXPECT_EQ(s["nmea"]["bad_checksum"], kBadChecksum);
  EXPECT_EQ(s["nmea"]["malformed"], 1); // the NaN heading
  const auto& p = s["position"];
  EXPECT_EQ(p["sentence"], "GGA");
  EXPECT_EQ(p["quality_used"], "rtk_fixed");
  const int n_float = kMain / 50;
  const int n_fixed = kMain - n_float - kBadChecksum;
  EXPECT_EQ(p["quality_counts"]["rtk_float"], n_float);
  EXPECT_EQ(p["quality_counts"]["rtk_fixed"], n_fixed);
  EXPECT_EQ(p["quality_counts"]["none"], kInvalid); // GGA code 0: no fix
  const std::size_t n = p["n"];
  EXPECT_EQ(n, std::size_t(n_fixed));
  // sigmas inside their 99.9 % chi-square intervals
  const char* axes[] = {"north", "east", "up"};
  for (int a = 0; a < 3; ++a) {
    const auto b = chi2_bounds(kSigmaFixed[a], n);
    const double sd = p[axes[a]]["sd_m"];
    EXPECT_GT(sd, b.lo) << axes[a];
    EXPECT_LT(sd, b.hi) << axes[a];
    EXPECT_LT(p[axes[a]]["sd_lo_m"].get<double>(), sd);
    EXPECT_NEAR(p[axes[a]]["mean_m"].get<double>(), 0.0, 1e-6); // deviations about the mean
  }
  // mean within 3.29 standard errors (99.9 %) of the true point, per axis
  const Eigen::Vector3d m =
      geo::LocalNed(kTruth).to_ned({p["mean_lat_deg"].get<double>(),
                                    p["mean_lon_deg"].get<double>(), p["mean_h_m"].get<double>()});
  const Eigen::Vector3d mneu(m.x(), m.y(), -m.z());
  for (int a = 0; a < 3; ++a)
    EXPECT_LT(std::abs(mneu[a]), 3.29 * kSigmaFixed[a] / std::sqrt(double(n))) << axes[a];
  // heading: circular mean across 0/360, sigma in its interval
  const auto& h = s["heading"];
  EXPECT_EQ(h["sentence"], "HDT");
  const std::size_t nh = h["n"];
  EXPECT_EQ(nh, std::size_t(kMain));
  const double hm = h["mean_deg"];
  EXPECT_LT(std::abs(std::remainder(hm - kHeadingDeg, 360.0)),
            3.29 * kHeadingSigmaDeg / std::sqrt(double(nh)));
  const auto hb = chi2_bounds(kHeadingSigmaDeg, nh);
  const double hsd = h["sd_deg"];
  EXPECT_GT(hsd, hb.lo);
  EXPECT_LT(hsd, hb.hi);
  // CSVs behind the figures
  const auto dev = read_csv(d + "/out/deviations.csv");
  ASSERT_EQ(dev.header, (std::vector<std::string>{"t_s", "north_m", "east_m", "up_m"}));
  EXPECT_EQ(dev.rows.size(), n);
  // the log crosses midnight: times keep increasing
  EXPECT_GT(std::stod(dev.rows.back()[0]), std::stod(dev.rows.front()[0]));
  EXPECT_NEAR(std::stod(dev.rows.back()[0]), 0.2 * (kSettle + kMain - 1), 1e-6);
  EXPECT_TRUE(fs::exists(d + "/out/heading.csv"));
  EXPECT_TRUE(fs::exists(d + "/out/histograms.csv"));
  EXPECT_TRUE(fs::exists(d + "/out/config.used.yaml"));
  // The mb-two.yaml fragment loads with the real loader and carries the measured sigmas.
  const auto cfg = io::load_gnss_config(d + "/out/mb-two.yaml");
  const auto& sig = cfg.driver.sigma_ned[static_cast<int>(FixQuality::kRtkFixed)];
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(sig[a], p[axes[a]]["sd_m"].get<double>(), 1e-5 * sig[a]) << axes[a];
  EXPECT_NEAR(cfg.driver.heading_sigma_rad, hsd * kDeg, 1e-5 * hsd * kDeg);
  const auto def = io::default_gnss_config();
  const int fl = static_cast<int>(FixQuality::kRtkFloat);
  EXPECT_EQ(cfg.driver.sigma_ned[fl], def.driver.sigma_ned[fl]); // untouched

  // Without dropping the settling period the 3 deg heading offset inflates the sigma.
  ASSERT_EQ(run("gnss-static " + d + "/static.nmea --no-figures --out " + d + "/all").rc, 0);
  const auto all = summary(d + "/all");
  EXPECT_GT(all["heading"]["sd_deg"].get<double>(), 5.0 * hb.hi);
  EXPECT_EQ(all["position"]["dropped"], 0);
  // --drop-seconds: 200 epochs at 5 Hz are 40 s (across midnight).
  ASSERT_EQ(
      run("gnss-static " + d + "/static.nmea --drop-seconds 39.9 --no-figures --out " + d + "/sec")
          .rc,
      0);
  const auto sec = summary(d + "/sec");
  EXPECT_EQ(sec["position"]["n"], n);
  EXPECT_EQ(sec["heading"]["n"], nh);
  // The RTK float fixes on their own.
  ASSERT_EQ(run("gnss-static " + d + "/static.nmea --quality rtk_float --no-figures --out " + d +
                "/float")
                .rc,
            0);
  const auto fs_ = summary(d + "/float");
  EXPECT_EQ(fs_["position"]["n"], n_float);
  const auto fb = chi2_bounds(kSigmaFloat, std::size_t(n_float));
  EXPECT_GT(fs_["position"]["north"]["sd_m"].get<double>(), fb.lo);
  EXPECT_LT(fs_["position"]["north"]["sd_m"].get<double>(), fb.hi);
  const auto fcfg = io::load_gnss_config(d + "/float/mb-two.yaml");
  EXPECT_NEAR(fcfg.driver.sigma_ned[fl].x(), fs_["position"]["north"]["sd_m"].get<double>(), 1e-5);
}

TEST(GnssStaticCli, GeodesyMatchesCartConvert) {
  // tests/data/geodesy/cartconvert_enu.txt: lat0 lon0 h0 lat lon h -> east north up. A log of
  // identical PTNL,GGK fixes at (lat, lon, h) with --reference lat0,lon0,h0 must give the mean's
  // offset from the reference as CartConvert's ENU. PTNL,GGK carries the ellipsoidal height
  // (3 decimals) and 8 decimals of latitude/longitude minutes, so 2 mm is the resolution.
  std::ifstream f(data("geodesy/cartconvert_enu.txt"));
  std::string line;
  int rows = 0;
  const auto d = tmpdir("gnss_static_geo");
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#')
      continue;
    std::istringstream ss(line);
    double lat0, lon0, h0, lat, lon, h, e, nn, u;
    ss >> lat0 >> lon0 >> h0 >> lat >> lon >> h >> e >> nn >> u;
    std::ostringstream o;
    for (int i = 0; i < 10; ++i) {
      protocol::PtnlGgk g;
      g.time_utc_s = 36000.0 + i;
      g.date = protocol::NmeaDate{2026, 6, 1};
      g.lat_deg = lat;
      g.lon_deg = lon;
      g.quality = 3; // RTK fixed
      g.satellites = 12;
      g.dop = 1.0;
      g.height_ellipsoid_m = h;
      o << protocol::encode_nmea(g);
      protocol::PtnlAvr a;
      a.time_utc_s = 36000.0 + i;
      a.yaw_deg = i % 2 ? 359.5 : 0.5; // circular mean 0
      a.quality = 3;
      a.range_m = 1.5;
      o << protocol::encode_nmea(a);
    }
    const std::string dir = d + "/" + std::to_string(rows);
    write(d + "/log" + std::to_string(rows) + ".nmea", o.str());
    std::ostringstream ref;
    ref.precision(17);
    ref << lat0 << "," << lon0 << "," << h0;
    const auto r = run("gnss-static " + d + "/log" + std::to_string(rows) +
                       ".nmea --no-figures --reference " + ref.str() + " --out " + dir);
    ASSERT_EQ(r.rc, 0) << r.err;
    const auto s = summary(dir);
    EXPECT_EQ(s["position"]["sentence"], "PTNL,GGK");
    EXPECT_EQ(s["position"]["quality_used"], "rtk_fixed");
    const auto& off = s["position"]["mean_minus_reference_m"];
    EXPECT_NEAR(off["north"].get<double>(), nn, 2e-3) << line;
    EXPECT_NEAR(off["east"].get<double>(), e, 2e-3) << line;
    EXPECT_NEAR(off["up"].get<double>(), u, 2e-3) << line;
    EXPECT_NEAR(s["position"]["north"]["sd_m"].get<double>(), 0.0, 1e-9);
    EXPECT_EQ(s["heading"]["sentence"], "PTNL,AVR");
    EXPECT_NEAR(std::remainder(s["heading"]["mean_deg"].get<double>(), 360.0), 0.0, 1e-9);
    EXPECT_NEAR(s["heading"]["sd_deg"].get<double>(), 0.5 * std::sqrt(10.0 / 9.0), 1e-9);
    // zero sigmas are floored so the fragment still loads
    EXPECT_NO_THROW(io::load_gnss_config(dir + "/mb-two.yaml"));
    ++rows;
  }
  EXPECT_EQ(rows, 3);
}

TEST(GnssStaticCli, BadInputStopsWithOneClearMessage) {
  const auto d = tmpdir("gnss_static_bad");
  std::string few;
  for (int i = 0; i < 10; ++i)
    few += gga(36000.0 + i, kTruth, 4) + hdt(10.0);
  write(d + "/few.nmea", few);
  write(d + "/nofix.nmea",
        hdt(1.0) + hdt(2.0) + "junk\n" + gga(36000, kTruth, 4).substr(0, 30) + "*00\r\n");
  std::string untimed;
  for (int i = 0; i < 5; ++i) {
    protocol::Gga g;
    g.talker = protocol::make_talker("GP");
    g.lat_deg = 57.0;
    g.lon_deg = 10.0;
    g.quality = 1;
    g.alt_msl_m = 3.0;
    untimed += protocol::encode_nmea(g);
  }
  write(d + "/untimed.nmea", untimed);
  fs::create_directories(d + "/norec");
  struct Case {
    std::string args;
    int rc;
    std::string msg;
  };
  const std::vector<Case> cases = {
      {"gnss-static " + d + "/missing.nmea --out " + d + "/o", 1, "does not exist"},
      {"gnss-static " + d + "/nofix.nmea --out " + d + "/o", 1, "no position fix"},
      {"gnss-static " + d + "/nofix.nmea --out " + d + "/o", 1, "bad checksum"},
      {"gnss-static " + d + "/few.nmea --drop-samples 10 --out " + d + "/o", 2, "removes all 10"},
      {"gnss-static " + d + "/few.nmea --drop-seconds 20 --out " + d + "/o", 2, "removes all 10"},
      {"gnss-static " + d + "/few.nmea --quality rtk --out " + d + "/o", 2, "--quality"},
      {"gnss-static " + d + "/few.nmea --quality dgps --out " + d + "/o", 1, "quality dgps"},
      {"gnss-static " + d + "/few.nmea --reference 57,x,3 --out " + d + "/o", 2, "--reference"},
      {"gnss-static " + d + "/few.nmea --reference 57,10 --out " + d + "/o", 2, "--reference"},
      {"gnss-static " + d + "/few.nmea --drop-seconds -1 --out " + d + "/o", 2, "--drop-seconds"},
      {"gnss-static " + d + "/untimed.nmea --drop-seconds 1 --out " + d + "/o", 2, "no UTC times"},
      {"gnss-static " + d + "/norec --out " + d + "/o", 1, "manifest"},
  };
  for (const auto& c : cases) {
    const auto r = run(c.args);
    EXPECT_EQ(r.rc, c.rc) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.msg), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_LE(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  // the untimed log works without --drop-seconds (autonomous, MSL + missing geoid separation)
  const auto r = run("gnss-static " + d + "/untimed.nmea --no-figures --out " + d + "/u");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto s = summary(d + "/u");
  EXPECT_EQ(s["position"]["quality_used"], "autonomous");
  EXPECT_EQ(s["nmea"]["gga_without_geoid_separation"], 5);
}

} // namespace gnss_static_cli_test
