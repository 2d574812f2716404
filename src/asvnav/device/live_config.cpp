#include "asvnav/device/live_config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "asvnav/core/error.h"
#include "asvnav/io/filter_config.h"
#include "asvnav/io/recording.h"
#include "asvnav/io/vessel_config.h"
#include "asvnav/io/yaml_reader.h"

namespace asvnav::device {

namespace {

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

} // namespace

LiveOutput parse_live_output(const std::string& spec, const std::string& where) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos)
    throw UsageError(where + ": '" + spec + "' is not FORMAT=URI");
  LiveOutput o;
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
  o.uri = parse_uri(uri);
  return o;
}

LiveConfig load_live_config(const std::string& file, const LiveOverrides& ov,
                            const std::string& software_version) {
  LiveConfig c;
  LiveOptions& lo = c.live;
  io::YamlMap m = io::YamlMap::load_file(file);
  const std::string vessel = relative_to(file, m.get_string("vessel_file", ""));
  const std::string stim_file = relative_to(file, m.get_string("stim300_file", ""));
  const std::string gnss_file = relative_to(file, m.get_string("gnss_file", ""));
  const std::string filter_file = relative_to(file, m.get_string("filter_file", ""));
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
  for (io::YamlMap& om :
       m.has("outputs") ? m.get_map_list("outputs") : std::vector<io::YamlMap>{}) {
    LiveOutput out = parse_live_output(om.get_string("format") + "=" + om.get_string("uri"), file);
    out.rate_hz = om.get_positive("rate_hz", 10.0);
    om.finish();
    lo.outputs.push_back(out);
  }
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
  c.stim300_init = m.get_bool("stim300_init", false) || ov.stim300_init;
  m.finish();
  // The overrides change or add.
  for (const std::string& d : ov.devices) {
    const auto eq = d.find('=');
    if (eq == std::string::npos)
      throw UsageError("device '" + d + "' is not NAME=URI");
    uris[d.substr(0, eq)] = d.substr(eq + 1);
  }
  for (const std::string& s : ov.outputs)
    lo.outputs.push_back(parse_live_output(s, "output"));
  if (!ov.record_dir.empty())
    lo.record_dir = ov.record_dir;

  c.stim300 = stim_file.empty() ? io::default_stim300_config() : io::load_stim300_config(stim_file);
  c.gnss = gnss_file.empty() ? io::default_gnss_config() : io::load_gnss_config(gnss_file);
  lo.pipeline.stim300 = c.stim300.driver;
  lo.pipeline.gnss = c.gnss.driver;
  io::FilterConfig fc = io::filter_defaults_from_sensors(c.stim300, c.gnss);
  if (!filter_file.empty())
    fc = io::load_filter_config(filter_file, fc);
  lo.pipeline.ekf = fc.ekf;
  lo.pipeline.complementary = fc.complementary;
  lo.pipeline.ins = fc.ins;
  lo.pipeline.estimator = nav::estimator_from_name(ov.estimator.empty() ? estimator : ov.estimator);
  if (!vessel.empty())
    lo.pipeline.vessel = io::load_vessel_file(vessel);
  nav::check_lever_arm_owners(lo.pipeline);

  for (const auto& u : uris)
    if (!role_of(u.first))
      throw ConfigError("unknown device '" + u.first + "' (stim300, gnss, encoders)");
  for (const auto& [name, text] : uris) {
    if (ov.without_devices)
      break;
    const auto role = role_of(name);
    LiveDevice d;
    d.name = name;
    d.role = *role;
    d.uri = parse_uri(text);
    if (d.uri.kind == UriKind::kSerial && !std::filesystem::exists(d.uri.path))
      throw ConfigError("device '" + name + "': no serial port " + d.uri.path);
    d.protocol =
        *role == nav::PipelineDevice::kStim300
            ? io::stim300_protocol(static_cast<std::uint8_t>(c.stim300.driver.protocol.datagram))
        : *role == nav::PipelineDevice::kGnss ? "nmea0183"
                                              : "asvnav-enc";
    lo.devices.push_back(d);
  }
  lo.software_version = software_version;
  return c;
}

Stim300Wanted stim300_wanted(const io::Stim300Config& c) {
  Stim300Wanted w;
  w.datagram = c.driver.protocol.datagram;
  w.gyro_unit = c.driver.protocol.gyro_output == protocol::Stim300GyroOutput::AngularRate
                    ? protocol::Stim300GyroUnit::AngularRate
                    : protocol::Stim300GyroUnit::IncrementalAngle;
  const auto rate = protocol::stim300_sample_rate_from_hz(
      static_cast<int>(std::lround(c.emulator.model.sample_rate_hz)));
  if (!rate)
    throw ConfigError("stim300_init: the sensor file's sample rate is not one the STIM300 has");
  w.sample_rate = *rate;
  w.lp_filters = c.lp_filters;
  return w;
}

std::string initialise_configured_stim300(const LiveConfig& c) {
  if (!c.stim300_init)
    return "";
  const auto it = std::find_if(c.live.devices.begin(), c.live.devices.end(), [](const auto& d) {
    return d.role == nav::PipelineDevice::kStim300;
  });
  if (it == c.live.devices.end())
    throw ConfigError("stim300_init: no stim300 device");
  return describe(initialise_stim300(it->uri, stim300_wanted(c.stim300)));
}

} // namespace asvnav::device
