#pragma once
// The onboard system's configuration file (docs/live.md, config/live/*.yaml): the live file and
// the vessel, sensor and filter files it names -> LiveOptions. Read by `asvnav run` and by the
// ROS node (ros/, docs/ros.md), so both run the same system from the same files.
#include <string>
#include <vector>

#include "asvnav/device/live_system.h"
#include "asvnav/device/stim300_init.h"
#include "asvnav/io/sensor_config.h"

namespace asvnav::device {

/// What the command line (or the ROS node's parameters) add to or change in the live file.
struct LiveOverrides {
  std::vector<std::string> devices; ///< NAME=URI, replacing the file's device of that name
  std::vector<std::string> outputs; ///< FORMAT=URI[@RATE_HZ], added to the file's
  std::string record_dir;           ///< non-empty: replaces the file's record_dir
  std::string estimator;            ///< non-empty: replaces the file's estimator
  bool stim300_init = false;        ///< true: initialise even if the file says false
  /// true: the estimators' files only, no device is checked and LiveOptions::devices stays
  /// empty (asvnav_ros's fusion-only mode, which opens none).
  bool without_devices = false;
};

/// The live file and everything it names, loaded and checked.
struct LiveConfig {
  LiveOptions live;          ///< ready for LiveSystem
  io::Stim300Config stim300; ///< the STIM300 file (or the built-in values)
  io::GnssConfig gnss;       ///< the GNSS file (or the built-in values)
  bool stim300_init = false; ///< check and set the STIM300 in service mode before reading it
};

/// Loads a live file (keys in docs/live.md; paths relative to the file's folder), applies the
/// overrides and checks the result. Throws ConfigError (a bad key, value, device or output,
/// naming the file or the option) or FileError (a file that cannot be read).
/// `software_version` goes into the recording's manifest.
LiveConfig load_live_config(const std::string& file, const LiveOverrides& overrides,
                            const std::string& software_version);

/// "FORMAT=URI[@RATE]" -> output (rate default 10 Hz); `where` names the source in errors.
LiveOutput parse_live_output(const std::string& spec, const std::string& where);

/// The STIM300 settings of the sensor file, for initialise_stim300 (ConfigError when the
/// sensor file's sample rate is not one the STIM300 has).
Stim300Wanted stim300_wanted(const io::Stim300Config& c);

/// When `c.stim300_init` is set: checks and sets the STIM300's configuration in service mode
/// (initialise_stim300) and returns describe() of its report; else returns "". Throws
/// ConfigError when there is no stim300 device.
std::string initialise_configured_stim300(const LiveConfig& c);

} // namespace asvnav::device
