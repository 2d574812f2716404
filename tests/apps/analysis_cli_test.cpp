// End-to-end tests of the analysis subcommands (allan, whiteness, ...): outputs against the
// reference data, and one clear message with the right exit code for every kind of bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "asvnav/core/random.h"
#include "asvnav/io/recording.h"
#include "asvnav/protocol/stim300.h"
#include "cli_util.h"

// Its own namespace: the CLI tests are compiled as unity files (tests/CMakeLists.txt).
namespace analysis_cli_test {

using namespace asvnav;
namespace fs = std::filesystem;
using asvnav::testing::data;
using asvnav::testing::load_json;
using asvnav::testing::read_csv;
using asvnav::testing::run;
using asvnav::testing::tmpdir;
using asvnav::testing::write;

namespace {

// A STIM300 recording (io::RecordingWriter: one chunk per datagram, 2 kHz receive times) of n
// samples filled by fill(i, sample). sample_rate_hz > 0 is written into the manifest.
template <class Fill>
void record_stim300(const fs::path& dir, protocol::Stim300Datagram dg, std::size_t n, Fill&& fill,
                    double sample_rate_hz = 0.0) {
  protocol::Stim300Config cfg;
  cfg.datagram = dg;
  io::RecordingManifest m;
  m.devices = {
      {"stim300", "stim300.bin", io::stim300_protocol(static_cast<std::uint8_t>(dg)), 921600}};
  m.devices[0].sample_rate_hz = sample_rate_hz;
  io::RecordingWriter w(dir.string(), m);
  for (std::size_t i = 0; i < n; ++i) {
    protocol::Stim300Sample s;
    fill(i, s);
    s.counter = static_cast<std::uint8_t>(i & 0xFF);
    const auto bytes = protocol::encode_stim300(s, cfg);
    w.write(0, static_cast<TimeNs>(i) * 500'000, bytes);
  }
  w.close();
}

// A small STIM300 recording: white noise of known density on every channel.
void write_recording(const fs::path& dir, protocol::Stim300Datagram dg, std::size_t n,
                     double gyro_sigma, double acc_sigma, double sample_rate_hz = 0.0) {
  core::RandomStream rs(77);
  record_stim300(
      dir, dg, n,
      [&](std::size_t, protocol::Stim300Sample& s) {
        for (int k = 0; k < 3; ++k) {
          s.gyro[k] = gyro_sigma * rs.normal();
          s.acc[k] = (k == 2 ? -9.80665 : 0.0) + acc_sigma * rs.normal();
          s.incl[k] = (k == 2 ? -9.80665 : 0.0) + acc_sigma * rs.normal();
        }
      },
      sample_rate_hz);
}

} // namespace

TEST(AllanCli, PhaseDatMatchesStable32) {
  const auto out = tmpdir("allan_phase");
  const auto r =
      run("allan " + data("allan/PHASE.DAT") + " --data phase --tau0 1 --no-figures --out " + out);
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto rows = read_csv(out + "/allan.csv");
  ASSERT_EQ(rows.header, (std::vector<std::string>{"channel", "tau_s", "n", "adev", "oadev",
                                                   "oadev_lo", "oadev_hi"}));
  // Stable32 octave OADEV (tests/data/allan/phase_dat_oadev_octave.txt).
  const double want[] = {2.9223e-01, 2.0102e-01, 1.4479e-01, 1.0570e-01,
                         6.1915e-02, 4.8082e-02, 3.6237e-02, 2.7674e-02};
  ASSERT_EQ(rows.rows.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i)
    EXPECT_NEAR(std::stod(rows.rows[i][4]), want[i], 1e-4 * want[i]) << i;
  const auto s = load_json(out + "/summary.json");
  EXPECT_EQ(s["n_samples"], 1000);
  EXPECT_TRUE(s["channels"]["x"]["coefficients"].contains("bias_instability_ieee"));
  EXPECT_TRUE(fs::exists(out + "/config.used.yaml"));
}

TEST(AllanCli, RecordingGivesNineChannelsAndTheirNoise) {
  const auto dir = tmpdir("allan_rec");
  const double tau0 = 1.0 / 2000.0, gs = 1e-3, as = 2e-3;
  write_recording(dir + "/rec", protocol::Stim300Datagram::RateAccIncl, 40000, gs, as);
  const auto r = run("allan " + dir + "/rec --tau0 0.0005 --no-figures --out " + dir + "/out");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto s = load_json(dir + "/out/summary.json");
  ASSERT_EQ(s["channels"].size(), 9u);
  EXPECT_EQ(s["n_samples"], 40000);
  // White noise of sigma per sample: N = sigma sqrt(tau0). The 24-bit quantisation of the
  // datagram (2^-14 deg/s, 2^-19 g) is far below these sigmas. Tolerance: 4 of the reported
  // (conservative) relative standard uncertainties.
  auto check = [&](const char* ch, double sigma) {
    const auto& c = s["channels"][ch]["coefficients"];
    const double n = c["random_walk"], rel = c["random_walk_rel_sigma"];
    EXPECT_GT(rel, 0.0);
    EXPECT_LT(rel, 0.05);
    EXPECT_NEAR(n, sigma * std::sqrt(tau0), 4.0 * rel * sigma * std::sqrt(tau0)) << ch;
  };
  for (const char* ch : {"gyro_x", "gyro_y", "gyro_z"}) {
    check(ch, gs);
    EXPECT_TRUE(s["channels"][ch]["datasheet_units"].contains("angle_random_walk_deg_per_sqrt_h"));
  }
  for (const char* ch : {"acc_x", "acc_y", "acc_z", "incl_x", "incl_y", "incl_z"})
    check(ch, as);
}

// Without --tau0 the sampling interval comes from the manifest's sample_rate_hz, else the
// thesis's 2000 Hz is assumed; either way the summary names the source.
TEST(AllanCli, RecordingTau0FromTheManifestElseAssumed) {
  const auto dir = tmpdir("allan_tau0");
  write_recording(dir + "/rate", protocol::Stim300Datagram::RateAccIncl, 2000, 1e-3, 1e-3, 1000.0);
  write_recording(dir + "/norate", protocol::Stim300Datagram::RateAccIncl, 2000, 1e-3, 1e-3);
  const auto r = run("allan " + dir + "/rate --no-figures --out " + dir + "/o1");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto s = load_json(dir + "/o1/summary.json");
  EXPECT_DOUBLE_EQ(s["tau0_s"].get<double>(), 1e-3);
  EXPECT_EQ(s["recording"]["tau0_source"], "manifest.json");
  const auto r2 = run("allan " + dir + "/norate --no-figures --out " + dir + "/o2");
  ASSERT_EQ(r2.rc, 0) << r2.err;
  const auto s2 = load_json(dir + "/o2/summary.json");
  EXPECT_DOUBLE_EQ(s2["tau0_s"].get<double>(), 5e-4);
  EXPECT_NE(s2["recording"]["tau0_source"].get<std::string>().find("assumed"), std::string::npos);
}

TEST(AllanCli, BadInputStopsWithOneClearMessage) {
  const auto d = tmpdir("allan_bad");
  struct Case {
    std::string args;
    int rc;
    std::string msg;
  };
  write(d + "/one.txt", "1\n2\n3\n4\n5\n6\n7\n8\n9\n10\n");
  write(d + "/nonnum.txt", "1\n2\nabc\n4\n");
  write(d + "/few.txt", "1\n2\n3\n");
  write(d + "/back.csv", "t_s,x\n0,1\n1,2\n0.5,3\n2,4\n");
  write(d + "/nonuni.csv", "t_s,x\n0,1\n1,2\n2,3\n3.5,4\n4.5,5\n5.5,6\n6.5,7\n7.5,8\n8.5,9\n");
  write(d + "/ragged.csv", "t_s,x\n0,1\n1\n");
  write(d + "/empty.txt", "# nothing\n");
  fs::create_directories(d + "/norec");
  {
    io::RecordingManifest m;
    m.devices = {{"gnss", "gnss.nmea", "nmea0183", 115200}};
    io::RecordingWriter(d + "/nostim", m).close();
  }
  write_recording(d + "/noincl", protocol::Stim300Datagram::RateAcc, 200, 1e-3, 1e-3);
  const std::vector<Case> cases = {
      {"allan " + d + "/one.txt --out " + d + "/o", 2, "--tau0"},
      {"allan " + d + "/one.txt --tau0 -1 --out " + d + "/o", 2, "--tau0"},
      {"allan " + d + "/one.txt --tau0 1 --taus weekly --out " + d + "/o", 2, "--taus"},
      {"allan " + d + "/one.txt --tau0 1 --data speed --out " + d + "/o", 2, "--data"},
      {"allan " + d + "/nonnum.txt --tau0 1 --out " + d + "/o", 1, "nonnum.txt:3"},
      {"allan " + d + "/few.txt --tau0 1 --out " + d + "/o", 2, "at least 8 samples"},
      {"allan " + d + "/back.csv --out " + d + "/o", 1, "does not increase"},
      {"allan " + d + "/nonuni.csv --out " + d + "/o", 1, "non-uniform"},
      {"allan " + d + "/ragged.csv --out " + d + "/o", 1, "ragged.csv:3"},
      {"allan " + d + "/empty.txt --tau0 1 --out " + d + "/o", 1, "no data rows"},
      {"allan " + d + "/missing.txt --tau0 1 --out " + d + "/o", 1, "does not exist"},
      {"allan " + d + "/one.txt --tau0 1 --column y --out " + d + "/o", 1, "no column 'y'"},
      {"allan " + d + "/norec --out " + d + "/o", 1, "no manifest.json"},
      {"allan " + d + "/nostim --out " + d + "/o", 1, "has no stim300 device"},
      {"allan " + d + "/noincl --tau0 0.0005 --out " + d + "/o", 1, "inclinometer"},
  };
  for (const auto& c : cases) {
    const auto r = run(c.args);
    EXPECT_EQ(r.rc, c.rc) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.msg), std::string::npos) << c.args << "\n" << r.err;
    // one line
    EXPECT_LE(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST(WhitenessCli, LhMatchesR) {
  const auto out = tmpdir("white_lh");
  const auto r =
      run("whiteness " + data("stats/lh.txt") + " --lags 1,5,10,20 --no-figures --out " + out);
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto s = load_json(out + "/summary.json");
  EXPECT_EQ(s["n"], 48);
  auto rel = [](double got, double want) { EXPECT_NEAR(got, want, 1e-8 * std::fabs(want)); };
  // R 4.2.2 (tests/data/stats/R_reference_lh.txt)
  const double lb[] = {16.9137917580, 22.6731850021, 25.3509303605, 35.5494439488};
  const double lbp[] = {3.911634108e-05, 0.0003897448039, 0.004718556595, 0.01736577915};
  const double bp[] = {15.8989642525, 21.0335723018, 23.0948095261, 29.4886048218};
  for (int i = 0; i < 4; ++i) {
    rel(s["ljung_box"][i]["q"], lb[i]);
    rel(s["ljung_box"][i]["p"], lbp[i]);
    rel(s["box_pierce"][i]["q"], bp[i]);
  }
  rel(s["acf"][0], 0.575524475524);
  rel(s["jarque_bera"]["statistic"], 1.7566610159);
  rel(s["jarque_bera"]["p"], 0.4154759668);
  rel(s["skewness"], 0.283657439968);
  rel(s["kurtosis"], 2.254021223532);
}

TEST(WhitenessCli, DecimatedAndAveragedVariantsAndFigures) {
  const auto d = tmpdir("white_var");
  std::ostringstream o;
  o << "t_s,gyro_x_rad_per_s\n";
  core::RandomStream rs(8);
  for (int i = 0; i < 4000; ++i)
    o << i * 0.0005 << "," << rs.normal() << "\n";
  write(d + "/g.csv", o.str());
  const auto r = run("whiteness " + d + "/g.csv --decimate 10 --average 10 --out " + d + "/out");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto s = load_json(d + "/out/summary.json");
  EXPECT_EQ(s["variants"]["decimated_10"]["n"], 400);
  EXPECT_EQ(s["variants"]["averaged_10"]["n"], 400);
  EXPECT_NEAR(s["variants"]["averaged_10"]["sample_interval_s"].get<double>(), 0.005, 1e-12);
  if (fs::exists("/usr/bin/python3")) {
    EXPECT_TRUE(fs::exists(d + "/out/figures/whiteness_raw.png"));
  }
}

TEST(WhitenessCli, BadInput) {
  const auto d = tmpdir("white_bad");
  write(d + "/two.csv", "a,b\n1,2\n3,4\n5,6\n");
  write(d + "/short.txt", "1\n2\n3\n4\n5\n");
  write(d + "/nan.txt", "1\n2\nnan\n4\n5\n");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"whiteness " + d + "/two.csv --out " + d + "/o", "--column"},
      {"whiteness " + d + "/short.txt --lags 10 --out " + d + "/o", "lag 10"},
      {"whiteness " + d + "/short.txt --lags 1,x --out " + d + "/o", "--lags"},
      {"whiteness " + d + "/nan.txt --lags 1 --out " + d + "/o", "nan.txt:3"},
  };
  for (const auto& [args, msg] : cases) {
    const auto r = run(args);
    EXPECT_NE(r.rc, 0) << args;
    EXPECT_NE(r.err.find(msg), std::string::npos) << args << "\n" << r.err;
  }
}

TEST(ThrustTableCli, TableC1InTheVesselFormat) {
  const auto d = tmpdir("thrust");
  // Thesis table C.1 as measured heights; scale from its 15 deg row (eq. C.1).
  write(d + "/pull.csv",
        "lever_deg,height_px\n40,90.72\n35,171.57\n30,229.33\n25,235.35\n20,247.02\n15,259.94\n"
        "45,0\n");
  char scale[64];
  std::snprintf(scale, sizeof scale, "%.17g", 94.284 / 259.94);
  const auto r = run("thrust-table " + d + "/pull.csv --no-figures --scale-N-per-px " +
                     std::string(scale) + " --out " + d + "/out");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto s = load_json(d + "/out/summary.json");
  ASSERT_EQ(s["table"].size(), 7u);
  EXPECT_EQ(s["table"][0]["lever_deg"], 15.0);
  EXPECT_NEAR(s["table"][0]["force_N"].get<double>(), 94.284, 1e-4);
  EXPECT_NEAR(s["table"][5]["force_N"].get<double>(), 32.905, 0.01); // 40 deg, table C.1
  std::ifstream y(d + "/out/vessel.yaml");
  std::stringstream ss;
  ss << y.rdbuf();
  EXPECT_NE(ss.str().find("throttle_lever_deg: [15, 20, 25, 30, 35, 40, 45]"), std::string::npos);
  write(d + "/neg.csv", "lever_deg,force_N\n10,5\n20,-1\n");
  EXPECT_EQ(run("thrust-table " + d + "/neg.csv --out " + d + "/o").rc, 2);
  write(d + "/nocol.csv", "lever_deg,kg\n10,5\n20,1\n");
  EXPECT_NE(run("thrust-table " + d + "/nocol.csv --out " + d + "/o").err.find("force_N"),
            std::string::npos);
  EXPECT_EQ(run("thrust-table " + d + "/pull.csv --out " + d + "/o").rc, 2); // no scale
}

TEST(SysidCli, YawDecayAndBadInput) {
  const auto d = tmpdir("sysid");
  std::ostringstream o;
  o << "t_s,r_rad_per_s\n";
  for (int i = 0; i < 300; ++i)
    o << i * 0.05 << "," << 0.2 * std::exp(-0.27 * i * 0.05) << "\n";
  write(d + "/yaw.csv", o.str());
  auto r = run("sysid " + d + "/yaw.csv --axis yaw --no-figures --out " + d + "/out");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto s = load_json(d + "/out/summary.json");
  EXPECT_NEAR(s["coefficients"]["d_psi_per_s"]["value"].get<double>(), 0.27, 1e-6);
  EXPECT_TRUE(fs::exists(d + "/out/vessel.yaml"));
  EXPECT_EQ(run("sysid " + d + "/yaw.csv --axis twist --out " + d + "/o").rc, 2);
  write(d + "/back.csv", "t_s,r\n0,1\n1,0.5\n0.5,0.2\n");
  EXPECT_EQ(run("sysid " + d + "/back.csv --axis yaw --out " + d + "/o").rc, 1);
  write(d + "/flat.csv", "t_s,phi\n0,0\n1,0\n2,0\n3,0\n4,0\n5,0\n6,0\n7,0\n8,0\n9,0\n10,0\n11,0\n"
                         "12,0\n13,0\n14,0\n15,0\n16,0\n");
  r = run("sysid " + d + "/flat.csv --axis roll --out " + d + "/o");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("zero crossings"), std::string::npos) << r.err;
}

