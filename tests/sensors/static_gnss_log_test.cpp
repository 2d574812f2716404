// The per-sentence GNSS log of `asvnav gnss-static`: every position and heading sentence kept
// as sent, UTC made continuous across midnight, incomplete sentences counted.
#include "asvnav/sensors/static_gnss_log.h"

#include <gtest/gtest.h>

#include <string>

#include "asvnav/protocol/nmea.h"

namespace asvnav::sensors {
namespace {

std::string gga(std::optional<double> tod, int quality, bool with_sep = true) {
  protocol::Gga g;
  g.talker = protocol::make_talker("GP");
  g.time_utc_s = tod;
  g.lat_deg = 57.0;
  g.lon_deg = 10.0;
  g.quality = quality;
  g.alt_msl_m = 3.0;
  if (with_sep)
    g.geoid_sep_m = 40.0;
  return protocol::encode_nmea(g);
}

std::string hdt(double deg) {
  protocol::Hdt h;
  h.talker = protocol::make_talker("GP");
  h.heading_deg = deg;
  return protocol::encode_nmea(h);
}

const StaticGnssLog& read(StaticGnssLogReader& r, const std::string& text) {
  // Two chunks, split inside a line.
  const auto* b = reinterpret_cast<const std::uint8_t*>(text.data());
  const std::size_t half = text.size() / 2;
  r.feed({b, half}, 0);
  r.feed({b + half, text.size() - half}, 0);
  return r.finish();
}

TEST(UtcDayUnwrap, ContinuousAcrossMidnightOnly) {
  UtcDayUnwrap u;
  EXPECT_DOUBLE_EQ(u(86399.8), 86399.8);
  EXPECT_DOUBLE_EQ(u(0.0), 86400.0); // next day
  EXPECT_DOUBLE_EQ(u(0.2), 86400.2);
  EXPECT_DOUBLE_EQ(u(0.1), 86400.1); // a step back of less than 12 h stays on the day
  EXPECT_DOUBLE_EQ(u(43200.2), 129600.2);
  EXPECT_DOUBLE_EQ(u(0.1), 172800.1); // 12 h 0.1 s back: the next midnight
}

TEST(StaticGnssLog, EverySentenceKeptWithItsTimeAndQuality) {
  StaticGnssLogReader r;
  const std::string text = gga(86399.8, 4) + hdt(359.9) + gga(0.0, 0) + hdt(0.1) +
                           gga(0.2, 5, false) + gga(std::nullopt, 1) + "$GPGGA,bad*00\r\n";
  const StaticGnssLog& log = read(r, text);
  ASSERT_EQ(log.gga.size(), 4u);
  EXPECT_DOUBLE_EQ(*log.gga[0].t_s, 86399.8);
  EXPECT_EQ(log.gga[0].q, FixQuality::kRtkFixed);
  EXPECT_DOUBLE_EQ(log.gga[0].p.h_m, 43.0); // MSL altitude + geoid separation
  EXPECT_DOUBLE_EQ(*log.gga[1].t_s, 86400.0);
  EXPECT_EQ(log.gga[1].q, FixQuality::kNone); // quality 0 is kept, as none
  EXPECT_EQ(log.gga[2].q, FixQuality::kRtkFloat);
  EXPECT_DOUBLE_EQ(log.gga[2].p.h_m, 3.0); // no separation: MSL
  EXPECT_FALSE(log.gga[3].t_s);            // untimed
  EXPECT_EQ(log.gga_no_geoid_sep, 1u);
  // HDT carries the time of the last timed sentence before it.
  ASSERT_EQ(log.hdt.size(), 2u);
  EXPECT_DOUBLE_EQ(*log.hdt[0].t_s, 86399.8);
  EXPECT_DOUBLE_EQ(log.hdt[0].deg, 359.9);
  EXPECT_DOUBLE_EQ(*log.hdt[1].t_s, 86400.0);
  EXPECT_EQ(log.nmea.bad_checksum, 1u);
  EXPECT_EQ(log.nmea.accepted, 6u);
}

TEST(StaticGnssLog, IncompleteAndInvalidSentencesCounted) {
  protocol::Gga no_lat;
  no_lat.talker = protocol::make_talker("GP");
  no_lat.time_utc_s = 10.0;
  no_lat.quality = 1;
  protocol::PtnlGgk ggk;
  ggk.time_utc_s = 11.0;
  ggk.lat_deg = 57.0;
  ggk.lon_deg = 10.0;
  ggk.quality = 3;
  ggk.height_ellipsoid_m = 45.0;
  protocol::PtnlGgk ggk_no_h = ggk;
  ggk_no_h.height_ellipsoid_m.reset();
  protocol::PtnlAvr avr;
  avr.time_utc_s = 11.0;
  avr.yaw_deg = -10.0;
  avr.quality = 3;
  protocol::PtnlAvr avr_invalid = avr;
  avr_invalid.quality = 0;
  StaticGnssLogReader r;
  const StaticGnssLog& log =
      read(r, protocol::encode_nmea(no_lat) + protocol::encode_nmea(ggk) +
                  protocol::encode_nmea(ggk_no_h) + protocol::encode_nmea(avr) +
                  protocol::encode_nmea(avr_invalid));
  EXPECT_EQ(log.gga_incomplete, 1u);
  EXPECT_TRUE(log.gga.empty());
  ASSERT_EQ(log.ggk.size(), 1u);
  EXPECT_EQ(log.ggk[0].q, FixQuality::kRtkFixed);
  EXPECT_DOUBLE_EQ(log.ggk[0].p.h_m, 45.0); // ellipsoidal
  EXPECT_EQ(log.ggk_incomplete, 1u);
  ASSERT_EQ(log.avr.size(), 1u);
  EXPECT_DOUBLE_EQ(log.avr[0].deg, -10.0); // as sent
  EXPECT_DOUBLE_EQ(*log.avr[0].t_s, 11.0);
  EXPECT_EQ(log.avr_invalid, 1u);
}

} // namespace
} // namespace asvnav::sensors
