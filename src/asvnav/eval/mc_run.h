#pragma once
// One Monte Carlo run of `asvnav montecarlo` (docs/evaluation.md, "One run"): truth ->
// sensor models -> raw bytes -> nav::Pipeline (the live decoding, conversion, EKF, INS and
// complementary filter, exactly as `asvnav filter` runs it on a recording) plus the raw
// sensors, and on request the INS's smoother after the run; returns the run's errors at the
// evaluation epochs. In memory only.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "asvnav/eval/montecarlo.h"
#include "asvnav/eval/run_evaluator.h"
#include "asvnav/eval/study.h"
#include "asvnav/filter/options.h"
#include "asvnav/geo/local_ned.h"
#include "asvnav/nav/pipeline.h"
#include "asvnav/sensors/gnss_driver.h"
#include "asvnav/sensors/stim300_driver.h"
#include "asvnav/sim/emulator_options.h"
#include "asvnav/sim/scenario.h"
#include "asvnav/vessel/params.h"

namespace asvnav::eval {

/// The full estimators a study evaluates unless told otherwise: "ekf" and "ins" (the smoother
/// is opt-in: docs/evaluation.md, "Estimators").
std::vector<std::string> montecarlo_default_estimators();
/// The study options of `asvnav montecarlo`: StudyOptions' with montecarlo_default_estimators().
StudyOptions montecarlo_study_defaults();

/// Everything a run needs; shared read-only by all worker threads.
struct MonteCarloSetup {
  vessel::VesselParams vessel = vessel::falcon360t_defaults();
  sim::Scenario scenario;
  sim::SensorEmulatorOptions sensors;
  sensors::Stim300DriverOptions stim300_driver;
  sensors::GnssDriverOptions gnss_driver;
  filter::EkfOptions ekf;
  filter::ComplementaryOptions complementary;
  filter::InsOptions ins;
  StudyOptions study = montecarlo_study_defaults();
  std::uint64_t seed = 1;
};

/// Evaluation epochs of the scenario: t_k = k / rate for t_k <= duration.
std::size_t montecarlo_epochs(const MonteCarloSetup& s);

/// The full estimators a run can evaluate, in table order: "ekf" first, "ins", "smoothed" (the
/// INS's fixed-interval smoother, evaluated after the run at its nodes). The choices of
/// StudyOptions::estimators.
std::vector<std::string> montecarlo_estimator_names();
/// The selection `names` in table order; throws ConfigError for an unknown or repeated name,
/// without "ekf" (the first estimator, whose files have plain names) or with a verdict estimator
/// that is not selected. `what`, if not empty, names the setting at the start of the message.
std::vector<std::string> montecarlo_estimator_selection(const std::vector<std::string>& names,
                                                        const std::string& verdict,
                                                        const std::string& what);

/// The raw byte streams of one simulated run, per device (sim::RawDevice order), each a
/// sequence of chunks with their host receive times, in receive order.
struct RawStreams {
  struct Device {
    std::vector<std::uint8_t> bytes;
    std::vector<TimeNs> t;
    std::vector<std::uint32_t> end; ///< end offset of each chunk in `bytes`
    std::span<const std::uint8_t> chunk(std::size_t i) const {
      const std::uint32_t b = i ? end[i - 1] : 0;
      return {bytes.data() + b, end[i] - b};
    }
  };
  std::array<Device, 3> device;
  geo::GeodeticPoint origin; ///< geodetic origin of the simulation's {n}

  /// Calls f(device, t_ns, bytes) for every chunk of all devices merged in receive order,
  /// ties in device order (as io::RecordingReader::next delivers a recording).
  void for_each_chunk(const std::function<void(nav::PipelineDevice, TimeNs,
                                               std::span<const std::uint8_t>)>& f) const;
};

/// The pipeline options of a run: the setup's drivers and estimators (with their own lever
/// arms: io::filter_defaults_from_sensors takes them from the sensor files), the estimators that
/// StudyOptions::estimators needs switched on (the INS for "ins" and "smoothed"), the GNSS
/// reference at the simulation's origin.
nav::PipelineOptions montecarlo_pipeline_options(const MonteCarloSetup& s,
                                                 const geo::GeodeticPoint& origin);

/// The truth of run `index`. With scenario.truth_perturbation enabled, the truth vessel,
/// current and waves are drawn (sim/perturbation.h) from the run's perturbation stream: the
/// third fork of run_stream(seed, index), after the truth and sensor seeds, so enabling it
/// leaves every other draw of the run unchanged. Otherwise the setup's vessel and scenario.
/// The estimator always keeps s.vessel.
struct RunTruth {
  vessel::VesselParams vessel;
  sim::Scenario scenario;
  std::vector<std::pair<std::string, double>> record; ///< drawn values (empty: no perturbation)
  /// The STIM300's drawn misalignment matrices (identity without an IMU draw), applied to the
  /// run's emulated sensor on top of the sensor file's.
  Matrix3d imu_gyro_M = Matrix3d::Identity();
  Matrix3d imu_accel_M = Matrix3d::Identity();
};
RunTruth montecarlo_truth(const MonteCarloSetup& s, std::size_t index);

/// The sensor emulator's options of a run: the setup's, with the scenario's GNSS outages and
/// conditions (sim::scenario_emulator_options).
sim::SensorEmulatorOptions montecarlo_emulator_options(const MonteCarloSetup& s);

/// Phase A of run `index`: the truth (2 kHz) and the sensor emulation to raw bytes. Every
/// truth sample goes to `truth` (if set) with the IMU's true biases; the stage times are added
/// to `timing` (if set).
RawStreams montecarlo_simulate(const MonteCarloSetup& s, std::size_t index,
                               const std::function<void(const TruthPoint&)>& truth = {},
                               RunTiming* timing = nullptr);

/// The study of `ro.runs` runs from run `first_run` on `ro.threads` threads, reduced in run
/// order (eval::run_ordered), as `asvnav montecarlo` reports it, of the estimators
/// s.study.estimators (montecarlo_estimator_selection). `statistics_wall_s`, if given, gets the
/// wall time of the final statistics (StudyAccumulator::finish).
StudyResult run_study(const MonteCarloSetup& s, std::size_t first_run, const RunnerOptions& ro,
                      double* statistics_wall_s = nullptr);

/// Run `index`: every random draw from core::RandomStream(s.seed, index); the estimators of
/// s.study.estimators, in that order (a selection in table order, see
/// montecarlo_estimator_selection). With `keep_residuals` the EKF's measurement residuals are
/// returned for the whiteness tests. `tap`, if set, sees every pipeline epoch (tests). With
/// "smoothed", the INS's smoother nodes are held in memory through the run (one per
/// InsOptions::smoother_node_interval_s, each with the truth at its epoch) and smoothed after
/// it; the counters `smoothed_nodes` and `smoothed_nodes_without_truth` count them.
RunRecord montecarlo_run(const MonteCarloSetup& s, std::size_t index, bool keep_residuals,
                         const std::function<void(const nav::PipelineEpoch&)>& tap = {});

} // namespace asvnav::eval
