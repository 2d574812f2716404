// `asvnav simulate --raw` end to end: writes a recording that the protocol decoders accept
// with zero CRC failures and zero rejected sentences, and whose samples, run through the
// drivers, agree with truth.csv within the configured noise (chi-square 99 % intervals).
#include <gtest/gtest.h>

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "asvnav/core/rotation.h"
#include "asvnav/core/units.h"
#include "asvnav/io/output.h"
#include "asvnav/io/recording.h"
#include "asvnav/io/sensor_config.h"
#include "asvnav/sensors/encoders.h"
#include "asvnav/sensors/gnss_driver.h"
#include "asvnav/sensors/stim300_driver.h"
#include "cli_util.h"

// Its own namespace: the CLI tests are compiled as unity files (tests/CMakeLists.txt).
namespace simulate_raw_cli_test {

using namespace asvnav;
namespace fs = std::filesystem;

namespace {

bool in_chi2_99(double sum_sq_normalised, double dof) {
  const boost::math::chi_squared chi(dof);
  return sum_sq_normalised > boost::math::quantile(chi, 0.005) &&
         sum_sq_normalised < boost::math::quantile(chi, 0.995);
}

struct Truth {
  std::vector<std::vector<double>> rows; // t_s, x, y, z, phi, theta, psi, u, v, w, p, q, r...
  // Linear interpolation of column c at time t (200 Hz rows).
  double at(double t, int c) const {
    const double dt = rows[1][0] - rows[0][0];
    const auto i = static_cast<std::size_t>(std::floor(t / dt));
    if (i + 1 >= rows.size())
      return rows.back()[c];
    const double a = (t - rows[i][0]) / dt;
    return rows[i][c] * (1 - a) + rows[i + 1][c] * a;
  }
};

Truth read_truth(const std::string& path) {
  Truth t;
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line.rfind("t_s,x_n_m,y_n_m,z_n_m,phi_rad,theta_rad,psi_rad,u_m_per_s", 0), 0u);
  while (std::getline(f, line)) {
    std::vector<double> r;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ','))
      r.push_back(std::stod(cell));
    t.rows.push_back(r);
  }
  return t;
}

std::string run_simulate(const std::string& name, double duration, const std::string& gnss_extra,
                         const std::string& heading) {
  const fs::path dir = asvnav::testing::tmpdir("simraw_" + name);
  const std::string scen = (dir / "scenario.yaml").string();
  io::write_text(scen,
                 "name: raw-test\nduration_s: " + std::to_string(duration) +
                     "\nrate_hz: 2000.0\nseed: 3\n"
                     "inputs:\n  - {t_start_s: 0.0, thrust_N: 30.0, thruster_angle_deg: 36.0}\n");
  std::string gnss = io::read_text(asvnav::testing::source("config/sensors/mb-two.yaml"));
  const auto pos = gnss.find("  schedule: []");
  EXPECT_NE(pos, std::string::npos);
  gnss.replace(pos, std::string("  schedule: []").size(), gnss_extra);
  const auto hp = gnss.find("heading_sentence: hdt");
  gnss.replace(hp, std::string("heading_sentence: hdt").size(), "heading_sentence: " + heading);
  const std::string gpath = (dir / "gnss.yaml").string();
  io::write_text(gpath, gnss);
  const std::string out = (dir / "out").string();
  const auto r = asvnav::testing::run("simulate --scenario " + scen + " --raw --stim300 " +
                                      asvnav::testing::source("config/sensors/stim300.yaml") +
                                      " --gnss " + gpath + " --out " + out);
  EXPECT_EQ(r.rc, 0) << r.err;
  return out;
}

} // namespace

