// `asvnav montecarlo-merge DIR... --out DIR`: the study of the shards that `asvnav montecarlo
// --shard K/N` wrote (eval/shard.h, docs/evaluation.md "Sharded studies"): the same
// summary.json, csv/, figures/, report.md and config.used.yaml as the unsharded study, apart
// from the timing entries.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "asvnav/eval/shard.h"
#include "asvnav/io/montecarlo_output.h"
#include "asvnav/io/montecarlo_partial.h"
#include "asvnav/io/output.h"
#include "command.h"
#include "montecarlo_support.h"

namespace asvnav::app::montecarlo_merge_command {
namespace {

using namespace asvnav;

struct Options {
  std::vector<std::string> shards;
  std::string out;
  bool no_figures = false;
  bool quiet = false;
};

int run(const Options& o) {
  const auto t_start = std::chrono::steady_clock::now();
  std::vector<std::unique_ptr<io::PartialReader>> readers;
  std::vector<eval::ShardHeader> headers;
  for (const std::string& dir : o.shards) {
    readers.push_back(std::make_unique<io::PartialReader>(dir));
    headers.push_back(readers.back()->header().shard);
  }
  double statistics_wall_s = 0.0;
  const eval::StudyResult R = eval::merge_shards(
      headers, o.shards,
      [&](std::size_t position, std::size_t index) { return readers[position]->next(index); },
      &statistics_wall_s);
  const auto t_stats = std::chrono::steady_clock::now();

  // The study's facts and configuration as shard 0 recorded them (the shards' differ at most in
  // the names of the files, which the fingerprint leaves out).
  std::size_t first = 0;
  while (headers[first].shard.index != 0)
    ++first;
  const io::PartialHeader& h = readers[first]->header();
  io::make_dir(o.out);
  io::write_text(o.out + "/config.used.yaml", h.config_used_yaml);
  io::MonteCarloMeta meta;
  meta.scenario_name = h.scenario_name;
  meta.scenario_file = h.scenario_file;
  meta.duration_s = h.duration_s;
  meta.seed = h.seed;
  meta.threads = 1;
  meta.statistics_wall_s = statistics_wall_s;
  meta.runs_wall_s = // reading the shards' runs
      std::chrono::duration<double>(t_stats - t_start).count() - statistics_wall_s;
  app::write_study_outputs(o.out, R, meta, t_start, o.no_figures, o.quiet);
  std::fprintf(stderr, "montecarlo-merge: %zu shards, %zu runs in %.1f s wall\n", o.shards.size(),
               R.runs,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
  return 0;
}

app::Registrar
    reg("montecarlo-merge",
        "Merge the shards of a Monte Carlo study (montecarlo --shard K/N) into its outputs",
        [](CLI::App& sub) {
          auto o = std::make_shared<Options>();
          sub.add_option("shards", o->shards,
                         "the --out folders of every shard K/N of one study, K = 0..N-1, any order")
              ->required();
          sub.add_option("--out", o->out, "output folder of the merged study")->required();
          sub.add_flag("--no-figures", o->no_figures, "skip the matplotlib figures");
          sub.add_flag("--quiet", o->quiet, "no tables on stdout");
          return [o] { return run(*o); };
        });

} // namespace
} // namespace asvnav::app::montecarlo_merge_command
