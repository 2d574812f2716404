// Sharded Monte Carlo studies end to end (issue 29, docs/evaluation.md "Sharded studies"):
// `asvnav montecarlo --shard K/N` then `asvnav montecarlo-merge` gives the unsharded study's
// outputs bit for bit apart from the timing entries, for N = 1, 3 and 7 (7 runs: with N = 7 one
// run per shard); a merge missing a shard, given a shard twice or shards of different studies
// stops with a message; a killed shard run again gives the same merge; the GNU parallel script.
// Short runs (the 30 s scenario, 7 runs or fewer) for CI time.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "cli_util.h"

// Its own namespace: the CLI tests are compiled as unity files (tests/CMakeLists.txt).
namespace montecarlo_shard_cli_test {

namespace {

namespace fs = std::filesystem;
using asvnav::testing::read_file;

const std::string kScenario = asvnav::testing::data("montecarlo-30s.yaml");

asvnav::testing::RunResult mc(const std::string& args) {
  return asvnav::testing::run("montecarlo --scenario " + kScenario +
                              " --no-figures --quiet --threads 2 " + args);
}
asvnav::testing::RunResult merge(const std::string& args) {
  return asvnav::testing::run("montecarlo-merge --no-figures --quiet " + args);
}
std::string tmp(const std::string& name) {
  std::string s = "mcshard_";
  return asvnav::testing::tmp_path(s.append(name));
}

// summary.json without its timing entries.
std::string summary_without_timing(const std::string& dir) {
  auto s = asvnav::testing::load_json(dir + "/summary.json");
  s.erase("wall_time_s");
  s.erase("timing");
  return s.dump();
}

// report.md up to its timing section (the last).
std::string report_without_timing(const std::string& dir) {
  const std::string r = read_file(dir + "/report.md");
  const auto t = r.find("## Timing");
  EXPECT_NE(t, std::string::npos);
  return r.substr(0, t);
}

// Every output of study folder `b` equals that of `a`, apart from the timing entries.
void expect_same_study(const std::string& a, const std::string& b) {
  EXPECT_EQ(summary_without_timing(a), summary_without_timing(b)) << a << " vs " << b;
  EXPECT_EQ(report_without_timing(a), report_without_timing(b));
  for (const char* f : {"config.used.yaml", "figures.json"})
    EXPECT_EQ(read_file(a + "/" + f), read_file(b + "/" + f)) << f;
  std::size_t csvs = 0;
  for (const auto& e : fs::directory_iterator(a + "/csv")) {
    const std::string name = e.path().filename().string();
    ASSERT_TRUE(fs::exists(b + "/csv/" + name)) << name;
    EXPECT_EQ(read_file(e.path().string()), read_file(b + "/csv/" + name)) << name;
    ++csvs;
  }
  EXPECT_GT(csvs, 5u);
  std::size_t csvs_b = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(b + "/csv"))
    ++csvs_b;
  EXPECT_EQ(csvs, csvs_b);
}

// Runs every shard of `n` of the study `args` into base_k and merges them into base/merged.
std::string sharded(const std::string& base, std::size_t n, const std::string& args) {
  std::string dirs;
  for (std::size_t k = 0; k < n; ++k) {
    const std::string d = base + "_" + std::to_string(k);
    const auto r =
        mc(args + " --shard " + std::to_string(k) + "/" + std::to_string(n) + " --out " + d);
    EXPECT_EQ(r.rc, 0) << r.err;
    EXPECT_TRUE(fs::exists(d + "/partial.bin"));
    dirs += " " + d;
  }
  const std::string out = base + "_merged";
  const auto r = merge(dirs + " --out " + out);
  EXPECT_EQ(r.rc, 0) << r.err;
  return out;
}

} // namespace

TEST(MonteCarloShardCli, ShardedStudiesEqualTheUnshardedOne) {
  const std::string args = "--runs 7 --seed 11";
  const std::string ref = tmp("ref");
  ASSERT_EQ(mc(args + " --out " + ref).rc, 0);
  for (std::size_t n : {1u, 3u, 7u}) {
    const std::string name = std::to_string(n) + "_shards";
    SCOPED_TRACE(name);
    expect_same_study(ref, sharded(tmp(name), n, args));
  }
  // The comparison can fail: another seed gives another summary.
  const std::string other = tmp("other");
  ASSERT_EQ(mc("--runs 7 --seed 12 --out " + other).rc, 0);
  EXPECT_NE(summary_without_timing(ref), summary_without_timing(other));
}

// More shards than runs: the shards past the last run are empty and the merge still works.
TEST(MonteCarloShardCli, EmptyShardsMerge) {
  const std::string args = "--runs 2 --seed 11";
  const std::string ref = tmp("ref2");
  ASSERT_EQ(mc(args + " --out " + ref).rc, 0);
  expect_same_study(ref, sharded(tmp("empty"), 3, args));
}

