#pragma once
// A simulated recording (`asvnav simulate --raw`, the Python module's simulate): the sensor
// emulator's options from the sensor files and the scenario, and the recording's manifest with
// what `asvnav filter` needs to compare with the truth (docs/sensors.md).
#include <string>

#include "asvnav/io/recording.h"
#include "asvnav/io/sensor_config.h"
#include "asvnav/sim/scenario.h"
#include "asvnav/sim/sensor_emulator.h"

namespace asvnav::io {

/// The emulator's options: the sensor files' emulator sections (encoders at unit helm gain),
/// then the scenario's GNSS outages and conditions (sim::scenario_emulator_options). Throws
/// ConfigError when the scenario's truth rate is not a multiple of the IMU's sample rate.
sim::SensorEmulatorOptions simulation_emulator_options(const Stim300Config& stim300,
                                                       const GnssConfig& gnss,
                                                       const sim::Scenario& sc);

/// What the manifest records of the simulation (file names as given; empty: built-in).
struct SimulationSources {
  std::string scenario_file;
  std::string stim300_file;
  std::string gnss_file;
  std::string truth_file; ///< relative to the recording folder
  double truth_rate_hz = 200.0;
  std::string software_version; ///< the program's
};

/// The manifest: the three devices in sim::RawDevice order (stim300.bin, gnss.nmea,
/// encoders.txt), src's software version, the start time, and the "simulation" entry (scenario,
/// seed, truth file and rate, sensor files, the origin of {n}).
RecordingManifest simulation_manifest(const sim::Scenario& sc, const sim::SensorEmulatorOptions& eo,
                                      const SimulationSources& src);

} // namespace asvnav::io
