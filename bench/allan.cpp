// Allan deviation throughput (docs/performance.md; target: 24 h at 2 kHz = 172.8 M samples per
// channel, 9 STIM300 channels, <= 2 min and <= 2 GB on 2 cores).
//
// The 24 h case streams generated data: each worker generates its channel (white noise plus a
// rate random walk, seeded per channel) into a float vector, computes the octave curve and
// frees it, exactly as `asvnav allan` does with a recording's channel files, so peak memory is
// two channels (2 x 691 MB). Generation time is reported separately (counter gen_s).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <cmath>

#include "asvnav/analysis/allan.h"
#include "asvnav/core/random.h"

using namespace asvnav;

namespace {

std::vector<float> generate(std::size_t n, std::uint64_t channel) {
  core::RandomStream rs(42, channel);
  std::vector<float> y(n);
  double rw = 0.0;
  for (auto& v : y) {
    rw += 1e-6 * rs.normal();
    v = static_cast<float>(1e-3 * rs.normal() + rw);
  }
  return y;
}

double max_rss_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

void BM_AllanOctaveOneChannel(benchmark::State& st) {
  const auto n = static_cast<std::size_t>(st.range(0));
  const auto y = generate(n, 0);
  analysis::AllanOptions o;
  o.tau0_s = 0.0005;
  for (auto _ : st) {
    auto pts = analysis::allan_deviation(std::span<const float>(y), o);
    benchmark::DoNotOptimize(pts.data());
  }
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(n));
}
BENCHMARK(BM_AllanOctaveOneChannel)->Arg(1 << 22)->Unit(benchmark::kMillisecond);

void BM_Allan24h9Channels2Threads(benchmark::State& st) {
  const std::size_t n = 24ull * 3600ull * 2000ull;
  analysis::AllanOptions o;
  o.tau0_s = 0.0005;
  for (auto _ : st) {
    std::atomic<long long> gen_ns{0};
    auto load = [&](std::size_t k) {
      const auto t0 = std::chrono::steady_clock::now();
      auto y = generate(n, k);
      gen_ns += std::chrono::duration_cast<std::chrono::nanoseconds>(
                    std::chrono::steady_clock::now() - t0)
                    .count();
      return y;
    };
    auto res = analysis::allan_deviation_parallel(9, load, o, 2);
    benchmark::DoNotOptimize(res.data());
    st.counters["gen_cpu_s"] = static_cast<double>(gen_ns.load()) * 1e-9;
  }
  st.counters["max_rss_MB"] = max_rss_mb();
}
BENCHMARK(BM_Allan24h9Channels2Threads)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

} // namespace

BENCHMARK_MAIN();
