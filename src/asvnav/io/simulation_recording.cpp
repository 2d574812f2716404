#include "asvnav/io/simulation_recording.h"

#include <cmath>
#include <cstdint>

#include "asvnav/core/error.h"
#include "asvnav/sim/emulator_options.h"

namespace asvnav::io {

sim::SensorEmulatorOptions simulation_emulator_options(const Stim300Config& stim300,
                                                       const GnssConfig& gnss,
                                                       const sim::Scenario& sc) {
  const double imu_rate = stim300.emulator.model.sample_rate_hz;
  const double ratio = sc.rate_hz / imu_rate;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 || ratio < 1.0)
    throw ConfigError("simulate --raw: the truth rate (" + std::to_string(sc.rate_hz) +
                      " Hz) must be a multiple of the IMU rate (" + std::to_string(imu_rate) +
                      " Hz)");
  sim::SensorEmulatorOptions base;
  base.stim300 = stim300.emulator;
  base.gnss = gnss.emulator;
  base.encoders.helm_gain = 1.0;
  return sim::scenario_emulator_options(base, sc);
}

RecordingManifest simulation_manifest(const sim::Scenario& sc, const sim::SensorEmulatorOptions& eo,
                                      const SimulationSources& src) {
  RecordingManifest m;
  m.software_version = src.software_version;
  m.start_time_utc = sim::format_utc_iso8601(eo.gnss.start_utc_unix_ns);
  m.start_host_ns = 0;
  const std::string dg = stim300_protocol(static_cast<std::uint8_t>(eo.stim300.protocol.datagram));
  m.devices = {{"stim300", "stim300.bin", dg, eo.stim300.baud_rate},
               {"gnss", "gnss.nmea", "nmea0183", eo.gnss.baud_rate},
               {"encoders", "encoders.txt", "asvnav-enc", eo.encoders.baud_rate}};
  m.simulation = {{"scenario", sc.name},
                  {"scenario_file", src.scenario_file},
                  {"seed", sc.seed},
                  {"truth_file", src.truth_file},
                  {"truth_rate_hz", src.truth_rate_hz},
                  {"stim300_file", src.stim300_file},
                  {"gnss_file", src.gnss_file},
                  {"origin_lat_deg", eo.gnss.origin_lat_deg},
                  {"origin_lon_deg", eo.gnss.origin_lon_deg},
                  {"origin_h_ellipsoid_m", eo.gnss.origin_alt_msl_m + eo.gnss.geoid_separation_m},
                  {"geoid_separation_m", eo.gnss.geoid_separation_m},
                  {"host_time_is_simulation_time", true}};
  return m;
}

} // namespace asvnav::io
