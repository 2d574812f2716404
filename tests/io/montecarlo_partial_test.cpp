// The partial result of a Monte Carlo shard (io/montecarlo_partial.h): the header and every run
// record come back bit for bit (NaN, -0, infinities included), and a truncated, unfinished or
// foreign file is refused with a FileError.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <unistd.h>
#include <vector>

#include "asvnav/core/error.h"
#include "asvnav/core/types.h"
#include "asvnav/io/montecarlo_partial.h"

using namespace asvnav;
namespace fs = std::filesystem;

namespace {

std::string partial_test_dir(const std::string& name) {
  const auto p = fs::temp_directory_path() /
                 ("asvnav_partial_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

io::PartialHeader partial_header(std::size_t index, std::size_t count, std::size_t runs) {
  io::PartialHeader h;
  h.shard.fingerprint = 0x0123456789abcdefull;
  h.shard.shard = {index, count};
  h.shard.runs = runs;
  h.shard.epochs = 3;
  h.shard.study.eval_rate_hz = 5.0;
  h.shard.study.convergence_time_s = 0.2;
  h.shard.study.geometry.depth_m = 12.5;
  h.shard.study.limits.thu95_m = 0.7;
  h.shard.study.consistency_confidence = 0.99;
  h.shard.study.gnss_outages = {sim::TimeWindow{0.1, 0.3}};
  h.shard.study.estimators = {std::string("ekf"), std::string("ins")};
  h.shard.study.verdict_estimator = "ins";
  h.scenario_name = "s";
  h.scenario_file = "/x/s.yaml";
  h.duration_s = 0.4;
  h.seed = 99;
  h.config_used_yaml = "runs: 5\n";
  return h;
}

// A record of 3 epochs, 2 estimators, with the values that text formats lose.
eval::RunRecord run_record(double v) {
  eval::RunRecord r;
  r.allocate(3, 2);
  const double nan_payload = std::bit_cast<double>(0x7ff8000000001234ull);
  for (std::size_t i = 0; i < r.estimators[0].err.size(); ++i)
    r.estimators[0].err[i] = v + 0.1 * static_cast<double>(i);
  r.estimators[0].err[1] = -0.0;
  r.estimators[0].err[2] = nan_payload;
  r.estimators[1].sigma[0] = std::numeric_limits<double>::infinity();
  r.estimators[1].has_nis = false;
  r.estimators[0].nis_count[2] = {1, 0, 4000000000u};
  r.estimators[0].nis_sum[2] = {0.5, kNaN, 7.25};
  r.cf_err[4] = std::nextafter(1.0, 2.0);
  r.raw_err[0] = -1e-310; // subnormal
  r.residuals.push_back({"gnss_heading", "rad", 5.0, {1.0, -2.0}});
  r.timing.run_cpu_s = 0.25;
  r.counters = {{"gnss_rejected", 3.0}};
  r.truth_record = {{"mass_kg", 401.5}};
  return r;
}

// Byte-wise equality of doubles (NaN payloads and the sign of zero included).
void expect_same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a[i]), std::bit_cast<std::uint64_t>(b[i])) << i;
}

void expect_same_record(const eval::RunRecord& a, const eval::RunRecord& b) {
  EXPECT_EQ(a.epochs, b.epochs);
  ASSERT_EQ(a.estimators.size(), b.estimators.size());
  for (std::size_t e = 0; e < a.estimators.size(); ++e) {
    const auto &x = a.estimators[e], &y = b.estimators[e];
    expect_same_bits(x.err, y.err);
    expect_same_bits(x.sigma, y.sigma);
    expect_same_bits(x.cov_xy, y.cov_xy);
    for (int k = 0; k < eval::kNeesBlocks; ++k)
      expect_same_bits(x.nees[k], y.nees[k]);
    for (int c = 0; c < eval::kNisChannels; ++c) {
      expect_same_bits(x.nis_sum[c], y.nis_sum[c]);
      EXPECT_EQ(x.nis_count[c], y.nis_count[c]);
    }
    EXPECT_EQ(x.has_nis, y.has_nis);
  }
  expect_same_bits(a.cf_err, b.cf_err);
  expect_same_bits(a.raw_err, b.raw_err);
  EXPECT_EQ(a.nis_dim, b.nis_dim);
  ASSERT_EQ(a.residuals.size(), b.residuals.size());
  for (std::size_t i = 0; i < a.residuals.size(); ++i) {
    EXPECT_EQ(a.residuals[i].name, b.residuals[i].name);
    EXPECT_EQ(a.residuals[i].unit, b.residuals[i].unit);
    EXPECT_EQ(a.residuals[i].rate_hz, b.residuals[i].rate_hz);
    expect_same_bits(a.residuals[i].values, b.residuals[i].values);
  }
  EXPECT_EQ(a.timing.run_cpu_s, b.timing.run_cpu_s);
  EXPECT_EQ(a.counters, b.counters);
  EXPECT_EQ(a.truth_record, b.truth_record);
}

} // namespace

