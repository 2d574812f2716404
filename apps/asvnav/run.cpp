// `asvnav run --config FILE [--device NAME=URI]... [--output FORMAT=URI[@RATE]]... [--record DIR]
// [--duration S]`: the onboard system (docs/live.md). Reads the devices live, records every byte,
// runs the estimation pipeline and feeds survey software; one status line a second on stderr.
// SIGINT and SIGTERM close the recording and exit 0.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "asvnav/core/error.h"
#include "asvnav/core/units.h"
#include "asvnav/device/live_system.h"
#include "asvnav/device/stim300_init.h"
#include "asvnav/io/filter_config.h"
#include "asvnav/io/output.h"
#include "asvnav/io/recording.h"
#include "asvnav/io/sensor_config.h"
#include "asvnav/io/vessel_config.h"
#include "asvnav/io/yaml_reader.h"
#include "command.h"

namespace asvnav::app::run_command {
namespace {

using namespace asvnav;

struct Options {
  std::string config;
  std::vector<std::string> devices; ///< NAME=URI
  std::vector<std::string> outputs; ///< FORMAT=URI[@RATE]
  std::string record;
  double duration_s = 0.0;
  bool stim300_init = false;
  std::string estimator; ///< empty: the live file's `estimator` key, else ekf
};

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}

struct DeviceRole {
  const char* name;
  nav::PipelineDevice role;
};
constexpr DeviceRole kRoles[] = {{"stim300", nav::PipelineDevice::kStim300},
                                 {"gnss", nav::PipelineDevice::kGnss},
                                 {"encoders", nav::PipelineDevice::kEncoders}};

std::optional<nav::PipelineDevice> role_of(const std::string& name) {
  for (const DeviceRole& r : kRoles)
    if (name == r.name)
      return r.role;
  return std::nullopt;
}

// A path in the config file, relative to the file's folder.
std::string relative_to(const std::string& file, const std::string& p) {
  if (p.empty() || p.front() == '/')
    return p;
  return (std::filesystem::path(file).parent_path() / p).string();
}

// "FORMAT=URI[@RATE]" -> output; the rate after the last '@' (default 10 Hz).
device::LiveOutput parse_output(const std::string& spec, const std::string& where) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos)
    throw UsageError(where + ": '" + spec + "' is not FORMAT=URI");
  device::LiveOutput o;
  const auto f = nav::output_format_from_name(spec.substr(0, eq));
  if (!f)
    throw ConfigError(where + ": unknown output format '" + spec.substr(0, eq) +
                      "' (nmea, tss1, em3000, jsonl)");
  o.format = *f;
  std::string uri = spec.substr(eq + 1);
  const auto at = uri.rfind('@');
  if (at != std::string::npos) {
    try {
      std::size_t used = 0;
      o.rate_hz = std::stod(uri.substr(at + 1), &used);
      if (used != uri.size() - at - 1)
        throw std::invalid_argument("");
    } catch (const std::exception&) {
      throw ConfigError(where + ": bad rate in '" + spec + "'");
    }
    uri.resize(at);
  }
  o.uri = device::parse_uri(uri);
  return o;
}

