// `asvnav montecarlo`: N runs of truth -> sensors -> raw bytes -> live pipeline -> EKF,
// complementary filter and raw sensors; statistics, THU and the requirement verdict of thesis
// 1.4 (docs/evaluation.md). Writes summary.json, report.md, csv/, figures/, config.used.yaml.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "asvnav/core/error.h"
#include "asvnav/eval/mc_run.h"
#include "asvnav/eval/montecarlo.h"
#include "asvnav/eval/shard.h"
#include "asvnav/eval/study.h"
#include "asvnav/io/csv_writer.h"
#include "asvnav/io/filter_config.h"
#include "asvnav/io/montecarlo_config.h"
#include "asvnav/io/montecarlo_output.h"
#include "asvnav/io/montecarlo_partial.h"
#include "asvnav/io/montecarlo_setup.h"
#include "asvnav/io/output.h"
#include "asvnav/io/scenario_config.h"
#include "asvnav/io/sensor_config.h"
#include "asvnav/io/vessel_config.h"
#include "asvnav/io/yaml_reader.h"
#include "command.h"
#include "montecarlo_support.h"

namespace asvnav::app::montecarlo_command {
namespace {

using namespace asvnav;

struct Options {
  std::string scenario, vessel, stim300, gnss, config, filter, out;
  std::size_t runs = 200;
  unsigned threads = 0;
  std::optional<std::uint64_t> seed;
  std::optional<std::size_t> run_index; ///< --run I: replay run I alone
  bool no_figures = false;
  bool quiet = false;
  std::size_t progress_every = 0;
  std::string sweep;      ///< KEY=V1,V2,...: one study per value of a truth_perturbation key
  std::string estimators; ///< NAME,NAME,...: the full estimators (empty: the configuration's)
  std::string shard;      ///< K/N: run shard K of N and write its partial result
};

// --estimators NAME,NAME,...
std::vector<std::string> parse_names(const std::string& s) {
  std::vector<std::string> names;
  std::size_t pos = 0;
  while (pos <= s.size()) {
    const std::size_t comma = std::min(s.find(',', pos), s.size());
    names.push_back(s.substr(pos, comma - pos));
    pos = comma + 1;
  }
  return names;
}

// --sweep KEY=V1,V2,...: the key and its values, in the file's unit.
std::pair<std::string, std::vector<double>> parse_sweep(const std::string& s) {
  const auto eq = s.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 >= s.size())
    throw UsageError("--sweep '" + s + "' is not KEY=V1,V2,...");
  std::vector<double> values;
  std::size_t pos = eq + 1;
  while (pos <= s.size()) {
    const std::size_t comma = std::min(s.find(',', pos), s.size());
    const std::string v = s.substr(pos, comma - pos);
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !std::isfinite(x))
      throw UsageError("--sweep '" + s + "': '" + v + "' is not a number");
    values.push_back(x);
    pos = comma + 1;
  }
  return {s.substr(0, eq), values};
}

