#pragma once
// The decaying quantity of a decay test, decoded from a recording (raw bytes -> the sensors'
// drivers) for `asvnav sysid --recording DIR`. Channel per axis (docs/cli.md, "asvnav sysid"):
//   yaw    gyro z rate [rad/s]           (STIM300, 200 Hz driver output)
//   roll   inclinometer roll [rad]       (STIM300 inclinometer, driver-compensated, 200 Hz)
//   pitch  inclinometer pitch [rad]
//   heave  accelerometer z [m/s^2]       (specific force: a damped oscillation about -g with
//                                         the heave's decay rate and frequency)
//   surge  GNSS body-x velocity [m/s]    (RMC/VTG velocity over ground rotated by the GNSS
//   sway   GNSS body-y velocity [m/s]     heading, HDT or PTNL,AVR)
#include <string>
#include <vector>

#include "asvnav/io/output.h"

namespace asvnav::app {

struct DecaySeries {
  std::vector<double> t_s; ///< host time since the recording's start [s]
  std::vector<double> y;
  std::string channel; ///< e.g. "incl_roll_rad"
  io::Json report;     ///< device, driver statistics
};

/// Throws FileError for an absent or corrupt recording, a missing device, a STIM300 datagram
/// without the channel the axis needs, or a recording without a usable sample; UsageError for
/// an unknown axis. `stim300_yaml` / `gnss_yaml`: sensor files for the drivers (empty: the
/// built-in defaults of config/sensors).
DecaySeries decay_series_from_recording(const std::string& dir, const std::string& axis,
                                        const std::string& stim300_yaml,
                                        const std::string& gnss_yaml);

} // namespace asvnav::app