TEST(InclBiasCli, BiasWithinItsBatchMeansError) {
  const auto d = tmpdir("incl");
  core::RandomStream rs(5);
  const double phi = -0.4 * M_PI / 180, th = -0.2539 * M_PI / 180, g = 9.80665;
  double ex = 0, ey = 0; // AR(1) coloured noise, a = 0.95 (thesis app. E: ~40-sample memory)
  record_stim300(d + "/rec", protocol::Stim300Config{}.datagram, 30000,
                 [&](std::size_t, protocol::Stim300Sample& s) {
                   ex = 0.95 * ex + 3e-4 * rs.normal();
                   ey = 0.95 * ey + 3e-4 * rs.normal();
                   s.incl = Eigen::Vector3d(g * std::sin(th), -g * std::sin(phi) * std::cos(th),
                                            -g * std::cos(phi) * std::cos(th)) +
                            Eigen::Vector3d(ex, ey, 0);
                 });
  const auto r = run("incl-bias " + d + "/rec --out " + d + "/out");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto s = load_json(d + "/out/summary.json");
  const double rb = s["roll"]["bias_deg"], rse = s["roll"]["stderr_deg"];
  EXPECT_GT(rse, 2.0 * s["roll"]["stderr_iid_deg"].get<double>()); // coloured noise
  EXPECT_NEAR(rb, -0.4, 4.0 * rse);
  EXPECT_NEAR(s["pitch"]["bias_deg"].get<double>(), -0.2539,
              4.0 * s["pitch"]["stderr_deg"].get<double>());
  EXPECT_EQ(run("incl-bias " + d + "/nothing --out " + d + "/o").rc, 1);
}

} // namespace analysis_cli_test
