#pragma once
// Reduction of Monte Carlo runs into the statistics of thesis 5.6, for each full estimator
// (the EKF, and the others the study evaluates, each under its name): per-state error
// envelopes over runs against time (fig. 5.4-5.9), pooled error summaries after the
// convergence time, THU95/THU99 (eq. 1.1-1.3), the THU per epoch from the estimator's
// covariance, NEES/NIS consistency and the GNSS outage figures; THU95/THU99 of the
// complementary filter and the raw sensors; the requirement verdict (thesis 1.4) of one
// estimator, the verdict estimator. Runs are added in run order (see run_ordered), so results are
// bit-identical for any thread count. Plain data in, plain data out: JSON, CSV and figures are
// written by io/montecarlo_output.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "asvnav/core/types.h"
#include "asvnav/eval/requirements.h"
#include "asvnav/eval/statistics.h"
#include "asvnav/eval/thu.h"
#include "asvnav/sim/scenario.h"

namespace asvnav::eval {

/// An error channel: its name, SI unit, and the unit and factor used in CSVs and figures.
struct ChannelSpec {
  const char* name;         ///< e.g. "roll"
  const char* unit;         ///< SI unit of the error, e.g. "rad"
  const char* display_unit; ///< e.g. "deg"
  double display_scale;     ///< SI value times this = display value
};

/// Channels of a full estimator (the EKF, the INS, ...): the first 24 filter states (eta, nu,
/// nu_dot, gyro bias, accelerometer bias), in the order of filter::StateID.
inline constexpr int kStateChannels = 24;
const std::array<ChannelSpec, kStateChannels>& state_channels();
/// Complementary filter channels: roll, pitch, yaw.
inline constexpr int kCfChannels = 3;
const std::array<ChannelSpec, kCfChannels>& cf_channels();
/// Raw sensor channels: GNSS x, y (moved to the CG with the raw attitude), inclinometer roll,
/// pitch, GNSS heading.
inline constexpr int kRawChannels = 5;
const std::array<ChannelSpec, kRawChannels>& raw_channels();

/// Index helpers of the channels above.
namespace ch {
inline constexpr int kX = 0, kY = 1, kZ = 2, kRoll = 3, kPitch = 4, kYaw = 5;
inline constexpr int kCfRoll = 0, kCfPitch = 1, kCfYaw = 2;
inline constexpr int kRawX = 0, kRawY = 1, kRawRoll = 2, kRawPitch = 3, kRawYaw = 4;
} // namespace ch

/// NEES blocks of a full estimator.
enum NeesBlock : int { kNeesPosition = 0, kNeesAttitude, kNeesVelocity, kNeesBlocks };
/// NIS channels of a full estimator, per sensor measurement.
enum NisChannel : int {
  kNisImu = 0,
  kNisInclinometer,
  kNisGnssPosition,
  kNisGnssHeading,
  kNisGnssVelocity,
  kNisChannels
};
const char* nees_block_name(int b);
const char* nis_channel_name(int c);

/// One measurement's residual sequence (run 0 only; for the whiteness tests of thesis app. H).
struct ResidualSeries {
  std::string name; ///< e.g. "gnss_position_north"
  std::string unit; ///< SI
  double rate_hz = 0.0;
  std::vector<double> values;
};

/// Time of one run per stage [s] (steady clock inside the worker thread), and its CPU time.
struct RunTiming {
  double simulation_s = 0.0; ///< truth integration
  double sensors_s = 0.0;    ///< sensor error models and encoding to raw bytes
  double decode_s = 0.0;     ///< framing, decoding, averaging, conversion
  double filter_s = 0.0;     ///< the estimators (EKF, complementary filter, ...)
  double evaluation_s = 0.0; ///< errors against the truth inside the run
  double run_cpu_s = 0.0;    ///< thread CPU time of the whole run
};

/// What one full estimator contributes to a run, at the evaluation epochs. Error arrays are
/// epoch-major: a[k * kStateChannels + c]. NaN = no value.
struct EstimatorRecord {
  std::vector<double> err, sigma;                    ///< epochs x kStateChannels (estimate - truth)
  std::vector<double> cov_xy;                        ///< epochs: P(x, y) [m^2]
  std::array<std::vector<double>, kNeesBlocks> nees; ///< epochs each
  /// NIS per sensor: sum and count of the NIS values in each epoch bin (k-1, k].
  std::array<std::vector<double>, kNisChannels> nis_sum;
  std::array<std::vector<std::uint32_t>, kNisChannels> nis_count;
  /// False for an estimator without innovations of its own (the smoother): no NIS statistics.
  bool has_nis = true;

