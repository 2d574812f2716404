// `asvnav emulate --scenario FILE --device stim300=URI --device gnss=URI [--device encoders=URI]
// [--speed X] [--duration S] [--seed N] [--unplug ...] [--garbage ...] [--gnss-fault ...]
// --out DIR` (docs/cli.md): plays the simulated vessel's raw sensor
// bytes at real time (or X times faster) into serial ports, pseudo-terminals (pty:PATH) or UDP,
// for `asvnav run` and for trials of survey software (docs/live.md). The STIM300 answers the
// service-mode commands a host sends on its device (sim::Stim300ServiceSession) and sends no
// datagrams while in service mode. Writes truth.csv (the
// columns of `asvnav simulate`; truth time 0 is the GNSS emulator's start_utc) and summary.json.
#include <time.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "asvnav/core/error.h"
#include "asvnav/core/random.h"
#include "asvnav/device/output.h"
#include "asvnav/device/posix_io.h"
#include "asvnav/device/uri.h"
#include "asvnav/io/output.h"
#include "asvnav/io/scenario_config.h"
#include "asvnav/io/sensor_config.h"
#include "asvnav/io/truth_csv.h"
#include "asvnav/io/vessel_config.h"
#include "asvnav/protocol/stim300_service.h"
#include "asvnav/sim/chunk_merger.h"
#include "asvnav/sim/nmea_faults.h"
#include "asvnav/sim/sensor_emulator.h"
#include "asvnav/sim/stim300_service_session.h"
#include "asvnav/sim/truth.h"
#include "command.h"

