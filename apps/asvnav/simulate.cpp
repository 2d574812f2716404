// `asvnav simulate`: integrates the truth of a scenario (full 6-DOF model, RK4 at the scenario
// rate) and writes truth.csv, summary.json and config.used.yaml; with --raw also emulates the
// sensors from the full-rate truth and writes DIR/recording/ (docs/sensors.md, docs/cli.md).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "asvnav/core/rotation.h"
#include "asvnav/core/units.h"
#include "asvnav/io/output.h"
#include "asvnav/io/recording.h"
#include "asvnav/io/scenario_config.h"
#include "asvnav/io/sensor_config.h"
#include "asvnav/io/simulation_recording.h"
#include "asvnav/io/truth_csv.h"
#include "asvnav/io/vessel_config.h"
#include "asvnav/sim/sensor_emulator.h"
#include "asvnav/sim/truth.h"
#include "command.h"

namespace asvnav::app::simulate_command {
namespace {

using namespace asvnav;

struct Options {
  std::string scenario;
  std::string vessel;
  std::string out;
  std::optional<std::uint64_t> seed;
  double output_rate_hz = 200.0;
  bool raw = false;
  std::string stim300;
  std::string gnss;
};

/// Called with every truth sample at the integration rate (2 kHz by default), t = 0 first.
/// Outputs that need the full-rate truth (e.g. emulated raw sensor streams) register here.
using TruthHook = std::function<void(const sim::TruthSample&)>;

struct Maxima {
  double speed = 0.0, roll = 0.0, pitch = 0.0, heave = 0.0;
  void add(const sim::TruthSample& s) {
    speed = std::max(speed, s.nu.head<3>().norm());
    roll = std::max(roll, std::abs(s.eta(3)));
    pitch = std::max(pitch, std::abs(s.eta(4)));
    heave = std::max(heave, std::abs(s.eta(2)));
  }
};

int run(const Options& o) {
  const vessel::VesselParams p =
      o.vessel.empty() ? vessel::falcon360t_defaults() : io::load_vessel_file(o.vessel);
  sim::Scenario sc = io::load_scenario_file(o.scenario);
  if (o.seed)
    sc.seed = *o.seed;
  const std::int64_t dec = sim::decimation(sc.rate_hz, o.output_rate_hz);
  io::make_dir(o.out);

  YAML::Node used;
  used["command"] = "simulate";
  used["scenario_file"] = o.scenario;
  used["vessel_file"] = o.vessel.empty() ? std::string("(built-in falcon360t defaults)") : o.vessel;
  used["seed"] = static_cast<long long>(sc.seed);
  used["output_rate_hz"] = o.output_rate_hz;
  used["vessel"] = io::vessel_params_to_yaml(p);
  used["scenario"] = io::scenario_to_yaml(sc);
  std::optional<io::Stim300Config> stim;
  std::optional<io::GnssConfig> gnss;
  sim::SensorEmulatorOptions emulator_options;
  if (o.raw) {
    stim = o.stim300.empty() ? io::default_stim300_config() : io::load_stim300_config(o.stim300);
    gnss = o.gnss.empty() ? io::default_gnss_config() : io::load_gnss_config(o.gnss);
    emulator_options = io::simulation_emulator_options(*stim, *gnss, sc);
    used["raw"] = true;
    used["stim300_file"] = o.stim300.empty() ? std::string("(built-in defaults)") : o.stim300;
    used["gnss_file"] = o.gnss.empty() ? std::string("(built-in defaults)") : o.gnss;
    used["stim300"] = io::stim300_config_to_yaml(*stim);
    used["gnss"] = io::gnss_config_to_yaml(*gnss);
  }
  io::write_text(o.out + "/config.used.yaml", io::yaml_to_string(used));

  io::TruthCsvWriter csv(o.out + "/truth.csv");
  Maxima mx;
  std::vector<TruthHook> hooks;
  hooks.emplace_back([&](const sim::TruthSample& s) { mx.add(s); });

  // --raw: sensor emulation into a recording (device order = sim::RawDevice).
  std::unique_ptr<io::RecordingWriter> rec;
  std::unique_ptr<sim::SensorEmulator> emu;
  if (o.raw) {
    io::SimulationSources src;
    src.scenario_file = o.scenario;
    src.stim300_file = o.stim300;
    src.gnss_file = o.gnss;
    src.truth_file = "../truth.csv";
    src.truth_rate_hz = o.output_rate_hz;
    src.software_version = ASVNAV_VERSION;
    rec = std::make_unique<io::RecordingWriter>(o.out + "/recording",
                                                io::simulation_manifest(sc, emulator_options, src));
    emu = std::make_unique<sim::SensorEmulator>(
        emulator_options, sc.seed,
        [&rec](sim::RawDevice d, TimeNs t, std::span<const std::uint8_t> b) {
          rec->write(static_cast<std::size_t>(d), t, b);
        });
    hooks.emplace_back([&emu](const sim::TruthSample& s) { emu->on_truth(s); });
  }

  const auto t0 = std::chrono::steady_clock::now();
  sim::TruthSimulator simr(p, sc, sc.seed);
  for (auto& h : hooks)
    h(simr.current());
  csv.write(simr.current());
  while (!simr.done()) {
    const sim::TruthSample& s = simr.step();
    for (auto& h : hooks)
      h(s);
    if (simr.steps_done() % dec == 0)
      csv.write(s);
  }
  csv.close();
  if (rec)
    rec->close();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const sim::TruthSample& f = simr.current();
  io::Json j;
  j["scenario"] = sc.name;
  j["seed"] = sc.seed;
  j["duration_s"] = ns_to_s(f.t_ns);
  j["wall_time_s"] = wall;
  j["real_time_factor"] = wall > 0 ? ns_to_s(f.t_ns) / wall : 0.0;
  j["truth_rate_hz"] = sc.rate_hz;
  j["output_rate_hz"] = o.output_rate_hz;
  j["steps"] = simr.steps_done();
  j["max_speed_m_per_s"] = mx.speed;
  j["max_abs_roll_deg"] = rad2deg(mx.roll);
  j["max_abs_pitch_deg"] = rad2deg(mx.pitch);
  j["max_abs_heave_m"] = mx.heave;
  j["final_x_n_m"] = f.eta(0);
  j["final_y_n_m"] = f.eta(1);
  j["final_z_n_m"] = f.eta(2);
  j["final_heading_deg"] = rad2deg(core::wrap_angle(f.eta(5)));
  j["final_speed_m_per_s"] = f.nu.head<3>().norm();
  if (emu) {
    j["raw_imu_samples"] = emu->imu_samples();
    j["raw_gnss_epochs"] = emu->gnss_epochs();
    j["raw_encoder_samples"] = emu->encoder_samples();
    std::uint64_t bytes = 0;
    for (const auto& d : rec->manifest().devices)
      bytes += d.bytes;
    j["raw_bytes"] = bytes;
    j["recording_dir"] = o.out + "/recording";
  }
  io::write_json(o.out + "/summary.json", j);
  std::fprintf(stderr, "simulate: %.1f s of truth in %.3f s wall time -> %s\n", ns_to_s(f.t_ns),
               wall, o.out.c_str());
  return 0;
}

app::Registrar reg("simulate", "Integrate the vessel truth for a scenario (full 6-DOF model, RK4)",
                   [](CLI::App& sub) {
                     auto o = std::make_shared<Options>();
                     sub.add_option("--scenario", o->scenario, "scenario YAML file")->required();
                     sub.add_option("--vessel", o->vessel,
                                    "vessel YAML file (default: built-in Falcon 360T values, "
                                    "identical to config/vessels/falcon360t.yaml)");
                     sub.add_option("--seed", o->seed, "seed (overrides the scenario's)");
                     sub.add_option(
                         "--output-rate", o->output_rate_hz,
                         "truth.csv rate [Hz], must divide the truth rate (default 200)");
                     sub.add_option("--out", o->out, "output folder")->required();
                     sub.add_flag("--raw", o->raw,
                                  "also emulate the sensors and write DIR/recording/ "
                                  "(STIM300, NMEA, encoders; docs/cli.md)");
                     sub.add_option("--stim300", o->stim300,
                                    "STIM300 sensor file for --raw (default: built-in values of "
                                    "config/sensors/stim300.yaml)");
                     sub.add_option("--gnss", o->gnss,
                                    "GNSS sensor file for --raw (default: built-in values of "
                                    "config/sensors/mb-two.yaml)");
                     return [o] { return run(*o); };
                   });

} // namespace
} // namespace asvnav::app::simulate_command
