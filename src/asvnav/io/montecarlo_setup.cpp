#include "asvnav/io/montecarlo_setup.h"

#include "asvnav/core/error.h"
#include "asvnav/io/montecarlo_config.h"
#include "asvnav/io/scenario_config.h"
#include "asvnav/io/sensor_config.h"
#include "asvnav/io/vessel_config.h"
#include "asvnav/io/yaml_reader.h"
#include "asvnav/nav/pipeline.h"

namespace asvnav::io {

MonteCarloStudy load_montecarlo_study(const MonteCarloInputs& in) {
  MonteCarloStudy r;
  eval::MonteCarloSetup& s = r.setup;
  // The INS decides the verdict unless the configuration says otherwise: it is the estimator
  // that measures better (docs/filter.md, "Which estimator").
  s.study.verdict_estimator = "ins";
  s.vessel =
      in.vessel_file.empty() ? vessel::falcon360t_defaults() : load_vessel_file(in.vessel_file);
  s.scenario = load_scenario_file(in.scenario_file);
  const Stim300Config stim =
      in.stim300_file.empty() ? default_stim300_config() : load_stim300_config(in.stim300_file);
  const GnssConfig gnss =
      in.gnss_file.empty() ? default_gnss_config() : load_gnss_config(in.gnss_file);
  s.sensors.stim300 = stim.emulator;
  s.sensors.gnss = gnss.emulator;
  s.stim300_driver = stim.driver;
  s.gnss_driver = gnss.driver;
  if (!in.config_file.empty()) {
    YamlMap m = YamlMap::load_file(in.config_file);
    read_study_options(m, s.study);
    if (auto t = m.get_map_optional("truth_perturbation")) // replaces the scenario's
      s.scenario.truth_perturbation = read_truth_perturbation(*t);
    m.finish();
  }
  if (!in.estimators.empty()) {
    try {
      s.study.estimators = eval::montecarlo_estimator_selection(
          in.estimators, s.study.verdict_estimator, in.estimators_option);
    } catch (const ConfigError& e) {
      throw UsageError(e.what());
    }
  }
  r.filter = filter_defaults_from_sensors(stim, gnss);
  if (!in.filter_file.empty())
    r.filter = load_filter_config(in.filter_file, r.filter);
  s.ekf = r.filter.ekf;
  s.complementary = r.filter.complementary;
  s.ins = r.filter.ins;
  s.seed = in.seed ? *in.seed : s.scenario.seed;
  nav::check_lever_arm_owners(eval::montecarlo_pipeline_options(s, {})); // before any run
  return r;
}

} // namespace asvnav::io