  /// Allocates every array for `epochs` epochs, filled with NaN (counts 0).
  void allocate(std::size_t epochs);
};

/// Everything one run contributes, sampled at the evaluation epochs t_k = k / eval_rate_hz,
/// k = 0..epochs-1. Error arrays are epoch-major: a[k * channels + c]. NaN = no value.
struct RunRecord {
  std::size_t epochs = 0;
  /// The full estimators, in the order of StudyOptions::estimators (0: the EKF).
  std::vector<EstimatorRecord> estimators;
  std::vector<double> cf_err;                           ///< epochs x kCfChannels
  std::vector<double> raw_err;                          ///< epochs x kRawChannels
  std::array<int, kNisChannels> nis_dim{6, 2, 3, 1, 2}; ///< of every estimator's NIS
  std::vector<ResidualSeries> residuals;                ///< only from run 0 (may be empty)
  RunTiming timing;
  /// Filter counters of this run (name -> count), summed over runs in the summary.
  std::vector<std::pair<std::string, double>> counters;
  /// The run's drawn truth (sim/perturbation.h: name with unit -> value); empty without
  /// perturbation. Written to runs.csv so that a run can be inspected and replayed alone.
  std::vector<std::pair<std::string, double>> truth_record;

  /// Allocates every array for `epochs` epochs and `estimators` full estimators, filled with
  /// NaN (counts 0).
  void allocate(std::size_t epochs, std::size_t estimators = 1);
};

/// The options of the statistics. A shard's partial result stores them field by field
/// (io/montecarlo_partial.cpp, encode_header): a new field goes there too.
struct StudyOptions {
  double eval_rate_hz = 10.0;
  double convergence_time_s = 10.0; ///< statistics pool epochs with t >= this
  SurveyGeometry geometry;
  RequirementLimits limits;
  double consistency_confidence = 0.95;
  /// The scenario's GNSS outages (not a configuration key: montecarlo takes them from the
  /// scenario), for the outage drift and re-convergence figures.
  std::vector<sim::TimeWindow> gnss_outages;
  /// Names of the full estimators in RunRecord::estimators, in that order; each name is the
  /// prefix of its figures ("ekf" -> ekf_thu95_m). For montecarlo a selection from its table
  /// of estimators (eval::montecarlo_estimator_names(), `evaluation.estimators`).
  std::vector<std::string> estimators = {std::string("ekf")};
  /// The estimator whose figures decide the requirement verdict (one of `estimators`).
  std::string verdict_estimator = "ekf";
};

/// One GNSS outage of one run: an estimator's horizontal error at its end (the last epoch before
/// the receiver is back), and the time after its end until the error is back within twice its
/// p95 over the 30 s before the outage (NaN if it never is within the run).
struct OutageResult {
  double drift_m = kNaN;
  double reconvergence_s = kNaN;
};

/// The outage figures of one run's horizontal errors h (epochs at k / rate_hz).
std::vector<OutageResult> outage_results(const std::vector<double>& h, double rate_hz,
                                         const std::vector<sim::TimeWindow>& outages);

/// Pooled summary of one channel plus its envelope against time.
struct ChannelResult {
  ChannelSpec spec;
  ErrorSummary summary;
  std::vector<double> mean, stddev, predicted_sigma; ///< per epoch (SI)
};

struct ThuResult {
  ThuTerms thu95, thu99;
  double roll_p95_rad = 0, pitch_p95_rad = 0, heading_p95_rad = 0, horizontal_p95_m = 0;
  double roll_p99_rad = 0, pitch_p99_rad = 0, heading_p99_rad = 0, horizontal_p99_m = 0;
  std::string iho_order;               ///< strictest S-44 order met by thu95
  std::vector<double> thu95_per_epoch; ///< from the per-epoch percentiles over runs [m]
};

struct ConsistencyResult {
  std::string name;
  int dim = 0;
  std::vector<double> mean, lo, hi; ///< per epoch (NaN where empty)
  double fraction_inside = 0.0;     ///< epochs t >= convergence time
  double overall_mean = 0.0;
  ChiSquareBounds overall_bounds;
  std::size_t samples = 0;
};

/// The statistics of one full estimator over the study.
struct EstimatorResult {
  std::string name;                    ///< prefix of its figures, e.g. "ekf"
  std::vector<ChannelResult> channels; ///< kStateChannels
  ErrorSummary horizontal;             ///< |e_h|, pooled
  ThuResult thu;
  /// THU95 and THU99 per epoch from the estimator's own covariance (mean variance over runs).
  std::vector<double> cov_thu95, cov_thu99;