namespace asvnav::app::emulate_command {
namespace {

using namespace asvnav;

struct Options {
  std::string scenario, vessel, stim300, gnss, out;
  std::vector<std::string> devices; ///< NAME=URI
  std::vector<std::string> unplug;  ///< NAME@START_S+LENGTH_S
  std::vector<std::string>
      garbage; ///< NAME@P: each byte replaced by a random one with probability P
  std::vector<std::string> gnss_faults; ///< KIND@T (sim/nmea_faults.h)
  double speed = 1.0;
  double duration_s = 0.0; ///< 0: the scenario's
  std::optional<std::uint64_t> seed;
};

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}

constexpr const char* kDeviceNames[3] = {"stim300", "gnss", "encoders"}; // sim::RawDevice order

void sleep_until_ns(TimeNs t) {
  timespec ts{static_cast<time_t>(t / kNsPerS), static_cast<long>(t % kNsPerS)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

int run(const Options& o) {
  if (!(o.speed > 0.0 && o.speed <= 1000.0))
    throw UsageError("--speed must be in (0, 1000]");
  std::array<std::unique_ptr<device::Output>, 3> out;
  std::array<std::optional<device::DeviceUri>, 3> uris;
  struct Window {
    TimeNs start, end;
  };
  std::array<std::vector<Window>, 3> unplugged; // per device: the device is gone in these
  for (const std::string& d : o.devices) {
    const auto eq = d.find('=');
    if (eq == std::string::npos)
      throw UsageError("--device '" + d + "' is not NAME=URI");
    const std::string name = d.substr(0, eq);
    int k = -1;
    for (int i = 0; i < 3; ++i)
      if (name == kDeviceNames[i])
        k = i;
    if (k < 0)
      throw ConfigError("unknown device '" + name + "' (stim300, gnss, encoders)");
    if (out[k])
      throw ConfigError("device '" + name + "' given twice");
    uris[k] = device::parse_uri(d.substr(eq + 1));
    out[k] = std::make_unique<device::Output>(*uris[k]);
  }
  for (const std::string& u : o.unplug) {
    const auto at = u.find('@'), plus = u.find('+');
    int k = -1;
    for (int i = 0; i < 3 && at != std::string::npos; ++i)
      if (u.substr(0, at) == kDeviceNames[i])
        k = i;
    double a = 0, l = 0;
    if (k < 0 || plus == std::string::npos || plus < at ||
        std::sscanf(u.c_str() + at + 1, "%lf+%lf", &a, &l) != 2 || !(a >= 0) || !(l > 0))
      throw UsageError("--unplug '" + u + "' is not NAME@START_S+LENGTH_S");
    if (!out[k])
      throw UsageError("--unplug '" + u + "': no such --device");
    unplugged[k].push_back({s_to_ns(a), s_to_ns(a + l)});
  }
  std::array<double, 3> garbage_p{0.0, 0.0, 0.0};
  for (const std::string& g : o.garbage) {
    const auto at = g.find('@');
    int k = -1;
    for (int i = 0; i < 3 && at != std::string::npos; ++i)
      if (g.substr(0, at) == kDeviceNames[i])
        k = i;
    double p = -1;
    if (k < 0 || std::sscanf(g.c_str() + at + 1, "%lf", &p) != 1 || !(p >= 0 && p <= 1))
      throw UsageError("--garbage '" + g + "' is not NAME@P with P in [0, 1]");
    garbage_p[k] = p;
  }
  std::vector<sim::NmeaFault> faults;
  for (const std::string& f : o.gnss_faults)
    faults.push_back(sim::parse_nmea_fault(f));
  if (!faults.empty() && !out[1])
    throw UsageError("--gnss-fault without a gnss --device");
  sim::NmeaFaultInjector injector(std::move(faults));
  std::string faulty;
  core::RandomStream garbage_rng(0x47415242ULL); // "GARB": the corruption is reproducible
  std::uint64_t corrupted[3] = {0, 0, 0};
  std::vector<std::uint8_t> bad;
  if (!out[0] && !out[1] && !out[2])
    throw UsageError("no --device given");
  const vessel::VesselParams p =
      o.vessel.empty() ? vessel::falcon360t_defaults() : io::load_vessel_file(o.vessel);
  sim::Scenario sc = io::load_scenario_file(o.scenario);
  if (o.seed)
    sc.seed = *o.seed;
  if (o.duration_s > 0.0)
    sc.duration_s = std::min(sc.duration_s, o.duration_s);
  const io::Stim300Config stim =
      o.stim300.empty() ? io::default_stim300_config() : io::load_stim300_config(o.stim300);
  const io::GnssConfig gnss =
      o.gnss.empty() ? io::default_gnss_config() : io::load_gnss_config(o.gnss);
  sim::SensorEmulatorOptions base;
  base.stim300 = stim.emulator;
  base.gnss = gnss.emulator;
  base.encoders.helm_gain = 1.0;
  const sim::SensorEmulatorOptions eo = sim::scenario_emulator_options(base, sc);
  io::make_dir(o.out);

  sim::ChunkMerger merger;
  sim::SensorEmulator emu(
      eo, sc.seed,
      [&](sim::RawDevice d, TimeNs t, std::span<const std::uint8_t> b) { merger.add(d, t, b); });
  sim::TruthSimulator truth(p, sc, sc.seed);
  io::TruthCsvWriter csv(o.out + "/truth.csv");
  const std::int64_t dec = sim::decimation(sc.rate_hz, 200.0);
  std::uint64_t chunks[3] = {0, 0, 0}, bytes[3] = {0, 0, 0}, lost[3] = {0, 0, 0};
  // The STIM300's configuration as its service mode lists it.
  protocol::Stim300DeviceConfig dev;
  dev.serial_number = "EMULATED";
  dev.firmware = "ASVNAV EMULATOR";
  dev.datagram = eo.stim300.protocol.datagram;
  dev.gyro_unit = eo.stim300.protocol.gyro_output == protocol::Stim300GyroOutput::AngularRate
                      ? protocol::Stim300GyroUnit::AngularRate
                      : protocol::Stim300GyroUnit::IncrementalAngle;
  dev.sample_rate = protocol::stim300_sample_rate_from_hz(
                        static_cast<int>(std::lround(eo.stim300.model.sample_rate_hz)))
                        .value_or(protocol::Stim300SampleRate::Hz2000);
  sim::Stim300ServiceSession service(dev);
  std::uint64_t service_answers = 0;
  const TimeNs start = device::now_ns();
  const auto play = [&](sim::RawDevice d, TimeNs t, std::span<const std::uint8_t> b) {
    const auto k = static_cast<std::size_t>(d);
    if (!uris[k])
      return;
    sleep_until_ns(start + static_cast<TimeNs>(static_cast<double>(t) / o.speed));
    // Unplugged: the device is closed (a pty's link removed) and its bytes are lost; plugged
    // in again, it is opened anew.
    const bool gone = std::any_of(unplugged[k].begin(), unplugged[k].end(),
                                  [t](const Window& w) { return t >= w.start && t < w.end; });
    if (gone) {
      out[k].reset();
      ++lost[k];
      return;
    }
    if (!out[k])
      out[k] = std::make_unique<device::Output>(*uris[k]);
    if (d == sim::RawDevice::kStim300) {
      std::uint8_t in[256];
      if (const std::size_t n = out[k]->read_some(in); n > 0) {
        const std::string answer =
            service.on_bytes(std::string_view(reinterpret_cast<const char*>(in), n));
        if (!answer.empty()) {
          out[k]->write(answer);
          ++service_answers;
        }
      }
      if (service.in_service_mode())
        return; // no datagrams in service mode
    }
    if (d == sim::RawDevice::kGnss) { // the receiver's faults (sentences changed whole)
      faulty.assign(reinterpret_cast<const char*>(b.data()), b.size());
      if (injector.apply(t, faulty) > 0)
        b = std::span(reinterpret_cast<const std::uint8_t*>(faulty.data()), faulty.size());
    }
    if (garbage_p[k] > 0.0) { // bytes replaced on the line: CRC and checksum failures
      bad.assign(b.begin(), b.end());
      for (std::uint8_t& x : bad)
        if (garbage_rng.uniform() < garbage_p[k]) {
          x = static_cast<std::uint8_t>(x ^ (1 + garbage_rng.next_u64() % 255));
          ++corrupted[k];
        }
      out[k]->write(bad);
    } else {
      out[k]->write(b);
    }
    ++chunks[k];
    bytes[k] += b.size();
  };
  g_stop = false;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  emu.on_truth(truth.current());
  csv.write(truth.current());
  while (!truth.done() && !g_stop) {
    const sim::TruthSample& s = truth.step();
    emu.on_truth(s);
    if (truth.steps_done() % dec == 0)
      csv.write(s);
    merger.release(s.t_ns + truth.dt_ns(), play);
  }
  if (!g_stop)
    merger.release(std::numeric_limits<TimeNs>::max(), play);
  csv.close();

  io::Json j;
  j["scenario"] = sc.name;
  j["seed"] = sc.seed;
  j["speed"] = o.speed;
  j["duration_s"] = ns_to_s(truth.current().t_ns);
  j["start_utc"] = sim::format_utc_iso8601(eo.gnss.start_utc_unix_ns);
  j["origin_lat_deg"] = eo.gnss.origin_lat_deg;
  j["origin_lon_deg"] = eo.gnss.origin_lon_deg;
  j["origin_h_ellipsoid_m"] = eo.gnss.origin_alt_msl_m + eo.gnss.geoid_separation_m;
  j["stopped_by_signal"] = g_stop.load();
  j["stim300_service_answers"] = service_answers;
  j["gnss_fault_sentences"] = injector.changed();
  for (int k = 0; k < 3; ++k) {
    if (!uris[k])
      continue;
    const device::OutputStats st = out[k] ? out[k]->stats() : device::OutputStats{};
    j["devices"][kDeviceNames[k]] = io::Json{{"uri", uris[k]->text},
                                             {"chunks", chunks[k]},
                                             {"bytes", bytes[k]},
                                             {"chunks_unplugged", lost[k]},
                                             {"bytes_corrupted", corrupted[k]},
                                             {"dropped_messages", st.dropped_messages},
                                             {"write_errors", st.write_errors}};
  }
  io::write_json(o.out + "/summary.json", j);
  return 0;
}

app::Registrar
    reg("emulate", "Play a simulated vessel's raw sensor bytes at real time into devices",
        [](CLI::App& sub) {
          auto o = std::make_shared<Options>();
          sub.add_option("--scenario", o->scenario, "scenario YAML file")->required();
          sub.add_option("--device", o->devices,
                         "NAME=URI (stim300, gnss, encoders): serial:PATH?baud=N, "
                         "pty:PATH, udp://HOST:PORT")
              ->required();
          sub.add_option("--garbage", o->garbage,
                         "NAME@P: each byte sent replaced by a random one with probability P");
          sub.add_option("--gnss-fault", o->gnss_faults,
                         "KIND@T: from T seconds on, one receiver epoch with a fix 10 m off "
                         "(position), a heading 20 deg off (heading) or the time 1 h ahead "
                         "(time)");
          sub.add_option("--unplug", o->unplug,
                         "NAME@START_S+LENGTH_S: the device is gone (closed, a pty's link "
                         "removed) for LENGTH_S seconds from START_S");
          sub.add_option("--speed", o->speed, "play X times faster (default 1)");
          sub.add_option("--duration", o->duration_s, "stop after S seconds of the scenario")
              ->check(CLI::NonNegativeNumber);
          sub.add_option("--seed", o->seed, "seed (overrides the scenario's)");
          sub.add_option("--vessel", o->vessel, "vessel YAML file");
          sub.add_option("--stim300", o->stim300, "STIM300 sensor file");
          sub.add_option("--gnss", o->gnss, "GNSS sensor file");
          sub.add_option("--out", o->out, "output folder")->required();
          return [o] { return run(*o); };
        });

} // namespace
} // namespace asvnav::app::emulate_command
