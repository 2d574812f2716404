// `asvnav decode ...` end to end (the binary is built before the tests, see tests/CMakeLists).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "asvnav/protocol/stim300.h"
#include "cli_util.h"

// Its own namespace: the CLI tests are compiled as unity files (tests/CMakeLists.txt).
namespace decode_cli_test {

namespace {

using CliResult = asvnav::testing::RunResult;
using asvnav::testing::data;
using asvnav::testing::run;

const std::string kGpsd = data("gpsd/");

TEST(DecodeCli, NmeaJsonLines) {
  const CliResult r = run("decode nmea --json " + kGpsd + "hemi.log");
  ASSERT_EQ(r.rc, 0);
  std::istringstream in(r.out);
  std::string line;
  int n = 0, hdt = 0, with_lat = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    ++n;
    ASSERT_TRUE(j.contains("sentence"));
    if (j["sentence"] == "HDT") {
      ++hdt;
      ASSERT_TRUE(j.contains("heading_deg"));
    }
    if (j["sentence"] == "GGA") {
      for (const char* k :
           {"time_utc", "lat_deg", "lon_deg", "alt_msl_m", "geoid_sep_m", "quality"})
        ASSERT_TRUE(j.contains(k)) << k;
      with_lat += !j["lat_deg"].is_null();
    }
  }
  EXPECT_EQ(n, 215 + 215 + 215 + 108); // GGA, HDT, VTG, ZDA lines of hemi.log
  EXPECT_EQ(hdt, 215);
  EXPECT_GT(with_lat, 0);
}

TEST(DecodeCli, NmeaSummary) {
  const CliResult r = run("decode nmea " + kGpsd + "ericsson-gru04.log");
  ASSERT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("accepted: 4"), std::string::npos) << r.out; // 2 GGA, VTG, ZDA
  EXPECT_NE(r.out.find("rejected.unknown:"), std::string::npos);
}

TEST(DecodeCli, Stim300) {
  const std::string path = ::testing::TempDir() + "/stim.bin";
  {
    std::ofstream f(path, std::ios::binary);
    asvnav::protocol::Stim300Sample s;
    const asvnav::protocol::Stim300Config cfg{};
    for (int i = 0; i < 10; ++i) {
      s.counter = static_cast<std::uint8_t>(i == 9 ? 10 : i); // one lost sample
      const auto d = asvnav::protocol::encode_stim300(s, cfg);
      f.write(reinterpret_cast<const char*>(d.data()), static_cast<std::streamsize>(d.size()));
    }
  }
  const CliResult r = run("decode stim300 --json " + path);
  ASSERT_EQ(r.rc, 0);
  std::istringstream in(r.out);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_TRUE(j.contains("gyro_rad_per_s") && j.contains("acc_m_per_s2"));
    ++n;
  }
  EXPECT_EQ(n, 10);
  const CliResult s = run("decode stim300 " + path);
  EXPECT_NE(s.out.find("samples_lost: 1"), std::string::npos) << s.out;
}

TEST(DecodeCli, Errors) {
  EXPECT_EQ(run("decode nmea /nonexistent/file.log").rc, 1);
  EXPECT_EQ(run("decode stim300 /nonexistent/file.bin").rc, 1);
  EXPECT_EQ(run("decode stim300 " + kGpsd + "hemi.log --datagram 0x95").rc, 2);
  EXPECT_EQ(run("decode stim300 " + kGpsd + "hemi.log --acc-range 7").rc, 2);
  EXPECT_EQ(run("decode stim300 " + kGpsd + "hemi.log --gyro fast").rc, 2);
}

} // namespace

} // namespace decode_cli_test