TEST(SimulateRaw, RecordingDecodesCleanlyAndMatchesTruth) {
  const std::string out =
      run_simulate("hdt", 20.0,
                   "  schedule:\n    - {t_start_s: 5.0, t_end_s: 7.0, fix: none}\n"
                   "    - {t_start_s: 10.0, t_end_s: 12.0, fix: autonomous}",
                   "hdt");
  io::RecordingReader rec(out + "/recording");
  const auto& man = rec.manifest();
  ASSERT_EQ(man.devices.size(), 3u);
  EXPECT_EQ(man.simulation["truth_file"], "../truth.csv");
  EXPECT_TRUE(fs::exists(out + "/recording/" + man.simulation["truth_file"].get<std::string>()));
  const Truth truth = read_truth(out + "/truth.csv");
  ASSERT_EQ(truth.rows.size(), 4001u);

  const auto stim =
      io::load_stim300_config(std::string(ASVNAV_SOURCE_DIR) + "/config/sensors/stim300.yaml");
  const auto gcfg = io::load_gnss_config(out + "/../gnss.yaml");
  sensors::Stim300Driver imu(stim.driver);
  sensors::GnssDriverOptions go = gcfg.driver;
  go.base_station = geo::GeodeticPoint{man.simulation["origin_lat_deg"].get<double>(),
                                       man.simulation["origin_lon_deg"].get<double>(),
                                       man.simulation["origin_h_ellipsoid_m"].get<double>()};
  sensors::GnssDriver gnss(go);
  std::vector<sensors::ImuSample> imu_out;
  std::vector<sensors::InclinometerSample> incl_out;
  std::vector<sensors::GnssSample> gnss_out;
  std::size_t enc_lines = 0, enc_bad = 0;
  std::string enc_buf;
  io::RecordingChunk c;
  while (rec.next(c)) {
    if (c.device == 0) {
      imu.feed(c.bytes, c.t_ns,
               [&](const sensors::ImuSample& a, const sensors::InclinometerSample& b) {
                 imu_out.push_back(a);
                 incl_out.push_back(b);
               });
    } else if (c.device == 1) {
      gnss.feed(c.bytes, c.t_ns, [&](const sensors::GnssSample& s) { gnss_out.push_back(s); });
    } else {
      enc_buf.append(c.bytes.begin(), c.bytes.end());
      std::size_t nl;
      while ((nl = enc_buf.find('\n')) != std::string::npos) {
        ++enc_lines;
        enc_bad += !sensors::parse_encoder_line(enc_buf.substr(0, nl + 1)).has_value();
        enc_buf.erase(0, nl + 1);
      }
    }
  }
  imu.flush([&](const sensors::ImuSample& a, const sensors::InclinometerSample& b) {
    imu_out.push_back(a);
    incl_out.push_back(b);
  });
  gnss.flush([&](const sensors::GnssSample& s) { gnss_out.push_back(s); });

  // Protocol level: every byte accepted.
  const auto& fs_ = imu.framer_stats();
  EXPECT_EQ(fs_.crc_failures, 0u);
  EXPECT_EQ(fs_.bytes_skipped, 0u);
  EXPECT_EQ(fs_.samples_lost, 0u);
  EXPECT_EQ(fs_.frames_accepted, 40001u);
  EXPECT_EQ(gnss.nmea_stats().rejected(), 0u);
  EXPECT_EQ(gnss.stats().late_sentences, 0u);
  EXPECT_EQ(enc_lines, 401u);
  EXPECT_EQ(enc_bad, 0u);

  // IMU: 4000 full blocks (the lone last sample is a block the end cut short, dropped); gyro z
  // against the truth's yaw rate.
  ASSERT_EQ(imu_out.size(), 4000u);
  EXPECT_EQ(imu.averager_stats().truncated_blocks, 1u);
  const auto& mo = stim.emulator.model;
  const double sig_avg = mo.gyro_arw_rad_per_sqrt_s * std::sqrt(mo.sample_rate_hz / 10.0);
  std::vector<double> res;
  for (std::size_t i = 0; i < imu_out.size(); ++i) {
    EXPECT_EQ(imu_out[i].n_valid, 10);
    res.push_back(imu_out[i].gyro_b.z() - truth.at(ns_to_s(imu_out[i].t_ns), 12));
  }
  double mean = 0, ss = 0;
  for (double r : res)
    mean += r;
  mean /= res.size();
  for (double r : res)
    ss += (r - mean) * (r - mean);
  EXPECT_TRUE(in_chi2_99(ss / (sig_avg * sig_avg), res.size() - 1.0))
      << "residual std " << std::sqrt(ss / res.size()) << " expected " << sig_avg;
  EXPECT_LT(std::abs(mean), 5 * mo.gyro_turn_on_bias_sigma_rad_per_s + 5 * sig_avg / 60);
  // Inclinometer: roll within a few tenths of a degree of the truth (noise 0.07 deg, low pass,
  // turn-induced tilt and the compensated mounting bias).
  for (std::size_t i = 100; i + 1 < incl_out.size(); i += 97)
    EXPECT_NEAR(incl_out[i].roll_rad, truth.at(ns_to_s(incl_out[i].t_ns), 4), deg2rad(2.0));

  // GNSS: 101 epochs; 10 without position during the outage; positions against truth.
  ASSERT_EQ(gnss_out.size(), 101u);
  const auto& gm = gcfg.emulator.model;
  double chi_rtk = 0, chi_aut = 0, chi_h = 0;
  int n_rtk = 0, n_aut = 0, n_none = 0;
  for (const auto& s : gnss_out) {
    const double t = ns_to_s(s.t_ns);
    ASSERT_TRUE(s.utc_unix_ns.has_value());
    EXPECT_EQ(*s.utc_unix_ns, gcfg.emulator.start_utc_unix_ns + s.t_ns);
    if (t >= 5.0 && t < 7.0) {
      EXPECT_FALSE(s.has_position());
      EXPECT_FALSE(s.heading_rad.has_value());
      ++n_none;
      continue;
    }
    ASSERT_TRUE(s.has_position()) << t;
    const Vector3d p(truth.at(t, 1), truth.at(t, 2), truth.at(t, 3));
    const Matrix3d R = core::R_nb(truth.at(t, 4), truth.at(t, 5), truth.at(t, 6));
    const Vector3d err = *s.p_n - (p + R * gm.antenna_lever_b);
    EXPECT_TRUE(s.sigma_from_gst);
    const Vector3d z = err.cwiseQuotient(s.sigma_p_n);
    if (t >= 10.0 && t < 12.0) {
      EXPECT_EQ(s.fix, FixQuality::kAutonomous);
      chi_aut += z.squaredNorm();
      ++n_aut;
    } else {
      EXPECT_EQ(s.fix, FixQuality::kRtkFixed);
      chi_rtk += z.squaredNorm();
      ++n_rtk;
    }
    ASSERT_TRUE(s.heading_rad.has_value());
    const double dh = core::wrap_angle(*s.heading_rad - truth.at(t, 6));
    chi_h += dh * dh / (gm.heading_sigma_rad * gm.heading_sigma_rad);
  }
  EXPECT_EQ(n_none, 10);
  EXPECT_EQ(n_aut, 10);
  EXPECT_TRUE(in_chi2_99(chi_rtk, 3.0 * n_rtk)) << chi_rtk / (3.0 * n_rtk);
  EXPECT_TRUE(in_chi2_99(chi_aut, 3.0 * n_aut)) << chi_aut / (3.0 * n_aut);
  EXPECT_TRUE(in_chi2_99(chi_h, n_rtk + n_aut)) << chi_h / (n_rtk + n_aut);
}

