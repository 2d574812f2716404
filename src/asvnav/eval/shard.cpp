#include "asvnav/eval/shard.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "asvnav/core/error.h"

namespace asvnav::eval {

namespace {

std::string shard_name(std::size_t index, std::size_t count) {
  return std::to_string(index) + "/" + std::to_string(count);
}

std::string fingerprint_hex(std::uint64_t f) {
  char s[17];
  std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(f));
  return s;
}

} // namespace

Shard parse_shard(const std::string& text, const std::string& what) {
  const auto slash = text.find('/');
  const auto number = [&](const std::string& s, std::size_t& v) {
    char* end = nullptr;
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
      return false;
    v = std::strtoull(s.c_str(), &end, 10);
    return *end == '\0';
  };
  Shard s;
  if (slash == std::string::npos || !number(text.substr(0, slash), s.index) ||
      !number(text.substr(slash + 1), s.count) || s.count == 0 || s.index >= s.count)
    throw UsageError(what + " '" + text + "' is not K/N with 0 <= K < N");
  return s;
}

std::vector<std::size_t> shard_runs(std::size_t first_run, std::size_t runs, Shard shard) {
  std::vector<std::size_t> v;
  for (std::size_t j = shard.index; j < runs; j += shard.count)
    v.push_back(first_run + j);
  return v;
}

MonteCarloSetup montecarlo_study_setup(const MonteCarloSetup& s) {
  MonteCarloSetup setup = s;
  setup.study.gnss_outages = s.scenario.gnss_outages;
  setup.study.estimators = montecarlo_estimator_selection(
      s.study.estimators, s.study.verdict_estimator, "montecarlo: the estimators");
  return setup;
}

void run_shard(const MonteCarloSetup& s, std::size_t first_run, std::size_t runs, Shard shard,
               const RunnerOptions& ro, const RunSink& sink) {
  const std::vector<std::size_t> indices = shard_runs(first_run, runs, shard);
  RunnerOptions opt = ro;
  opt.runs = indices.size();
  run_ordered<RunRecord>(
      opt,
      [&](std::size_t j) {
        const std::size_t i = indices[j];
        return montecarlo_run(s, i, i == first_run);
      },
      [&](std::size_t j, RunRecord&& r) { sink(indices[j], std::move(r)); });
}

std::vector<std::size_t> check_shards(const std::vector<ShardHeader>& headers,
                                      const std::vector<std::string>& names) {
  if (headers.empty())
    throw UsageError("montecarlo-merge: no shard folders given");
  const ShardHeader& h0 = headers[0];
  for (std::size_t p = 1; p < headers.size(); ++p) {
    const ShardHeader& h = headers[p];
    if (h.fingerprint != h0.fingerprint || h.runs != h0.runs || h.epochs != h0.epochs)
      throw UsageError("montecarlo-merge: " + names[p] + " (study " +
                       fingerprint_hex(h.fingerprint) + ", " + std::to_string(h.runs) +
                       " runs) and " + names[0] + " (study " + fingerprint_hex(h0.fingerprint) +
                       ", " + std::to_string(h0.runs) +
                       " runs) are shards of different studies: their configuration, scenario, "
                       "sensor files, runs, seed, estimators or software version differ");
    if (h.shard.count != h0.shard.count)
      throw UsageError("montecarlo-merge: " + names[p] + " is shard " +
                       shard_name(h.shard.index, h.shard.count) + " but " + names[0] +
                       " is shard " + shard_name(h0.shard.index, h0.shard.count) +
                       ": the study was cut into different numbers of shards");
  }
  const std::size_t N = h0.shard.count;
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::vector<std::size_t> position(N, kNone);
  for (std::size_t p = 0; p < headers.size(); ++p) {
    const std::size_t k = headers[p].shard.index;
    if (k >= N)
      throw UsageError("montecarlo-merge: " + names[p] + " has shard index " + std::to_string(k) +
                       " outside 0.." + std::to_string(N - 1));
    if (position[k] != kNone)
      throw UsageError("montecarlo-merge: " + names[position[k]] + " and " + names[p] +
                       " are both shard " + shard_name(k, N));
    position[k] = p;
  }
  std::string missing;
  for (std::size_t k = 0; k < N; ++k)
    if (position[k] == kNone)
      missing += (missing.empty() ? "" : ", ") + shard_name(k, N);
  if (!missing.empty())
    throw UsageError("montecarlo-merge: missing shard " + missing + " of study " +
                     fingerprint_hex(h0.fingerprint) +
                     " (run it with asvnav montecarlo ... --shard K/N, or give its folder)");
  return position;
}

StudyResult finish_study(const StudyAccumulator& acc, double* statistics_wall_s) {
  const auto t0 = std::chrono::steady_clock::now();
  StudyResult R = acc.finish();
  if (statistics_wall_s)
    *statistics_wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return R;
}

StudyResult merge_shards(const std::vector<ShardHeader>& headers,
                         const std::vector<std::string>& names, const RunReader& read,
                         double* statistics_wall_s) {
  const std::vector<std::size_t> position = check_shards(headers, names);
  const ShardHeader& h0 = headers[0];
  StudyAccumulator acc(h0.study, h0.epochs, h0.runs);
  for (std::size_t i = 0; i < h0.runs; ++i)
    acc.add(i, read(position[i % h0.shard.count], i));
  return finish_study(acc, statistics_wall_s);
}

} // namespace asvnav::eval