// The sensitivity study: the same runs once per value of one truth_perturbation key (the
// perturbation on), the figures that say how much the key matters in csv/sweep.csv,
// summary.json and figures/sweep.png.
int run_sweep(const Options& o, const eval::MonteCarloSetup& setup, eval::RunnerOptions ro) {
  const auto [key, values] = parse_sweep(o.sweep);
  std::vector<eval::MonteCarloSetup> setups;
  for (double v : values) { // every value checked before the first run
    eval::MonteCarloSetup s = setup;
    s.scenario.truth_perturbation.enabled = true;
    io::set_truth_perturbation_key(s.scenario.truth_perturbation, key, v);
    setups.push_back(std::move(s));
  }
  io::make_dir(o.out + "/csv");
  // Per full estimator, prefixed by its name: THU95, the horizontal and attitude p95, the NEES
  // fraction inside (the verdict estimator's named nees_fraction_inside, as in summary.json)
  // and the outage drift p95.
  static const std::string kColumns[] = {"_thu95_m", "_horizontal_error_p95_m",
                                         "_roll_error_p95_deg", "_pitch_error_p95_deg",
                                         "_heading_error_p95_deg"};
  std::vector<std::string> cols{std::string("value")};
  for (const std::string& name : setup.study.estimators) {
    for (const std::string& c : kColumns)
      cols.push_back(name + c);
    cols.push_back(name == setup.study.verdict_estimator ? std::string("nees_fraction_inside")
                                                         : name + "_nees_fraction_inside");
    cols.push_back(name + "_outage_drift_p95_m");
  }
  cols.push_back("all_requirements_pass");
  io::CsvWriter csv(o.out + "/csv/sweep.csv", cols);
  io::Json rows = io::Json::array();
  for (std::size_t i = 0; i < values.size(); ++i) {
    ro.label = "montecarlo sweep " + key + "=" + std::to_string(values[i]);
    const eval::StudyResult R = eval::run_study(setups[i], 0, ro);
    std::vector<double> row{values[i]};
    for (const eval::EstimatorResult& E : R.estimators)
      row.insert(row.end(),
                 {E.thu.thu95.total_m, E.thu.horizontal_p95_m, rad2deg(E.thu.roll_p95_rad),
                  rad2deg(E.thu.pitch_p95_rad), rad2deg(E.thu.heading_p95_rad),
                  E.nees_fraction_inside, E.outage_drift_p95_m});
    row.push_back(R.all_pass ? 1.0 : 0.0);
    csv.row(row);
    io::Json j;
    for (std::size_t c = 0; c < cols.size(); ++c)
      j[cols[c]] = row[c];
    j["all_requirements_pass"] = R.all_pass;
    rows.push_back(j);
    const eval::EstimatorResult& V = R.verdict_estimator();
    if (!o.quiet)
      std::printf("%s = %g: %s THU95 %.3f m, roll/pitch/heading p95 %.3f/%.3f/%.3f deg, NEES "
                  "fraction %.2f%s\n",
                  key.c_str(), values[i], V.name.c_str(), V.thu.thu95.total_m,
                  rad2deg(V.thu.roll_p95_rad), rad2deg(V.thu.pitch_p95_rad),
                  rad2deg(V.thu.heading_p95_rad), V.nees_fraction_inside,
                  R.all_pass ? "" : " (requirements missed)");
  }
  csv.close();
  io::write_json(o.out + "/summary.json",
                 io::Json{{"scenario", setup.scenario.name},
                          {"runs", ro.runs},
                          {"seed", setup.seed},
                          {"sweep", io::Json{{"key", key}, {"rows", rows}}}});
  io::write_json(
      o.out + "/figures.json",
      io::Json::array({io::Json{{"name", "sweep"},
                                {"kind", "sweep"},
                                {"csv", "csv/sweep.csv"},
                                {"key", key},
                                {"title", setup.scenario.name + ": " + std::to_string(ro.runs) +
                                              " runs per value of " + key}}}));
  if (!o.no_figures)
    app::run_montecarlo_figures(o.out);
  std::printf("\nsweep: %s/csv/sweep.csv, %s/figures/sweep.png\n", o.out.c_str(), o.out.c_str());
  return 0;
}

// The study fingerprint (docs/evaluation.md, "Sharded studies"): a hash of the effective
// configuration `used` without the names of the files it came from (shards may run from other
// folders), of the sensor files' bytes (their emulator options are not in `used`) and of the
// software version.
std::uint64_t study_fingerprint(const Options& o, const YAML::Node& used) {
  YAML::Node study = YAML::Clone(used);
  for (const char* key :
       {"scenario_file", "vessel_file", "stim300_file", "gnss_file", "config_file", "filter_file"})
    study.remove(key);
  study["stim300_file_bytes"] =
      o.stim300.empty() ? std::string("(built-in)") : io::read_text(o.stim300);
  study["gnss_file_bytes"] = o.gnss.empty() ? std::string("(built-in)") : io::read_text(o.gnss);
  study["software_version"] = ASVNAV_VERSION;
  return io::fnv1a64(io::yaml_to_string(study));
}