TEST(MonteCarloPartial, HeaderAndRunsComeBackBitForBit) {
  const std::string dir = partial_test_dir("roundtrip");
  const io::PartialHeader h = partial_header(1, 2, 5); // runs 1 and 3
  {
    io::PartialWriter w(dir, h);
    w.add(1, run_record(1.0));
    EXPECT_FALSE(fs::exists(dir + "/partial.bin")); // not before the end
    w.add(3, run_record(3.0));
    const std::uint64_t bytes = w.finish();
    EXPECT_EQ(bytes, fs::file_size(dir + "/partial.bin"));
    EXPECT_EQ(bytes, w.header_bytes() + w.run_bytes() + 24);
  }
  EXPECT_FALSE(fs::exists(dir + "/partial.bin.part"));
  io::PartialReader r(dir);
  const io::PartialHeader& g = r.header();
  EXPECT_EQ(g.shard.fingerprint, h.shard.fingerprint);
  EXPECT_EQ(g.shard.shard.index, 1u);
  EXPECT_EQ(g.shard.shard.count, 2u);
  EXPECT_EQ(g.shard.runs, 5u);
  EXPECT_EQ(g.shard.epochs, 3u);
  EXPECT_EQ(g.shard.study.eval_rate_hz, 5.0);
  EXPECT_EQ(g.shard.study.convergence_time_s, 0.2);
  EXPECT_EQ(g.shard.study.geometry.depth_m, 12.5);
  EXPECT_EQ(g.shard.study.geometry.swath_angle_rad, h.shard.study.geometry.swath_angle_rad);
  EXPECT_EQ(g.shard.study.limits.thu95_m, 0.7);
  EXPECT_EQ(g.shard.study.consistency_confidence, 0.99);
  ASSERT_EQ(g.shard.study.gnss_outages.size(), 1u);
  EXPECT_EQ(g.shard.study.gnss_outages[0].end_s, 0.3);
  EXPECT_EQ(g.shard.study.estimators, h.shard.study.estimators);
  EXPECT_EQ(g.shard.study.verdict_estimator, "ins");
  EXPECT_EQ(g.scenario_file, "/x/s.yaml");
  EXPECT_EQ(g.seed, 99u);
  EXPECT_EQ(g.config_used_yaml, "runs: 5\n");
  expect_same_record(r.next(1), run_record(1.0));
  expect_same_record(r.next(3), run_record(3.0));
  fs::remove_all(dir);
}

TEST(MonteCarloPartial, RunsAreReadInTheirOrderOnly) {
  const std::string dir = partial_test_dir("order");
  io::PartialWriter w(dir, partial_header(0, 1, 2));
  w.add(0, run_record(0.0));
  w.add(1, run_record(1.0));
  w.finish();
  io::PartialReader r(dir);
  EXPECT_THROW(r.next(1), FileError); // run 0 comes first
  fs::remove_all(dir);
}

TEST(MonteCarloPartial, UnfinishedTruncatedOrForeignFilesAreRefused) {
  const std::string dir = partial_test_dir("bad");
  {
    io::PartialWriter w(dir, partial_header(0, 1, 2));
    w.add(0, run_record(0.0));
    // Destroyed without finish(), as when the shard fails: no partial.bin.
  }
  EXPECT_FALSE(fs::exists(dir + "/partial.bin"));
  EXPECT_FALSE(fs::exists(dir + "/partial.bin.part"));
  EXPECT_THROW(io::PartialReader{dir}, FileError);

  // A file with fewer runs than its shard has (its trailer counts 1 of 2).
  {
    io::PartialWriter w(dir, partial_header(0, 1, 2));
    w.add(0, run_record(0.0));
    w.finish();
  }
  try {
    io::PartialReader r(dir);
    FAIL() << "an incomplete partial result was read";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("incomplete"), std::string::npos) << e.what();
  }
  // Cut short (a copy that broke off).
  {
    io::PartialWriter w(dir, partial_header(0, 1, 1));
    w.add(0, run_record(0.0));
    w.finish();
  }
  fs::resize_file(dir + "/partial.bin", fs::file_size(dir + "/partial.bin") - 100);
  EXPECT_THROW(io::PartialReader{dir}, FileError);
  // Not a partial result.
  std::ofstream(dir + "/partial.bin") << "runs: 5\n";
  EXPECT_THROW(io::PartialReader{dir}, FileError);
  fs::remove_all(dir);
}

TEST(MonteCarloPartial, Fnv1a64OfKnownTexts) {
  // Test vectors of the FNV reference (http://www.isthe.com/chongo/tech/comp/fnv/).
  EXPECT_EQ(io::fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(io::fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(io::fnv1a64("foobar"), 0x85944171f73967e8ull);
}
