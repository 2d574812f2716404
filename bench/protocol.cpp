// Throughput of the byte codecs (docs/performance.md): STIM300 framing + decoding in MB/s
// (target >= 400 MB/s on one core: a 24 h, 2 kHz log of 6.6 GB in < 20 s) and NMEA assembly +
// parsing in sentences/s (target >= 1 M/s). Run: make bench, or
//   build/release/bench/bench_protocol --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "asvnav/core/random.h"
#include "asvnav/protocol/crc32.h"
#include "asvnav/protocol/nmea.h"
#include "asvnav/protocol/stim300_framer.h"

using namespace asvnav;
using namespace asvnav::protocol;

namespace {

std::vector<std::uint8_t> stim_stream(const Stim300Config& cfg, std::size_t n) {
  core::RandomStream rng(1, 0);
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i < n; ++i) {
    Stim300Sample s;
    s.gyro = Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    s.acc = Eigen::Vector3d(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-15, -5));
    s.incl = s.acc;
    s.counter = static_cast<std::uint8_t>(i);
    const auto d = encode_stim300(s, cfg);
    out.insert(out.end(), d.begin(), d.end());
  }
  return out;
}

// Framing + full decoding of a clean 0x93 stream fed in serial-port sized chunks.
void BM_Stim300FrameDecode(benchmark::State& state) {
  const Stim300Config cfg{};
  const auto bytes = stim_stream(cfg, 1 << 15); // ~1.2 MB
  const auto chunk = static_cast<std::size_t>(state.range(0));
  Stim300Framer framer(cfg);
  double sink = 0.0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < bytes.size(); i += chunk) {
      const std::size_t n = std::min(chunk, bytes.size() - i);
      framer.feed({bytes.data() + i, n}, 0,
                  [&sink](const Stim300Sample& s) { sink += s.gyro.x(); });
    }
  }
  benchmark::DoNotOptimize(sink);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
  state.counters["frames_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * (1 << 15), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Stim300FrameDecode)->Arg(64)->Arg(4096)->Arg(65536);

// The same with 0.1 % corrupted bytes (resynchronisation cost).
void BM_Stim300FrameDecodeCorrupted(benchmark::State& state) {
  const Stim300Config cfg{};
  auto bytes = stim_stream(cfg, 1 << 15);
  core::RandomStream rng(2, 0);
  for (auto& b : bytes)
    if (rng.uniform() < 0.001)
      b ^= 0x5A;
  Stim300Framer framer(cfg);
  double sink = 0.0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < bytes.size(); i += 4096) {
      const std::size_t n = std::min<std::size_t>(4096, bytes.size() - i);
      framer.feed({bytes.data() + i, n}, 0,
                  [&sink](const Stim300Sample& s) { sink += s.gyro.x(); });
    }
  }
  benchmark::DoNotOptimize(sink);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
}
BENCHMARK(BM_Stim300FrameDecodeCorrupted);

void BM_Crc32Mpeg2(benchmark::State& state) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(state.range(0)), 0xA5);
  for (auto _ : state)
    benchmark::DoNotOptimize(crc32_mpeg2(buf));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * buf.size()));
}
BENCHMARK(BM_Crc32Mpeg2)->Arg(36)->Arg(4096);

// The simulator's 5 Hz mix: GGA + RMC + HDT + GST (+ PTNL,AVR), as one byte stream.
void BM_NmeaDecode(benchmark::State& state) {
  core::RandomStream rng(3, 0);
  std::string stream;
  std::size_t sentences = 0;
  for (int i = 0; i < 2000; ++i) {
    const double t = 43200.0 + 0.2 * i;
    Gga g;
    g.talker = make_talker("GN");
    g.time_utc_s = t;
    g.lat_deg = 57.0 + rng.uniform(0, 0.01);
    g.lon_deg = 9.9 + rng.uniform(0, 0.01);
    g.quality = 4;
    g.satellites = 18;
    g.hdop = 0.7;
    g.alt_msl_m = 2.5;
    g.geoid_sep_m = 41.2;
    g.dgps_age_s = 1.0;
    g.dgps_station = 1;
    Rmc r;
    r.talker = make_talker("GN");
    r.time_utc_s = t;
    r.status = 'A';
    r.lat_deg = g.lat_deg;
    r.lon_deg = g.lon_deg;
    r.speed_m_per_s = 1.5;
    r.course_deg = 123.4;
    r.date = NmeaDate{2026, 12, 13};
    r.mode = 'R';
    Hdt h;
    h.talker = make_talker("GN");
    h.heading_deg = rng.uniform(0, 360);
    Gst s;
    s.talker = make_talker("GN");
    s.time_utc_s = t;
    s.rms_m = s.sigma_major_m = s.sigma_minor_m = s.sigma_lat_m = s.sigma_lon_m = 0.02;
    s.orientation_deg = 10.0;
    s.sigma_alt_m = 0.04;
    PtnlAvr a;
    a.time_utc_s = t;
    a.yaw_deg = h.heading_deg;
    a.tilt_deg = 0.5;
    a.range_m = 1.2;
    a.quality = 3;
    a.pdop = 1.4;
    a.satellites = 16;
    for (const NmeaSentence& x :
         {NmeaSentence(g), NmeaSentence(r), NmeaSentence(h), NmeaSentence(s), NmeaSentence(a)}) {
      stream += encode_nmea(x);
      ++sentences;
    }
  }
  NmeaDecoder dec;
  std::size_t n_ok = 0;
  const auto* p = reinterpret_cast<const std::uint8_t*>(stream.data());
  for (auto _ : state) {
    for (std::size_t i = 0; i < stream.size(); i += 4096) {
      const std::size_t n = std::min<std::size_t>(4096, stream.size() - i);
      dec.feed({p + i, n}, 0, [&n_ok](const NmeaRecord&) { ++n_ok; });
    }
  }
  benchmark::DoNotOptimize(n_ok);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * sentences));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * stream.size()));
}
BENCHMARK(BM_NmeaDecode);

void BM_NmeaEncodeGga(benchmark::State& state) {
  Gga g;
  g.talker = make_talker("GN");
  g.time_utc_s = 43200.0;
  g.lat_deg = 57.01;
  g.lon_deg = 9.91;
  g.quality = 4;
  g.satellites = 18;
  g.hdop = 0.7;
  g.alt_msl_m = 2.5;
  g.geoid_sep_m = 41.2;
  const NmeaSentence s = g;
  for (auto _ : state)
    benchmark::DoNotOptimize(encode_nmea(s));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_NmeaEncodeGga);

} // namespace

BENCHMARK_MAIN();