// --shard K/N: the runs i with i mod N == K into OUT/partial.bin (io/montecarlo_partial.h), the
// study's configuration with the shard into OUT/config.used.yaml.
int write_shard(const Options& o, const eval::MonteCarloSetup& setup, const YAML::Node& used,
                const std::string& config_used, eval::Shard shard, eval::RunnerOptions ro) {
  const auto t_start = std::chrono::steady_clock::now();
  const eval::MonteCarloSetup study = eval::montecarlo_study_setup(setup);
  io::PartialHeader h;
  h.shard.fingerprint = study_fingerprint(o, used);
  h.shard.shard = shard;
  h.shard.runs = ro.runs;
  h.shard.epochs = eval::montecarlo_epochs(study);
  h.shard.study = study.study;
  h.scenario_name = setup.scenario.name;
  h.scenario_file = o.scenario;
  h.duration_s = setup.scenario.duration_s;
  h.seed = setup.seed;
  h.config_used_yaml = config_used;
  char fp[17];
  std::snprintf(fp, sizeof fp, "%016llx", static_cast<unsigned long long>(h.shard.fingerprint));
  YAML::Node shard_used = YAML::Clone(used);
  shard_used["shard"] = o.shard;
  shard_used["study_fingerprint"] = std::string(fp);
  io::write_text(o.out + "/config.used.yaml", io::yaml_to_string(shard_used));

  ro.label += " shard " + o.shard;
  io::PartialWriter w(o.out, h);
  std::size_t runs = 0;
  eval::run_shard(study, 0, ro.runs, shard, ro, [&](std::size_t i, eval::RunRecord&& r) {
    w.add(i, r);
    ++runs;
  });
  const std::uint64_t bytes = w.finish();
  std::printf("shard %s of study %s: %zu of %zu runs, %s (%llu bytes, %llu per run)\n",
              o.shard.c_str(), fp, runs, ro.runs, io::partial_path(o.out).c_str(),
              static_cast<unsigned long long>(bytes),
              static_cast<unsigned long long>(runs ? w.run_bytes() / runs : 0));
  std::fprintf(stderr, "montecarlo: shard %s, %zu runs in %.1f s wall on %u threads\n",
               o.shard.c_str(), runs,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count(),
               ro.threads);
  return 0;
}

int run(const Options& o) {
  const auto t_start = std::chrono::steady_clock::now();
  if (o.runs == 0)
    throw UsageError("--runs must be at least 1");
  // --run I: run I of the study alone (its own stream (seed, I)), so a bad run found in
  // runs.csv is reproduced with the same errors.
  const std::size_t first_run = o.run_index.value_or(0);
  const std::size_t runs = o.run_index ? 1 : o.runs;

  io::MonteCarloInputs in;
  in.scenario_file = o.scenario;
  in.vessel_file = o.vessel;
  in.stim300_file = o.stim300;
  in.gnss_file = o.gnss;
  in.config_file = o.config;
  in.filter_file = o.filter;
  in.seed = o.seed;
  if (!o.estimators.empty())
    in.estimators = parse_names(o.estimators);
  const io::MonteCarloStudy loaded = io::load_montecarlo_study(in);
  const eval::MonteCarloSetup& setup = loaded.setup;
  const io::FilterConfig& fc = loaded.filter;

  std::optional<eval::Shard> shard;
  if (!o.shard.empty()) {
    shard = eval::parse_shard(o.shard, "--shard");
    if (o.run_index || !o.sweep.empty())
      throw UsageError("--shard excludes --run and --sweep");
  }

  io::make_dir(o.out);
  YAML::Node used;
  used["command"] = "montecarlo";
  used["scenario_file"] = o.scenario;
  used["vessel_file"] = o.vessel.empty() ? std::string("(built-in falcon360t defaults)") : o.vessel;
  used["stim300_file"] = o.stim300.empty() ? std::string("(built-in stim300 defaults)") : o.stim300;
  used["gnss_file"] = o.gnss.empty() ? std::string("(built-in mb-two defaults)") : o.gnss;
  used["config_file"] = o.config.empty() ? std::string("(defaults)") : o.config;
  used["filter_file"] = o.filter.empty() ? std::string("(defaults)") : o.filter;
  used["runs"] = static_cast<unsigned long long>(runs);
  if (o.run_index)
    used["run"] = static_cast<unsigned long long>(first_run);
  if (!o.sweep.empty())
    used["sweep"] = o.sweep;
  used["seed"] = static_cast<unsigned long long>(setup.seed);
  used["montecarlo"] = io::study_options_to_yaml(setup.study);
  used["filter"] = YAML::Load(io::filter_config_to_yaml(fc));
  used["vessel"] = io::vessel_params_to_yaml(setup.vessel);
  used["scenario"] = io::scenario_to_yaml(setup.scenario);
  const std::string config_used = io::yaml_to_string(used);
  if (!shard)
    io::write_text(o.out + "/config.used.yaml", config_used);

  eval::RunnerOptions ro;
  ro.runs = runs;
  ro.threads = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  // Progress on stderr: a bar on a terminal, else a plain line every tenth of the runs (or every
  // --progress-every runs, also with --quiet).
  const bool terminal = eval::stderr_is_terminal();
  const std::size_t progress_runs = shard ? eval::shard_runs(0, runs, *shard).size() : runs;
  ro.progress = !o.quiet && terminal;
  ro.progress_every = o.progress_every        ? o.progress_every
                      : !o.quiet && !terminal ? eval::progress_every_tenth(progress_runs)
                                              : 0;
  ro.label = "montecarlo " + setup.scenario.name;
  if (!o.sweep.empty()) {
    if (o.run_index)
      throw UsageError("--sweep and --run exclude each other");
    return run_sweep(o, setup, ro);
  }
  if (shard)
    return write_shard(o, setup, used, config_used, *shard, ro);
  const auto t_runs = std::chrono::steady_clock::now();
  double statistics_wall_s = 0.0;
  const eval::StudyResult R = eval::run_study(setup, first_run, ro, &statistics_wall_s);
  const auto t_stats = std::chrono::steady_clock::now();

  io::MonteCarloMeta meta;
  meta.scenario_name = setup.scenario.name;
  meta.scenario_file = o.scenario;
  meta.duration_s = setup.scenario.duration_s;
  meta.seed = setup.seed;
  meta.threads = ro.threads;
  meta.statistics_wall_s = statistics_wall_s;
  meta.runs_wall_s = std::chrono::duration<double>(t_stats - t_runs).count() - statistics_wall_s;
  app::write_study_outputs(o.out, R, meta, t_start, o.no_figures, o.quiet);
  std::fprintf(stderr, "montecarlo: %zu runs in %.1f s wall on %u threads\n", R.runs,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count(),
               ro.threads);
  return 0;
}

