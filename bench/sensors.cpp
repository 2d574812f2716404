// Driver-side processing throughput: 2 kHz -> 200 Hz averaging (target >= 50 M samples/s;
// docs/performance.md), plus the whole STIM300 driver (framing, decoding, averaging,
// compensation) and GNSS epoch assembly for reference. Run: build/release/bench/bench_sensors
// --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "asvnav/core/random.h"
#include "asvnav/protocol/nmea.h"
#include "asvnav/protocol/stim300.h"
#include "asvnav/sensors/gnss_driver.h"
#include "asvnav/sensors/imu_averager.h"
#include "asvnav/sensors/stim300_driver.h"

using namespace asvnav;
using namespace asvnav::sensors;

namespace {

std::vector<ImuRawSample> make_raw(std::size_t n) {
  core::RandomStream rng(1);
  std::vector<ImuRawSample> v(n);
  for (std::size_t k = 0; k < n; ++k) {
    auto& s = v[k];
    s.t_ns = static_cast<TimeNs>(k) * 500'000;
    s.counter = static_cast<std::uint8_t>(k);
    s.gyro_b = Vector3d(rng.normal(), rng.normal(), rng.normal()) * 1e-3;
    s.accel_b = Vector3d(rng.normal(), rng.normal(), -9.81);
    s.incl_b = Vector3d(0.01, -0.02, -9.81);
    s.valid = (k % 997) != 0; // a few invalid samples
  }
  return v;
}

void BM_ImuAveraging(benchmark::State& st) {
  const auto raw = make_raw(1 << 20);
  ImuAverager a;
  ImuAverage out[2];
  double sink = 0;
  for (auto _ : st) {
    for (const auto& s : raw) {
      const int n = a.push(s, out);
      if (n)
        sink += out[0].gyro_b.x();
    }
    benchmark::DoNotOptimize(sink);
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * raw.size()));
}
BENCHMARK(BM_ImuAveraging)->Unit(benchmark::kMillisecond);

void BM_Stim300DriverBytes(benchmark::State& st) {
  Stim300DriverOptions o;
  std::vector<std::uint8_t> bytes;
  const std::size_t n = 1 << 16;
  for (std::size_t k = 0; k < n; ++k) {
    protocol::Stim300Sample s;
    s.gyro = Vector3d(0.01, 0.02, 0.03);
    s.acc = Vector3d(0.1, 0.2, -9.8);
    s.incl = Vector3d(0.0, 0.0, -9.8);
    s.counter = static_cast<std::uint8_t>(k);
    const auto d = protocol::encode_stim300(s, o.protocol);
    bytes.insert(bytes.end(), d.begin(), d.end());
  }
  double sink = 0;
  for (auto _ : st) {
    Stim300Driver d(o);
    TimeNs t = 0;
    for (std::size_t off = 0; off < bytes.size(); off += 4096) {
      const std::size_t len = std::min<std::size_t>(4096, bytes.size() - off);
      d.feed(std::span(bytes.data() + off, len), t += 2'000'000,
             [&](const ImuSample& a, const InclinometerSample& b) {
               sink += a.gyro_b.x() + b.roll_rad;
             });
    }
    benchmark::DoNotOptimize(sink);
  }
  st.SetBytesProcessed(static_cast<std::int64_t>(st.iterations() * bytes.size()));
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * n));
}
BENCHMARK(BM_Stim300DriverBytes)->Unit(benchmark::kMillisecond);

void BM_GnssEpochAssembly(benchmark::State& st) {
  std::string text;
  for (int k = 0; k < 2000; ++k) {
    protocol::Gga g;
    g.talker = protocol::make_talker("GN");
    g.time_utc_s = 36000 + 0.2 * k;
    g.lat_deg = 57.05 + 1e-7 * k;
    g.lon_deg = 9.92;
    g.quality = 4;
    g.satellites = 14;
    g.hdop = 0.8;
    g.alt_msl_m = 1.0;
    g.geoid_sep_m = 40.0;
    protocol::Rmc r;
    r.talker = g.talker;
    r.time_utc_s = g.time_utc_s;
    r.status = 'A';
    r.lat_deg = g.lat_deg;
    r.lon_deg = g.lon_deg;
    r.speed_m_per_s = 1.0;
    r.course_deg = 45.0;
    r.date = protocol::NmeaDate{2026, 6, 1};
    protocol::Hdt h;
    h.talker = g.talker;
    h.heading_deg = 45.0;
    text += protocol::encode_nmea(g) + protocol::encode_nmea(r) + protocol::encode_nmea(h);
  }
  std::size_t epochs = 0;
  for (auto _ : st) {
    GnssDriver d;
    d.feed(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), 0,
           [&](const GnssSample&) { ++epochs; });
    benchmark::DoNotOptimize(epochs);
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * 2000));
}
BENCHMARK(BM_GnssEpochAssembly)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
