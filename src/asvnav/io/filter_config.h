#pragma once
// Loader for the estimator configuration (config/filter/default.yaml): the EKF's and the
// complementary filter's options. Strict like every loader (unknown keys, wrong types, NaN and
// out-of-range values rejected with FILE:LINE: key). All keys are SI unless their name carries
// a unit (`_deg`, `_deg_per_h`, `_mg`), converted once here.
#include <string>

#include "asvnav/filter/options.h"
#include "asvnav/io/yaml_reader.h"

namespace asvnav::io {

struct FilterConfig {
  filter::EkfOptions ekf;
  filter::ComplementaryOptions complementary;
  /// Whether the file set ekf.geometry.gnss_lever_arm_b_m / imu_lever_arm_b_m; if not, the
  /// commands take the installation geometry from the sensor files.
  bool gnss_lever_arm_given = false;
  bool imu_lever_arm_given = false;
};

/// Throws FileError (absent) or ConfigError.
FilterConfig load_filter_config(const std::string& path);
/// Reads the mapping (all keys optional; absent keys keep the in-class defaults).
FilterConfig filter_config_from_yaml(YamlMap& m);
/// YAML text that filter_config_from_yaml reads back to the same options (config.used.yaml).
std::string filter_config_to_yaml(const FilterConfig& c);

} // namespace asvnav::io