TEST(MonteCarloShardCli, MergeStopsOnMissingDuplicatedOrForeignShards) {
  const std::string a = tmp("a"), b = tmp("b"), c = tmp("c"), d = tmp("d"), e = tmp("e");
  ASSERT_EQ(mc("--runs 3 --seed 11 --shard 0/3 --out " + a).rc, 0);
  ASSERT_EQ(mc("--runs 3 --seed 11 --shard 2/3 --out " + b).rc, 0);
  ASSERT_EQ(mc("--runs 3 --seed 12 --shard 1/3 --out " + c).rc, 0); // another seed
  ASSERT_EQ(mc("--runs 3 --seed 11 --shard 1/2 --out " + d).rc, 0); // cut in two
  const std::string config = tmp("convergence.yaml");               // another configuration
  asvnav::testing::write(config, "evaluation:\n  convergence_time_s: 5.0\n");
  ASSERT_EQ(mc("--runs 3 --seed 11 --config " + config + " --shard 1/3 --out " + e).rc, 0);

  auto r = merge(a + " " + b + " --out " + tmp("m1"));
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("missing shard 1/3"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp("m1") + "/summary.json"));

  r = merge(a + " " + b + " " + a + " --out " + tmp("m2"));
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("are both shard 0/3"), std::string::npos) << r.err;

  for (const std::string& foreign : {c, e}) {
    r = merge(a + " " + foreign + " " + b + " --out " + tmp("m3"));
    EXPECT_EQ(r.rc, 2);
    EXPECT_NE(r.err.find("are shards of different studies"), std::string::npos) << r.err;
  }

  r = merge(a + " " + d + " --out " + tmp("m4"));
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("different numbers of shards"), std::string::npos) << r.err;

  r = merge(a + " " + tmp("nothing") + " --out " + tmp("m5"));
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("no partial.bin"), std::string::npos) << r.err;

  r = asvnav::testing::run("montecarlo --scenario " + kScenario + " --runs 3 --shard 3/3 --out " +
                           tmp("m6"));
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--shard '3/3' is not K/N"), std::string::npos) << r.err;
}

// A shard killed (SIGKILL) while it runs leaves no partial.bin: the merge names it as
// unfinished; run again, it gives the unsharded study.
TEST(MonteCarloShardCli, KilledShardRunAgainGivesTheSameMerge) {
  const std::string args = "--runs 6 --seed 11";
  const std::string ref = tmp("kref"), s0 = tmp("k0"), s1 = tmp("k1"), merged = tmp("kmerged");
  ASSERT_EQ(mc(args + " --out " + ref).rc, 0);
  ASSERT_EQ(mc(args + " --shard 0/2 --out " + s0).rc, 0);

  // Shard 1 in the background, killed once it has begun writing its partial result.
  const std::string pid_file = s1 + ".pid";
  std::string cmd = "'";
  cmd += ASVNAV_BIN;
  cmd += "' montecarlo --scenario " + kScenario + " --no-figures --quiet --threads 1 " + args +
         " --shard 1/2 --out " + s1 + " >/dev/null 2>&1 & echo $! >'" + pid_file + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const pid_t pid = std::stoi(read_file(pid_file));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(s1 + "/partial.bin.part") && !fs::exists(s1 + "/partial.bin") &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  // Until it is gone (or a zombie: state Z in /proc/PID/stat, not reaped by this test).
  const auto alive = [&] {
    std::string proc = "/proc/";
    proc += std::to_string(pid);
    const std::string stat = read_file(proc + "/stat");
    const auto paren = stat.rfind(')');
    return paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] != 'Z';
  };
  while (alive() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  fs::remove(pid_file);
  // Three 30 s runs on one thread take far longer than the 5 ms poll: killed before the end.
  ASSERT_FALSE(fs::exists(s1 + "/partial.bin"));

  auto r = merge(s0 + " " + s1 + " --out " + merged);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("the shard did not finish"), std::string::npos) << r.err;

  ASSERT_EQ(mc(args + " --shard 1/2 --out " + s1).rc, 0);
  r = merge(s1 + " " + s0 + " --out " + merged); // any order
  ASSERT_EQ(r.rc, 0) << r.err;
  expect_same_study(ref, merged);
}

// scripts/montecarlo-parallel with GNU parallel on this machine (':' is the local host): three
// shards as two local jobs, then the merge; equals the unsharded study.
TEST(MonteCarloShardCli, GnuParallelScriptOnLocalhost) {
  if (std::system("command -v parallel >/dev/null 2>&1") != 0)
    FAIL() << "GNU parallel is not installed (scripts/install-deps installs it)";
  const std::string args = "--runs 3 --seed 11";
  const std::string ref = tmp("pref"), out = tmp("parallel");
  ASSERT_EQ(mc(args + " --out " + ref).rc, 0);
  std::string cmd = "timeout 300 '";
  cmd += asvnav::testing::source("scripts/montecarlo-parallel");
  cmd += "' --asvnav '";
  cmd += ASVNAV_BIN;
  cmd += "' --hosts : --jobs 2 3 " + out + " -- --scenario " + kScenario +
         " --no-figures --quiet --threads 1 " + args + " >'" + out + ".log' 2>&1";
  const int rc = std::system(cmd.c_str());
  ASSERT_EQ(rc, 0) << read_file(out + ".log");
  fs::remove(out + ".log");
  expect_same_study(ref, out + "/study");
}

} // namespace montecarlo_shard_cli_test
