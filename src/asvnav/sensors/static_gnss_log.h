#pragma once
// Every position and heading sentence of a GNSS log as sent, one sample per sentence, for the
// static-noise analysis of thesis app. F (`asvnav gnss-static`, docs/analysis.md). GnssDriver
// merges the sentences of an epoch into one GnssSample for the estimators; a noise analysis
// instead counts every fix and heading the receiver sent, also those of epochs the driver
// cannot complete (a GGA lost to a bad checksum, a log without UTC times).
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "asvnav/core/fix_quality.h"
#include "asvnav/core/time.h"
#include "asvnav/geo/local_ned.h"
#include "asvnav/protocol/nmea.h"

namespace asvnav::sensors {

/// UTC time of day -> continuous seconds: a time of day more than 12 h before the previous
/// one is taken as the next day (the log crossed midnight).
class UtcDayUnwrap {
public:
  double operator()(double time_of_day_s);

private:
  std::optional<double> last_;
  double day_offset_s_ = 0.0;
};

/// One position sentence (GGA or PTNL,GGK) with a position and a quality code.
struct StaticFix {
  std::optional<double> t_s; ///< continuous UTC [s] (UtcDayUnwrap); absent without a time
  geo::GeodeticPoint p;      ///< GGA: MSL altitude + geoid separation (if sent); GGK: ellipsoidal
  FixQuality q = FixQuality::kNone;
};

/// One heading sentence (HDT or PTNL,AVR).
struct StaticHeading {
  std::optional<double> t_s; ///< of the sentence, or for HDT of the last timed sentence before it
  double deg = 0.0;          ///< as sent
};

struct StaticGnssLog {
  std::vector<StaticFix> gga, ggk;
  std::vector<StaticHeading> hdt, avr;
  std::uint64_t avr_invalid = 0;      ///< PTNL,AVR with a yaw but quality 0 (invalid)
  std::uint64_t gga_incomplete = 0;   ///< GGA without latitude, longitude, altitude or quality
  std::uint64_t ggk_incomplete = 0;   ///< PTNL,GGK without latitude, longitude, height or quality
  std::uint64_t gga_no_geoid_sep = 0; ///< complete GGA without the geoid separation
  protocol::NmeaStats nmea;           ///< the decoder's line counters
};

/// Collects a StaticGnssLog from NMEA bytes fed in chunks.
class StaticGnssLogReader {
public:
  void feed(std::span<const std::uint8_t> chunk, TimeNs t_ns);
  /// End of the stream (parses an unterminated last line); returns the log.
  const StaticGnssLog& finish();

private:
  void on_record(const protocol::NmeaRecord& r);
  std::optional<double> on_time(const std::optional<double>& tod);

  protocol::NmeaDecoder decoder_;
  UtcDayUnwrap unwrap_;
  std::optional<double> t_last_; // time of the last timed sentence (for HDT)
  StaticGnssLog log_;
};

} // namespace asvnav::sensors
