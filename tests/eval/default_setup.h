#pragma once
// The Monte Carlo setup `asvnav montecarlo` builds from a scenario file and the built-in sensor
// files (sensor models, drivers, and the filter options derived from the sensors), for tests.
#include <string>

#include <gtest/gtest.h>

#include "asvnav/eval/mc_run.h"
#include "asvnav/eval/study.h"
#include "asvnav/io/filter_config.h"
#include "asvnav/io/scenario_config.h"
#include "asvnav/io/sensor_config.h"

namespace asvnav::testing {

inline eval::MonteCarloSetup default_setup(const std::string& scenario_path) {
  eval::MonteCarloSetup s;
  s.scenario = io::load_scenario_file(scenario_path);
  const auto stim = io::default_stim300_config();
  const auto gnss = io::default_gnss_config();
  s.sensors.stim300 = stim.emulator;
  s.sensors.gnss = gnss.emulator;
  s.stim300_driver = stim.driver;
  s.gnss_driver = gnss.driver;
  const io::FilterConfig fc = io::filter_defaults_from_sensors(stim, gnss); // as the CLI does
  s.ekf = fc.ekf;
  s.complementary = fc.complementary;
  s.ins = fc.ins;
  s.seed = s.scenario.seed;
  s.study.estimators = eval::montecarlo_default_estimators(); // as `asvnav montecarlo` does
  return s;
}

/// The study of runs 0..runs-1 of S, in order, on this thread.
inline eval::StudyResult run_study_here(const eval::MonteCarloSetup& S, std::size_t runs) {
  eval::StudyAccumulator acc(S.study, eval::montecarlo_epochs(S), runs);
  for (std::size_t i = 0; i < runs; ++i)
    acc.add(i, eval::montecarlo_run(S, i, false));
  return acc.finish();
}

/// The result of the full estimator `name` in R, or nullptr.
inline const eval::EstimatorResult* estimator_result(const eval::StudyResult& R,
                                                     const std::string& name) {
  for (const eval::EstimatorResult& e : R.estimators)
    if (e.name == name)
      return &e;
  return nullptr;
}

/// The fraction of epochs inside its 95 % bounds of NEES block `block` ("position", "attitude",
/// "velocity") of estimator `name` in R; a test failure and 0 when there is none.
inline double nees_fraction_inside(const eval::StudyResult& R, const std::string& name,
                                   const std::string& block) {
  if (const eval::EstimatorResult* e = estimator_result(R, name))
    for (const eval::ConsistencyResult& c : e->nees)
      if (c.name == block)
        return c.fraction_inside;
  ADD_FAILURE() << "no " << block << " NEES of the " << name << " estimator";
  return 0.0;
}

} // namespace asvnav::testing
