// NMEA outputs to survey software: PASHR against NovAtel's worked example, the encoders
// against gpsd's logs byte for byte (where the logs use the encoders' decimals), and the
// resolution a survey needs (docs/protocols.md, "NMEA 0183").
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "asvnav/core/random.h"
#include "asvnav/protocol/nmea.h"

namespace asvnav::protocol {
namespace {

std::string body_of(const std::string& line) {
  return line.substr(0, line.size() - 2); // without CR LF
}

// NovAtel OEM7 Commands and Logs Reference Manual, "PASHR" log, example.
constexpr const char* kNovatelPashr =
    "$PASHR,163029.000,158.09,T,-0.30,+0.31,+0.01,0.029,0.029,0.059,1,1*3B";

TEST(Pashr, NovatelExampleDecodes) {
  NmeaSentence s;
  ASSERT_EQ(parse_nmea(kNovatelPashr, s), NmeaError::Ok);
  ASSERT_TRUE(std::holds_alternative<Pashr>(s));
  EXPECT_EQ(sentence_name(s), "PASHR");
  const auto& p = std::get<Pashr>(s);
  EXPECT_DOUBLE_EQ(*p.time_utc_s, 16 * 3600.0 + 30 * 60.0 + 29.0);
  EXPECT_DOUBLE_EQ(*p.heading_deg, 158.09);
  EXPECT_DOUBLE_EQ(*p.roll_deg, -0.30);
  EXPECT_DOUBLE_EQ(*p.pitch_deg, 0.31);
  EXPECT_DOUBLE_EQ(*p.heave_m, 0.01);
  EXPECT_DOUBLE_EQ(*p.roll_sigma_deg, 0.029);
  EXPECT_DOUBLE_EQ(*p.pitch_sigma_deg, 0.029);
  EXPECT_DOUBLE_EQ(*p.heading_sigma_deg, 0.059);
  EXPECT_EQ(p.gnss_quality, 1);
  EXPECT_EQ(p.ins_status, 1);
}

TEST(Pashr, EncodesNovatelExampleByteForByte) {
  Pashr p;
  p.time_utc_s = 16 * 3600.0 + 30 * 60.0 + 29.0;
  p.heading_deg = 158.09;
  p.roll_deg = -0.30;
  p.pitch_deg = 0.31;
  p.heave_m = 0.01;
  p.roll_sigma_deg = 0.029;
  p.pitch_sigma_deg = 0.029;
  p.heading_sigma_deg = 0.059;
  p.gnss_quality = 1;
  p.ins_status = 1;
  EXPECT_EQ(encode_nmea(p), std::string(kNovatelPashr) + "\r\n");
}

TEST(Pashr, WithoutInsStatusFieldAndEmptyHeave) {
  // The NovAtel OEM6 form ends after the GNSS quality flag; heave may be empty.
  Pashr p;
  p.time_utc_s = 3600.5;
  p.heading_deg = 1.0;
  p.roll_deg = -1e-4; // rounds to zero: written "+0.00"
  p.pitch_deg = 2.0;
  p.roll_sigma_deg = 0.1;
  p.pitch_sigma_deg = 0.1;
  p.heading_sigma_deg = 0.2;
  p.gnss_quality = 2;
  const std::string line = encode_nmea(p);
  EXPECT_EQ(line.substr(0, line.find('*') + 1),
            "$PASHR,010000.500,1.00,T,+0.00,+2.00,,0.100,0.100,0.200,2*");
  NmeaSentence s;
  ASSERT_EQ(parse_nmea(body_of(line), s), NmeaError::Ok) << line;
  const auto& d = std::get<Pashr>(s);
  EXPECT_FALSE(d.heave_m);
  EXPECT_FALSE(d.ins_status);
  EXPECT_EQ(d.gnss_quality, 2);
  EXPECT_EQ(encode_nmea(s), line);
}

TEST(Pashr, RoundTripWithinLastDigit) {
  core::RandomStream rng(24, 1);
  for (int k = 0; k < 500; ++k) {
    Pashr p;
    p.time_utc_s = rng.uniform(0, 86399.99);
    p.heading_deg = rng.uniform(0, 359.99);
    p.roll_deg = rng.uniform(-90, 90);
    p.pitch_deg = rng.uniform(-90, 90);
    p.heave_m = rng.uniform(-99, 99);
    p.roll_sigma_deg = rng.uniform(0, 9.999);
    p.pitch_sigma_deg = rng.uniform(0, 9.999);
    p.heading_sigma_deg = rng.uniform(0, 9.999);
    p.gnss_quality = static_cast<int>(rng.next_u64() % 3);
    p.ins_status = static_cast<int>(rng.next_u64() % 5);
    const std::string line = encode_nmea(p);
    NmeaSentence s;
    ASSERT_EQ(parse_nmea(body_of(line), s), NmeaError::Ok) << line;
    const auto& d = std::get<Pashr>(s);
    const double eps = 1e-9;
    EXPECT_LE(std::fabs(*d.time_utc_s - *p.time_utc_s), 0.0005 + eps) << line;
    EXPECT_LE(std::fabs(*d.heading_deg - *p.heading_deg), 0.005 + eps) << line;
    EXPECT_LE(std::fabs(*d.roll_deg - *p.roll_deg), 0.005 + eps) << line;
    EXPECT_LE(std::fabs(*d.pitch_deg - *p.pitch_deg), 0.005 + eps) << line;
    EXPECT_LE(std::fabs(*d.heave_m - *p.heave_m), 0.005 + eps) << line;
    EXPECT_LE(std::fabs(*d.roll_sigma_deg - *p.roll_sigma_deg), 0.0005 + eps) << line;
    EXPECT_LE(std::fabs(*d.heading_sigma_deg - *p.heading_sigma_deg), 0.0005 + eps) << line;
    EXPECT_EQ(d.gnss_quality, p.gnss_quality);
    EXPECT_EQ(d.ins_status, p.ins_status);
    EXPECT_EQ(encode_nmea(s), line); // the text is stable
  }
}

TEST(Pashr, Rejections) {
  auto with_cs = [](const std::string& body) {
    char b[4];
    std::snprintf(b, sizeof b, "*%02X", nmea_checksum(body));
    return "$" + body + b;
  };
  NmeaSentence s;
  // Heading flag other than T.
  EXPECT_EQ(
      parse_nmea(with_cs("PASHR,163029.000,158.09,M,-0.30,+0.31,+0.01,0.029,0.029,0.059,1,1"), s),
      NmeaError::Malformed);
  // Too few fields, too many fields, a field that is not a number.
  EXPECT_EQ(parse_nmea(with_cs("PASHR,163029.000,158.09,T,-0.30,+0.31"), s), NmeaError::Malformed);
  EXPECT_EQ(
      parse_nmea(with_cs("PASHR,163029.000,158.09,T,-0.30,+0.31,+0.01,0.029,0.029,0.059,1,1,7"), s),
      NmeaError::Malformed);
  EXPECT_EQ(
      parse_nmea(with_cs("PASHR,163029.000,158.09,T,-0.3x,+0.31,+0.01,0.029,0.029,0.059,1,1"), s),
      NmeaError::Malformed);
  // A wrong checksum on the worked example.
  std::string bad = kNovatelPashr;
  bad.back() = 'C';
  EXPECT_EQ(parse_nmea(bad, s), NmeaError::BadChecksum);
  // Other $PASH sentences (Ashtech) stay unknown.
  EXPECT_EQ(parse_nmea(with_cs("PASHS,POS,1"), s), NmeaError::Unknown);
}

// ---- gpsd logs, byte for byte ----

const std::string kGpsdDir = std::string(ASVNAV_TEST_DATA_DIR) + "/gpsd/";

std::vector<std::string> sentences_of(const std::string& file, const std::string& type) {
  std::ifstream in(kGpsdDir + file, std::ios::binary);
  EXPECT_TRUE(in) << file;
  std::vector<std::string> out;
  std::string l;
  while (std::getline(in, l)) {
    if (!l.empty() && l.back() == '\r')
      l.pop_back();
    if (l.size() > 7 && l[0] == '$' && l.compare(3, type.size() + 1, type + ",") == 0)
      out.push_back(l);
  }
  return out;
}

struct ExactCase {
  const char* file;
  const char* type;
  bool only_empty = false; ///< only the sentences with empty fields (",,")
};
void PrintTo(const ExactCase& c, std::ostream* os) {
  *os << c.file << ' ' << c.type << (c.only_empty ? " (empty fields)" : "");
}

class GpsdByteForByte : public ::testing::TestWithParam<ExactCase> {};

// Every sentence of the type re-encodes to exactly its own bytes (CR LF appended).
TEST_P(GpsdByteForByte, ReencodesExactly) {
  std::size_t n = 0;
  for (const auto& l : sentences_of(GetParam().file, GetParam().type)) {
    if (GetParam().only_empty && l.find(",,") == std::string::npos)
      continue;
    ++n;
    NmeaSentence s;
    ASSERT_EQ(parse_nmea(l, s), NmeaError::Ok) << l;
    EXPECT_EQ(encode_nmea(s), l + "\r\n");
  }
  EXPECT_GE(n, 5u);
}

INSTANTIATE_TEST_SUITE_P(Logs, GpsdByteForByte,
                         ::testing::Values(ExactCase{"nmea-rtk.log", "GGA", false},
                                           ExactCase{"hemi.log", "ZDA", false},
                                           ExactCase{"polarx2.log", "ZDA", false},
                                           ExactCase{"hemi.log", "HDT", true},
                                           ExactCase{"hemi.log", "VTG", true}),
                         // Names from the file and type (gtest's default prints the struct's
                         // bytes, pointers included, which change between builds).
                         [](const ::testing::TestParamInfo<ExactCase>& i) {
                           std::string n = std::string(i.param.file) + "_" + i.param.type +
                                           (i.param.only_empty ? "_empty_fields" : "");
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c)))
                               c = '_';
                           return n;
                         });

