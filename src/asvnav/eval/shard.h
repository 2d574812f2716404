#pragma once
// Sharded Monte Carlo studies (docs/evaluation.md, "Sharded studies"). Shard K of N computes the
// runs i of the study with i mod N == K, each from its own stream run_stream(seed, i) as in the
// unsharded study, and hands their RunRecords on; the merge checks that it has every shard of one
// study once and feeds all runs, in run order, into one StudyAccumulator. An unsharded study is
// the same: one shard of N = 1 whose records go straight into the accumulator (run_study). So the
// statistics have one code path and a merged study equals the unsharded one bit for bit. Reading
// and writing the records (the partial-result files) is io/montecarlo_partial's.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "asvnav/eval/mc_run.h"
#include "asvnav/eval/montecarlo.h"
#include "asvnav/eval/study.h"

namespace asvnav::eval {

/// Shard `index` of `count` (0 <= index < count).
struct Shard {
  std::size_t index = 0;
  std::size_t count = 1;
};

/// Parses "K/N" (0 <= K < N, N >= 1); throws UsageError naming `what` (e.g. "--shard").
Shard parse_shard(const std::string& text, const std::string& what);

/// The run indices first_run + j, j = 0..runs-1, with j mod N == K, in increasing order.
std::vector<std::size_t> shard_runs(std::size_t first_run, std::size_t runs, Shard shard);

/// Receives the run records of a shard, in increasing run index, on the calling thread.
using RunSink = std::function<void(std::size_t index, RunRecord&& record)>;

/// The setup of a study as the runs and the statistics use it: the study options with the
/// scenario's GNSS outages and the estimator selection in table order
/// (montecarlo_estimator_selection, which throws ConfigError for a bad one).
MonteCarloSetup montecarlo_study_setup(const MonteCarloSetup& s);

/// Runs shard `shard` of the study of `runs` runs from run `first_run` (see shard_runs) on
/// ro.threads threads (run_ordered; ro.runs is ignored, the progress counts the shard's runs) and
/// hands every record to `sink`. The study's first run (first_run) keeps its EKF residuals for
/// the whiteness tests. `s` is a montecarlo_study_setup.
void run_shard(const MonteCarloSetup& s, std::size_t first_run, std::size_t runs, Shard shard,
               const RunnerOptions& ro, const RunSink& sink);

/// What a shard's partial result says about itself; the merge checks these before reading runs.
struct ShardHeader {
  /// Identifies the study (a hash of the effective configuration, the scenario, the sensor
  /// files, the run count, the seed, the estimators and the software version; see
  /// docs/evaluation.md). Shards of one study have the same fingerprint.
  std::uint64_t fingerprint = 0;
  Shard shard;
  std::size_t runs = 0;   ///< of the whole study
  std::size_t epochs = 0; ///< evaluation epochs of a run
  StudyOptions study;     ///< as montecarlo_study_setup made it
};

/// Checks that `headers` are every shard of one study, each once: the same fingerprint, shard
/// count, runs and epochs, and every index 0..N-1 present exactly once. `names` (e.g. the shard
/// folders) name them in the messages. Returns, for each shard index K, its position in
/// `headers`. Throws UsageError with a message naming the folders (a missing shard is named with
/// the --shard option that makes it).
std::vector<std::size_t> check_shards(const std::vector<ShardHeader>& headers,
                                      const std::vector<std::string>& names);

/// acc.finish(); `statistics_wall_s`, if given, gets its wall time.
StudyResult finish_study(const StudyAccumulator& acc, double* statistics_wall_s);

/// Reads the record of run `index` from the shard at `position` of the headers (the shard's runs
/// are asked for in increasing order).
using RunReader = std::function<RunRecord(std::size_t position, std::size_t index)>;

/// The study of the shards `headers` (check_shards first): runs 0, 1, ..., runs-1, each read
/// from its shard by `read`, reduced by one StudyAccumulator as run_study reduces them.
/// `statistics_wall_s`, if given, gets the wall time of StudyAccumulator::finish.
StudyResult merge_shards(const std::vector<ShardHeader>& headers,
                         const std::vector<std::string>& names, const RunReader& read,
                         double* statistics_wall_s = nullptr);

} // namespace asvnav::eval
