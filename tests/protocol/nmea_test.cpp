#include "asvnav/protocol/nmea.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace asvnav::protocol {
namespace {

template <class T> T parse_as(std::string_view line) {
  NmeaSentence s;
  const NmeaError e = parse_nmea(line, s);
  EXPECT_EQ(e, NmeaError::Ok) << line << ": " << to_string(e);
  EXPECT_TRUE(std::holds_alternative<T>(s)) << line;
  return std::holds_alternative<T>(s) ? std::get<T>(s) : T{};
}

// Examples from ../shared/testdata/README.md (checksums verified there).
TEST(NmeaReadmeExamples, PtnlAvrWithTilt) {
  const auto a =
      parse_as<PtnlAvr>("$PTNL,AVR,212405.20,+52.1531,Yaw,-0.0806,Tilt,,,12.575,3,1.4,16*39");
  EXPECT_DOUBLE_EQ(*a.time_utc_s, 21 * 3600 + 24 * 60 + 5.20);
  EXPECT_DOUBLE_EQ(*a.yaw_deg, 52.1531);
  EXPECT_DOUBLE_EQ(*a.tilt_deg, -0.0806);
  EXPECT_FALSE(a.roll_deg);
  EXPECT_DOUBLE_EQ(*a.range_m, 12.575);
  EXPECT_EQ(*a.quality, 3);
  EXPECT_EQ(fix_quality_from_trimble_avr(*a.quality), FixQuality::kRtkFixed);
  EXPECT_DOUBLE_EQ(*a.pdop, 1.4);
  EXPECT_EQ(*a.satellites, 16);
}

TEST(NmeaReadmeExamples, PtnlAvrWithRoll) {
  const auto a =
      parse_as<PtnlAvr>("$PTNL,AVR,212604.30,+52.1800,Yaw,,,-0.0807,Roll,12.579,3,1.4,16*21");
  EXPECT_DOUBLE_EQ(*a.yaw_deg, 52.18);
  EXPECT_FALSE(a.tilt_deg);
  EXPECT_DOUBLE_EQ(*a.roll_deg, -0.0807);
  EXPECT_DOUBLE_EQ(*a.range_m, 12.579);
}

TEST(NmeaReadmeExamples, PtnlVhd) {
  const auto v = parse_as<PtnlVhd>(
      "$PTNL,VHD,030556.00,093098,187.718,-22.138,-76.929,-5.015,0.033,0.006,3,07,2.4,M*22");
  EXPECT_DOUBLE_EQ(*v.time_utc_s, 3 * 3600 + 5 * 60 + 56.0);
  EXPECT_EQ(*v.date, (NmeaDate{1998, 9, 30}));
  EXPECT_DOUBLE_EQ(*v.azimuth_deg, 187.718);
  EXPECT_DOUBLE_EQ(*v.azimuth_rate_deg_per_s, -22.138);
  EXPECT_DOUBLE_EQ(*v.vertical_angle_deg, -76.929);
  EXPECT_DOUBLE_EQ(*v.vertical_rate_deg_per_s, -5.015);
  EXPECT_DOUBLE_EQ(*v.range_m, 0.033);
  EXPECT_DOUBLE_EQ(*v.range_rate_m_per_s, 0.006);
  EXPECT_EQ(*v.quality, 3);
  EXPECT_EQ(*v.satellites, 7);
  EXPECT_DOUBLE_EQ(*v.pdop, 2.4);
}

TEST(NmeaReadmeExamples, PtnlGgk) {
  const auto g = parse_as<PtnlGgk>(
      "$PTNL,GGK,102939.00,051910,5000.97323841,N,00827.62010742,E,5,09,1.9,EHT150.790,M*73");
  EXPECT_DOUBLE_EQ(*g.time_utc_s, 10 * 3600 + 29 * 60 + 39.0);
  EXPECT_EQ(*g.date, (NmeaDate{2010, 5, 19}));
  EXPECT_NEAR(*g.lat_deg, 50.0 + 0.97323841 / 60.0, 1e-12);
  EXPECT_NEAR(*g.lon_deg, 8.0 + 27.62010742 / 60.0, 1e-12);
  EXPECT_EQ(*g.quality, 5);
  EXPECT_EQ(*g.satellites, 9);
  EXPECT_DOUBLE_EQ(*g.dop, 1.9);
  EXPECT_DOUBLE_EQ(*g.height_ellipsoid_m, 150.790);
}

TEST(NmeaReadmeExamples, Gst) {
  const auto g = parse_as<Gst>("$GPGST,172814.0,0.006,0.023,0.020,273.6,0.023,0.020,0.031*6A");
  EXPECT_EQ(g.talker, make_talker("GP"));
  EXPECT_DOUBLE_EQ(*g.time_utc_s, 17 * 3600 + 28 * 60 + 14.0);
  EXPECT_DOUBLE_EQ(*g.rms_m, 0.006);
  EXPECT_DOUBLE_EQ(*g.sigma_major_m, 0.023);
  EXPECT_DOUBLE_EQ(*g.sigma_minor_m, 0.020);
  EXPECT_DOUBLE_EQ(*g.orientation_deg, 273.6);
  EXPECT_DOUBLE_EQ(*g.sigma_lat_m, 0.023);
  EXPECT_DOUBLE_EQ(*g.sigma_lon_m, 0.020);
  EXPECT_DOUBLE_EQ(*g.sigma_alt_m, 0.031);
}

TEST(NmeaReadmeExamples, BadChecksumRejected) {
  NmeaSentence s;
  EXPECT_EQ(parse_nmea("$GPHDT,123.456,T*00", s), NmeaError::BadChecksum);
  const auto h = parse_as<Hdt>("$GPHDT,123.456,T*32");
  EXPECT_DOUBLE_EQ(*h.heading_deg, 123.456);
}

TEST(NmeaParse, OverlongCoordinateDigitsAreMalformed) {
  // fuzz_nmea found a latitude whose degree digits overflowed an int (UBSan: signed integer
  // overflow). Degrees have at most three digits; longer fields are rejected, not parsed.
  for (const std::string lat : {"9022222222222.5", "1234512.000", "00000000000004807.038"}) {
    const std::string body = "GPGGA,123519," + lat + ",N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,";
    char buf[8];
    std::snprintf(buf, sizeof buf, "*%02X", nmea_checksum(body));
    NmeaSentence s;
    EXPECT_NE(parse_nmea("$" + body + buf, s), NmeaError::Ok) << lat;
  }
  const auto g = parse_as<Gga>([] {
    const std::string body = "GPGGA,123519,4807.038,N,11131.000,W,1,08,0.9,545.4,M,46.9,M,,";
    char buf[8];
    std::snprintf(buf, sizeof buf, "*%02X", nmea_checksum(body));
    return "$" + body + buf;
  }());
  EXPECT_NEAR(*g.lon_deg, -(111.0 + 31.0 / 60.0), 1e-12); // three degree digits still parse
}

TEST(NmeaParse, PtnlrbaIsNotPtnl) {
  const std::string body = "PTNLRBA,1,2,3";
  char buf[8];
  std::snprintf(buf, sizeof buf, "*%02X", nmea_checksum(body));
  NmeaSentence s;
  EXPECT_EQ(parse_nmea("$" + body + buf, s), NmeaError::Unknown);
}

} // namespace
} // namespace asvnav::protocol