// ---- resolution for survey outputs ----

TEST(NmeaSurveyPrecision, PositionSigmasAndTime) {
  // One unit of the last digit must be below what a survey resolves: 1 mm of position,
  // 1 mm of GST sigma, 10 ms of time. 1e-8 minutes of latitude = 1852 m * 1e-8 = 18.5 um.
  constexpr double kMetresPerMinute = 1852.0;
  Gga g;
  g.talker = make_talker("GN");
  g.time_utc_s = 45296.789;
  g.lat_deg = 56.987654321098;
  g.lon_deg = -9.876543210987;
  g.quality = 4;
  NmeaSentence s;
  const std::string line = encode_nmea(g);
  ASSERT_EQ(parse_nmea(body_of(line), s), NmeaError::Ok);
  const auto& d = std::get<Gga>(s);
  EXPECT_LE(std::fabs(*d.lat_deg - *g.lat_deg) * 60.0 * kMetresPerMinute, 1e-3);
  EXPECT_LE(std::fabs(*d.lon_deg - *g.lon_deg) * 60.0 * kMetresPerMinute, 1e-3);
  EXPECT_LE(std::fabs(*d.time_utc_s - *g.time_utc_s), 0.005 + 1e-9);
  // At least 7 decimals of minutes are written.
  const auto minutes = line.substr(line.find(',', 7) + 1);
  EXPECT_GE(minutes.find(',') - minutes.find('.') - 1, 7u) << line;

  Gst q;
  q.talker = make_talker("GN");
  q.time_utc_s = 45296.78;
  q.sigma_lat_m = 0.0123;
  q.sigma_lon_m = 0.0094;
  q.sigma_alt_m = 0.0311;
  ASSERT_EQ(parse_nmea(body_of(encode_nmea(q)), s), NmeaError::Ok);
  const auto& dq = std::get<Gst>(s);
  EXPECT_LE(std::fabs(*dq.sigma_lat_m - 0.0123), 0.0005 + 1e-12);
  EXPECT_LE(std::fabs(*dq.sigma_lon_m - 0.0094), 0.0005 + 1e-12);
  EXPECT_LE(std::fabs(*dq.sigma_alt_m - 0.0311), 0.0005 + 1e-12);

  Zda z;
  z.talker = make_talker("GN");
  z.time_utc_s = 86399.994; // 23:59:59.99
  z.date = NmeaDate{2026, 12, 24};
  z.zone_hours = 0;
  z.zone_minutes = 0;
  EXPECT_EQ(encode_nmea(z).substr(0, 34), "$GNZDA,235959.99,24,12,2026,00,00*");
}

} // namespace
} // namespace asvnav::protocol