  /// NEES per block; NIS per sensor, empty for an estimator without innovations of its own
  /// (EstimatorRecord::has_nis false: the smoother).
  std::vector<ConsistencyResult> nees, nis;
  double nees_fraction_inside = 0.0; ///< the smallest of the three blocks' fractions
  /// Over runs and outages (NaN without outages): p95 and maximum of the drift at the outage's
  /// end, p95 of the re-convergence time (an outage never re-converged counts as +inf).
  double outage_drift_p95_m = kNaN, outage_drift_max_m = kNaN;
  double outage_reconvergence_p95_s = kNaN;
  /// Fraction of epochs after convergence, over all runs, with a finite position and attitude
  /// (requirement A).
  double estimated_fraction = 0.0;
};

struct StudyResult {
  std::size_t runs = 0;
  std::size_t epochs = 0;
  double eval_rate_hz = 0.0;
  double convergence_time_s = 0.0;
  SurveyGeometry geometry;
  std::vector<double> t_s;

  /// The full estimators, in the order of StudyOptions::estimators (0: the EKF).
  std::vector<EstimatorResult> estimators;
  std::vector<ChannelResult> cf, raw;
  ErrorSummary cf_horizontal, raw_horizontal; ///< |e_h|, pooled
  ThuResult cf_thu, raw_thu;
  std::size_t outages = 0; ///< the scenario's GNSS outages times the runs

  /// The requirement verdict, of estimators[verdict].
  std::size_t verdict = 0;
  std::vector<RequirementCheck> requirements;
  bool all_pass = false;
  /// The verdict estimator.
  const EstimatorResult& verdict_estimator() const { return estimators.at(verdict); }

  /// One row per run (runs.csv): `run`, per estimator (prefixed by its name) the run's errors
  /// after the convergence time (p95 of |e| and maximum), its NEES fractions inside the bounds
  /// and, with outages, its largest outage figures; then its truth draw.
  std::vector<std::string> run_columns;
  std::vector<std::vector<double>> run_rows;

  std::vector<ResidualSeries> residuals;                ///< of run 0
  RunTiming timing;                                     ///< summed over runs (thread CPU seconds)
  std::vector<std::pair<std::string, double>> counters; ///< summed over runs
};

/// Accumulates RunRecords in run order and computes the StudyResult.
class StudyAccumulator {
public:
  /// `first_run` is the index of the first run added (a replay of run I alone: first_run = I,
  /// runs = 1). Throws DomainError if opt.verdict_estimator is not one of opt.estimators.
  StudyAccumulator(const StudyOptions& opt, std::size_t epochs, std::size_t runs,
                   std::size_t first_run = 0);
  /// Adds run `index` (must be first_run, first_run + 1, ... in order, with one
  /// EstimatorRecord per estimator; throws DomainError otherwise).
  void add(std::size_t index, RunRecord&& r);
  StudyResult finish() const;
  std::size_t epochs() const { return epochs_; }

private:
  // One full estimator's accumulated runs.
  struct EstimatorAccumulator {
    EstimatorAccumulator(std::size_t epochs, std::size_t runs);
    Ensemble ensemble;
    // Per-run error storage for the pooled percentiles: [channel][run * epochs + k].
    std::vector<std::vector<double>> pool;
    std::vector<std::vector<double>> var_pool; ///< predicted variances, same layout
    std::vector<double> cov_xy_sum;
    std::vector<std::size_t> cov_xy_n;
    std::vector<ConsistencySeries> nees, nis;
    std::vector<OutageResult> outages; ///< every run's, in run order
    bool has_nis = true;               ///< of the first run's record
  };
  void add_estimator(EstimatorAccumulator& a, const EstimatorRecord& e);
  EstimatorResult estimator_result(const std::string& name, const EstimatorAccumulator& a,
                                   std::size_t k0) const;

  StudyOptions opt_;
  std::size_t epochs_, runs_, first_run_;
  std::size_t verdict_ = 0;
  std::size_t added_ = 0;
  std::vector<std::string> run_columns_;
  std::vector<std::vector<double>> run_rows_;
  std::vector<EstimatorAccumulator> est_;
  Ensemble cf_, raw_;
  // Per-run error storage for the pooled percentiles: [channel][run * epochs + k].
  std::vector<std::vector<double>> cf_pool_, raw_pool_;
  std::vector<ResidualSeries> residuals_;
  RunTiming timing_;
  std::vector<std::pair<std::string, double>> counters_;
};

} // namespace asvnav::eval