int run(const Options& o) {
  io::YamlMap m = io::YamlMap::load_file(o.config);
  const std::string vessel = relative_to(o.config, m.get_string("vessel_file", ""));
  const std::string stim_file = relative_to(o.config, m.get_string("stim300_file", ""));
  const std::string gnss_file = relative_to(o.config, m.get_string("gnss_file", ""));
  const std::string filter_file = relative_to(o.config, m.get_string("filter_file", ""));
  const std::string estimator = m.get_string("estimator", "ins");
  std::map<std::string, std::string> uris; // device name -> URI text, in role order
  if (auto d = m.get_map_optional("devices")) {
    for (const DeviceRole& r : kRoles) {
      const std::string u = d->get_string(r.name, "");
      if (!u.empty())
        uris[r.name] = u;
    }
    d->finish(); // an unknown device name
  }
  std::vector<device::LiveOutput> outputs;
  for (io::YamlMap& om :
       m.has("outputs") ? m.get_map_list("outputs") : std::vector<io::YamlMap>{}) {
    device::LiveOutput out =
        parse_output(om.get_string("format") + "=" + om.get_string("uri"), o.config);
    out.rate_hz = om.get_positive("rate_hz", 10.0);
    om.finish();
    outputs.push_back(out);
  }
  device::LiveOptions lo;
  lo.solution.monitoring_point_b_m = [&] {
    const std::vector<double> v = m.get_doubles("monitoring_point_b_m", 3, {0.0, 0.0, 0.0});
    return Vector3d(v[0], v[1], v[2]);
  }();
  if (auto h = m.get_map_optional("heave")) {
    auto& ho = lo.solution.heave;
    ho.corner_period_s = h->get_positive("corner_period_s", ho.corner_period_s);
    ho.crossover_period_s = h->get_positive("crossover_period_s", ho.crossover_period_s);
    ho.attitude_time_constant_s =
        h->get_positive("attitude_time_constant_s", ho.attitude_time_constant_s);
    h->finish();
  }
  lo.record_dir = m.get_string("record_dir", "");
  const bool stim300_init = m.get_bool("stim300_init", false) || o.stim300_init;
  m.finish();
  // The command line overrides or adds.
  for (const std::string& d : o.devices) {
    const auto eq = d.find('=');
    if (eq == std::string::npos)
      throw UsageError("--device '" + d + "' is not NAME=URI");
    uris[d.substr(0, eq)] = d.substr(eq + 1);
  }
  for (const std::string& s : o.outputs)
    outputs.push_back(parse_output(s, "--output"));
  if (!o.record.empty())
    lo.record_dir = o.record;
  lo.outputs = outputs;

  const io::Stim300Config stim =
      stim_file.empty() ? io::default_stim300_config() : io::load_stim300_config(stim_file);
  const io::GnssConfig gnss =
      gnss_file.empty() ? io::default_gnss_config() : io::load_gnss_config(gnss_file);
  lo.pipeline.stim300 = stim.driver;
  lo.pipeline.gnss = gnss.driver;
  io::FilterConfig fc = io::filter_defaults_from_sensors(stim, gnss);
  if (!filter_file.empty())
    fc = io::load_filter_config(filter_file, fc);
  lo.pipeline.ekf = fc.ekf;
  lo.pipeline.complementary = fc.complementary;
  lo.pipeline.ins = fc.ins;
  lo.pipeline.estimator = nav::estimator_from_name(o.estimator.empty() ? estimator : o.estimator);
  if (!vessel.empty())
    lo.pipeline.vessel = io::load_vessel_file(vessel);
  nav::check_lever_arm_owners(lo.pipeline);

  for (const auto& u : uris)
    if (!role_of(u.first))
      throw ConfigError("unknown device '" + u.first + "' (stim300, gnss, encoders)");
  for (const auto& [name, text] : uris) {
    const auto role = role_of(name);
    device::LiveDevice d;
    d.name = name;
    d.role = *role;
    d.uri = device::parse_uri(text);
    if (d.uri.kind == device::UriKind::kSerial && !std::filesystem::exists(d.uri.path))
      throw ConfigError("device '" + name + "': no serial port " + d.uri.path);
    d.protocol =
        *role == nav::PipelineDevice::kStim300
            ? io::stim300_protocol(static_cast<std::uint8_t>(stim.driver.protocol.datagram))
        : *role == nav::PipelineDevice::kGnss ? "nmea0183"
                                              : "asvnav-enc";
    lo.devices.push_back(d);
  }
  lo.software_version = ASVNAV_VERSION;
  // The STIM300's own configuration, checked and set in service mode before reading it.
  if (stim300_init) {
    const auto it = std::find_if(lo.devices.begin(), lo.devices.end(), [](const auto& d) {
      return d.role == nav::PipelineDevice::kStim300;
    });
    if (it == lo.devices.end())
      throw ConfigError("stim300_init: no stim300 device");
    device::Stim300Wanted w;
    w.datagram = stim.driver.protocol.datagram;
    w.gyro_unit = stim.driver.protocol.gyro_output == protocol::Stim300GyroOutput::AngularRate
                      ? protocol::Stim300GyroUnit::AngularRate
                      : protocol::Stim300GyroUnit::IncrementalAngle;
    const auto rate = protocol::stim300_sample_rate_from_hz(
        static_cast<int>(std::lround(stim.emulator.model.sample_rate_hz)));
    if (!rate)
      throw ConfigError("stim300_init: the sensor file's sample rate is not one the STIM300 has");
    w.sample_rate = *rate;
    w.lp_filters = stim.lp_filters;
    std::fprintf(stderr, "asvnav run: %s\n",
                 device::describe(device::initialise_stim300(it->uri, w)).c_str());
  }

  device::LiveSystem live(lo);
  g_stop = false;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  live.run([] { return g_stop.load(); }, o.duration_s,
           [&](const device::LiveStatus& s) {
             std::fprintf(stderr, "%s\n", device::status_line(s, lo.devices).c_str());
           });
  std::fprintf(stderr, "asvnav run: stopped after %llu epochs%s\n",
               static_cast<unsigned long long>(live.epochs()),
               lo.record_dir.empty() ? "" : (", recording in " + lo.record_dir).c_str());
  return 0;
}

app::Registrar reg("run", "Run the onboard system: live devices -> estimation -> survey outputs",
                   [](CLI::App& sub) {
                     auto o = std::make_shared<Options>();
                     sub.add_option("--config", o->config, "live configuration YAML")->required();
                     sub.add_option("--device", o->devices,
                                    "NAME=URI (stim300, gnss, encoders); overrides the config");
                     sub.add_option("--output", o->outputs,
                                    "FORMAT=URI[@RATE_HZ] (nmea, tss1, em3000, jsonl); adds");
                     sub.add_option("--record", o->record, "record every input byte here");
                     sub.add_option("--estimator", o->estimator,
                                    "navigation estimator: ins (default) or ekf");
                     sub.add_option("--duration", o->duration_s, "stop after S seconds")
                         ->check(CLI::NonNegativeNumber);
                     sub.add_flag("--stim300-init", o->stim300_init,
                                  "check and set the STIM300's configuration in service mode "
                                  "first (config key stim300_init)");
                     return [o] { return run(*o); };
                   });

} // namespace
} // namespace asvnav::app::run_command
