#pragma once
// One decoded NMEA sentence as JSON, with the keys of `asvnav decode nmea --json` (docs/cli.md):
// "sentence", "talker", the sentence's fields in SI-suffixed names (null when empty),
// "time_utc" ("hh:mm:ss.sss", or "YYYY-MM-DDThh:mm:ss.sssZ" when the sentence carries a date)
// with "time_utc_s", and "quality" with its "fix" name. The program and the Python module's
// decoders (bindings/) both write it.
#include "asvnav/io/output.h"
#include "asvnav/protocol/nmea.h"

namespace asvnav::io {

Json nmea_json(const protocol::NmeaSentence& s);

} // namespace asvnav::io