app::Registrar reg(
    "montecarlo",
    "Monte Carlo evaluation: THU, error statistics, consistency and the requirement verdict",
    [](CLI::App& sub) {
      auto o = std::make_shared<Options>();
      sub.add_option("--scenario", o->scenario, "scenario YAML file")->required();
      sub.add_option("--runs", o->runs, "number of runs (default 200)");
      sub.add_option("--threads", o->threads, "worker threads (default: all cores)");
      sub.add_option("--seed", o->seed, "base seed (default: the scenario's); run i uses (S, i)");
      sub.add_option("--run", o->run_index,
                     "replay run I of the study alone (same files and seed; --runs is ignored); "
                     "its row of csv/runs.csv equals the study's");
      sub.add_option("--vessel", o->vessel, "vessel YAML file (default: built-in Falcon 360T)");
      sub.add_option("--stim300", o->stim300,
                     "STIM300 sensor file (default: built-in config/sensors/stim300.yaml values)");
      sub.add_option("--gnss", o->gnss,
                     "GNSS sensor file (default: built-in config/sensors/mb-two.yaml values)");
      sub.add_option("--config", o->config,
                     "evaluation/filter options YAML (see config/evaluation/default.yaml)");
      sub.add_option("--filter", o->filter,
                     "estimator options YAML (as for asvnav filter --config; default: built-in)");
      sub.add_option("--out", o->out, "output folder")->required();
      sub.add_flag("--no-figures", o->no_figures, "skip the matplotlib figures");
      sub.add_option(
          "--estimators", o->estimators,
          "NAME,NAME,...: the full estimators to evaluate, ekf among them (choices: "
          "ekf, ins, smoothed; default: evaluation.estimators of --config, else ekf,ins)");
      sub.add_option("--sweep", o->sweep,
                     "KEY=V1,V2,...: one study per value of a truth_perturbation key "
                     "(perturbation on): THU95, attitude p95 and NEES per value");
      sub.add_option("--shard", o->shard,
                     "K/N: run only the runs i with i mod N == K and write their partial result "
                     "to OUT/partial.bin, for asvnav montecarlo-merge (docs/evaluation.md)");
      sub.add_flag("--quiet", o->quiet, "no tables on stdout, no progress unless --progress-every");
      sub.add_option("--progress-every", o->progress_every,
                     "a progress line on stderr every N runs, terminal or not (default: a "
                     "progress bar with the ETA when stderr is a terminal, else a line every "
                     "tenth of the runs)");
      return [o] { return run(*o); };
    });

} // namespace
} // namespace asvnav::app::montecarlo_command
