#pragma once
// Loader for the estimator configuration (config/filter/default.yaml): the options of the EKF,
// the complementary filter and the INS. Strict like every loader (unknown keys, wrong types, NaN
// and out-of-range values rejected with FILE:LINE: key). All keys are SI unless their name carries
// a unit (`_deg`, `_deg_per_h`, `_mg`), converted once here.
#include <string>

#include "asvnav/filter/options.h"
#include "asvnav/io/sensor_config.h"
#include "asvnav/io/yaml_reader.h"

namespace asvnav::io {

struct FilterConfig {
  filter::EkfOptions ekf;
  filter::ComplementaryOptions complementary;
  filter::InsOptions ins; ///< the INS's own keys (section `ins`); the rest it shares with `ekf`
};

/// The estimator options that follow from the sensor files, so the filter's noise model is
/// the sensors' (docs/filter.md, "Noise from the sensor files"): IMU white noise at the filter
/// rate from ARW and VRW; the inclinometer's colored noise (thesis eq. 5.14-5.18) from its
/// VRW, low-pass time constant and the 200 Hz block averaging; bias random walks and
/// initial bias sigmas; GNSS sigmas per fix type, heading and velocity; the lever arms of the
/// antenna and the IMU. Process noise keeps the EkfOptions defaults.
FilterConfig filter_defaults_from_sensors(const Stim300Config& stim300, const GnssConfig& gnss);

/// Throws FileError (absent) or ConfigError. Keys absent from the file keep `base`.
FilterConfig load_filter_config(const std::string& path, const FilterConfig& base = {});
/// Reads the mapping (all keys optional; absent keys keep the values of `base`).
FilterConfig filter_config_from_yaml(YamlMap& m, const FilterConfig& base = {});
/// YAML text that filter_config_from_yaml reads back to the same options (config.used.yaml).
std::string filter_config_to_yaml(const FilterConfig& c);

} // namespace asvnav::io