namespace asvnav::protocol {
namespace {

// GGA and Trimble use different codes for the same fix (testdata README); codes that carry no
// measured fix (invalid, dead reckoning, manual, simulation, unknown) are none.
TEST(NmeaQuality, EachSentenceHasItsOwnCodes) {
  EXPECT_EQ(fix_quality_from_gga(4), FixQuality::kRtkFixed);
  EXPECT_EQ(fix_quality_from_gga(5), FixQuality::kRtkFloat);
  EXPECT_EQ(fix_quality_from_gga(2), FixQuality::kDgps);
  EXPECT_EQ(fix_quality_from_gga(3), FixQuality::kDgps);
  EXPECT_EQ(fix_quality_from_gga(1), FixQuality::kAutonomous);
  for (int code : {0, 6, 7, 8, 9, -1})
    EXPECT_EQ(fix_quality_from_gga(code), FixQuality::kNone) << code;
  EXPECT_EQ(fix_quality_from_trimble_avr(3), FixQuality::kRtkFixed);
  EXPECT_EQ(fix_quality_from_trimble_avr(2), FixQuality::kRtkFloat);
  EXPECT_EQ(fix_quality_from_trimble_avr(4), FixQuality::kDgps);
  EXPECT_EQ(fix_quality_from_trimble_avr(1), FixQuality::kAutonomous);
  EXPECT_EQ(fix_quality_from_trimble_avr(0), FixQuality::kNone);
  EXPECT_EQ(fix_quality_from_trimble_avr(5), FixQuality::kNone);
  EXPECT_EQ(fix_quality_from_trimble_ggk(3), FixQuality::kRtkFixed);
  EXPECT_EQ(fix_quality_from_trimble_ggk(7), FixQuality::kRtkFixed);
  EXPECT_EQ(fix_quality_from_trimble_ggk(2), FixQuality::kRtkFloat);
  EXPECT_EQ(fix_quality_from_trimble_ggk(6), FixQuality::kRtkFloat);
  EXPECT_EQ(fix_quality_from_trimble_ggk(4), FixQuality::kDgps);
  EXPECT_EQ(fix_quality_from_trimble_ggk(5), FixQuality::kDgps);
  EXPECT_EQ(fix_quality_from_trimble_ggk(0), FixQuality::kNone);
  EXPECT_EQ(fix_quality_from_trimble_ggk(42), FixQuality::kNone);
}

// The encoders' codes decode to the quality they were written for.
TEST(NmeaQuality, EncoderCodesRoundTrip) {
  for (std::size_t i = 0; i < kFixQualityCount; ++i) {
    const auto q = static_cast<FixQuality>(i);
    EXPECT_EQ(fix_quality_from_gga(gga_quality_code(q)), q) << fix_quality_name(q);
    EXPECT_EQ(fix_quality_from_trimble_avr(trimble_avr_quality_code(q)), q) << fix_quality_name(q);
  }
  EXPECT_EQ(gga_quality_code(FixQuality::kRtkFixed), 4);
  EXPECT_EQ(trimble_avr_quality_code(FixQuality::kRtkFixed), 3);
}

} // namespace
} // namespace asvnav::protocol
