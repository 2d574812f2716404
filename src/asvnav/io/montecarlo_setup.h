#pragma once
// The Monte Carlo study of `asvnav montecarlo` from its files (docs/evaluation.md): the vessel,
// scenario, sensor, evaluation and filter files into an eval::MonteCarloSetup, as the program
// and the Python module's montecarlo() both build it.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "asvnav/eval/mc_run.h"
#include "asvnav/io/filter_config.h"

namespace asvnav::io {

/// The study's inputs. An empty file name means the built-in defaults (the Falcon 360T, the
/// STIM300 and MB-Two sensor files, eval::StudyOptions, the sensors' filter options).
struct MonteCarloInputs {
  std::string scenario_file; ///< required
  std::string vessel_file;
  std::string stim300_file;
  std::string gnss_file;
  std::string config_file; ///< evaluation sections and truth_perturbation (io/montecarlo_config)
  std::string filter_file; ///< over the options derived from the sensor files
  std::optional<std::uint64_t> seed; ///< default: the scenario's
  /// A selection of eval::montecarlo_estimator_names() over the configuration's (empty: keep
  /// it); a bad one is a UsageError naming `estimators_option`.
  std::vector<std::string> estimators;
  std::string estimators_option = "--estimators";
};

struct MonteCarloStudy {
  eval::MonteCarloSetup setup;
  FilterConfig filter; ///< the estimator options in setup, for config.used.yaml
};

/// Loads the inputs; the INS decides the verdict unless the configuration says otherwise. Throws
/// FileError, ConfigError (files), UsageError (estimators) and the lever-arm owner check's
/// ConfigError (nav::check_lever_arm_owners) before any run.
MonteCarloStudy load_montecarlo_study(const MonteCarloInputs& in);

} // namespace asvnav::io