TEST(SimulateRaw, PtnlAvrHeadingAndSameSeedSameBytes) {
  const std::string a = run_simulate("avr1", 2.0, "  schedule: []", "avr");
  const std::string b = run_simulate("avr2", 2.0, "  schedule: []", "avr");
  const std::string nmea = io::read_text(a + "/recording/gnss.nmea");
  EXPECT_NE(nmea.find("$PTNL,AVR,"), std::string::npos);
  EXPECT_EQ(nmea.find("HDT"), std::string::npos);
  for (const char* f : {"stim300.bin", "gnss.nmea", "encoders.txt", "stim300.bin.idx"})
    EXPECT_EQ(io::read_text(a + "/recording/" + f), io::read_text(b + "/recording/" + f)) << f;
  io::RecordingReader rec(a + "/recording");
  sensors::GnssDriver g;
  std::vector<sensors::GnssSample> out;
  io::RecordingChunk c;
  while (rec.next(1, c))
    g.feed(c.bytes, c.t_ns, [&](const sensors::GnssSample& s) { out.push_back(s); });
  ASSERT_EQ(out.size(), 11u);
  EXPECT_EQ(g.nmea_stats().rejected(), 0u);
  for (const auto& s : out)
    EXPECT_TRUE(s.heading_rad.has_value());
}

} // namespace simulate_raw_cli_test
