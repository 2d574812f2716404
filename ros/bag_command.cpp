// `asvnav export-bag --recording DIR --out FILE.bag` and `asvnav import-bag --bag FILE.bag --out
// DIR` (docs/ros.md, "Bags"; built with ROS only): a recording as a ROS 1 bag of the node's topics
// (the pipeline run over it as `asvnav filter` runs it), and the raw bytes of a bag (topic raw,
// asvnav/RawBytes, as the node publishes them) back into a recording.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "asvnav/core/error.h"
#include "asvnav/device/live_system.h"
#include "asvnav/io/filter_config.h"
#include "asvnav/io/recording.h"
#include "asvnav/nav/pipeline.h"
#include "asvnav/sim/emulator_options.h"
#include "bag.h"
#include "command.h"
#include "filter_support.h"

namespace asvnav::app::export_bag_command {
namespace {

namespace fs = std::filesystem;

struct Options {
  std::string recording, out;
  app::PipelineFiles files;
  std::string estimator = "ins";
};

// The manifest's start time, "YYYY-MM-DDTHH:MM:SS[.fff...]Z" (writers add milliseconds,
// sim::format_utc_iso8601), in ns since the Unix epoch; throws FileError.
TimeNs start_utc_ns(const io::RecordingManifest& m, const std::string& dir) {
  const std::string& s = m.start_time_utc;
  const auto bad = [&] {
    return FileError(dir + "/manifest.json: start_time_utc '" + s +
                     "' is not YYYY-MM-DDTHH:MM:SS[.fff]Z");
  };
  if (s.size() < 20 || s.back() != 'Z')
    throw bad();
  TimeNs frac = 0, scale = kNsPerS;
  if (s.size() > 20) {
    if (s[19] != '.' || s.size() > 31)
      throw bad();
    for (std::size_t i = 20; i + 1 < s.size(); ++i) {
      if (s[i] < '0' || s[i] > '9')
        throw bad();
      scale /= 10;
      frac += (s[i] - '0') * scale;
    }
  }
  try {
    return sim::parse_utc_iso8601(s.substr(0, 19) + "Z") + frac;
  } catch (const ConfigError&) {
    throw bad();
  }
}

int run(const Options& o) {
  io::FilterConfig fc;
  const nav::PipelineOptions po = app::pipeline_options(o.files, o.estimator, fc);
  io::RecordingReader rec(o.recording);
  const io::RecordingManifest& man = rec.manifest();
  rosnode::PublisherOptions bo;
  bo.imu_noise = {po.ekf.gyro_noise_rad_s, po.ekf.accel_noise_m_s2};
  bo.imu_lever_arm_b_m = po.ekf.imu_lever_arm_b_m;
  bo.gnss_lever_arm_b_m = po.ekf.gnss_lever_arm_b_m;
  // ROS time minus the recording's host clock: the host clock's start moved onto its UTC start,
  // so that the bag's times are UTC, as the node's (ROS time is the wall clock).
  bo.ros_minus_host_ns = start_utc_ns(man, o.recording) - man.start_host_ns;
  std::vector<std::optional<nav::PipelineDevice>> role;
  for (const io::RecordingDevice& d : man.devices)
    role.push_back(nav::pipeline_device_for_protocol(d.protocol));

  // Written next to the output and renamed once complete: no partial bag under its name.
  const std::string part = o.out + ".part";
  std::uint64_t messages = 0;
  try {
    rosnode::BagWriter w(part, bo);
    nav::Pipeline p(po);
    bool origin = false;
    p.set_imu_sample_sink([&](const sensors::ImuSample& s, const sensors::InclinometerSample& c) {
      if (s.valid()) // as the node: an empty block is not a sample
        w.imu(s, c);
    });
    p.set_gnss_sample_sink([&](const sensors::GnssSample& g, const filter::GnssMeasurement&,
                               const filter::Estimate&) { w.gnss(g); });
    p.set_thruster_sink([&](const filter::ThrusterMeasurement& m) { w.thruster(m); });
    p.set_epoch_sink([&](const nav::PipelineEpoch& e) {
      if (!origin && p.gnss_reference()) {
        w.map_origin(*p.gnss_reference());
        origin = true;
      }
      w.estimate(e.navigation());
    });
    io::RecordingChunk c;
    while (rec.next(c)) {
      const io::RecordingDevice& d = man.devices[c.device];
      w.at(c.t_ns);
      w.raw(d.name, d.protocol, c.t_ns, c.bytes.data(), c.bytes.size());
      if (role[c.device])
        p.feed(*role[c.device], c.bytes, c.t_ns);
    }
    p.finish();
    w.close();
    messages = w.messages();
    fs::rename(part, o.out);
  } catch (...) {
    std::error_code ec;
    fs::remove(part, ec);
    throw;
  }
  std::printf("asvnav export-bag: %llu messages from %s into %s\n",
              static_cast<unsigned long long>(messages), o.recording.c_str(), o.out.c_str());
  return 0;
}

app::Registrar
    reg("export-bag", "Write a recording as a ROS 1 bag of the node's topics (built with ROS only)",
        [](CLI::App& sub) {
          auto o = std::make_shared<Options>();
          sub.add_option("--recording", o->recording, "recording folder")->required();
          sub.add_option("--out", o->out, "the bag to write")->required();
          sub.add_option("--config", o->files.config, "filter configuration YAML");
          sub.add_option("--vessel", o->files.vessel, "vessel parameter YAML");
          sub.add_option("--stim300", o->files.stim300, "STIM300 sensor YAML");
          sub.add_option("--gnss", o->files.gnss, "GNSS sensor YAML");
          sub.add_option("--estimator", o->estimator, "navigation estimator: ins (default) or ekf");
          return [o] { return run(*o); };
        });

} // namespace
} // namespace asvnav::app::export_bag_command

namespace asvnav::app::import_bag_command {
namespace {

namespace fs = std::filesystem;

struct Options {
  std::string bag, out, topic = "/raw";
};

struct Device {
  std::string protocol;
  TimeNs last_t_ns = 0;
  std::uint64_t chunks = 0;
};

int run(const Options& o) {
  if (fs::exists(o.out))
    throw UsageError("--out " + o.out + " exists; import-bag writes a new recording folder");
  // First pass: the devices, and every check, before anything is written.
  std::map<std::string, Device> devs;
  std::vector<std::string> order; // of first appearance
  TimeNs first_t_ns = 0;
  std::uint64_t n = 0;
  rosnode::read_raw_chunks(o.bag, o.topic, [&](const rosnode::BagChunk& c) {
    const std::string where = o.bag + ": message " + std::to_string(n + 1) + " on " + o.topic;
    if (c.device.empty())
      throw FileError(where + " has no device name");
    auto [it, fresh] = devs.try_emplace(c.device);
    Device& d = it->second;
    if (fresh) {
      if (!nav::pipeline_device_for_protocol(c.protocol))
        throw FileError(where + ": device " + c.device + " has protocol '" + c.protocol +
                        "', which asvnav does not read");
      d.protocol = c.protocol;
      order.push_back(c.device);
    } else if (c.protocol != d.protocol) {
      throw FileError(where + ": device " + c.device + " changes protocol from " + d.protocol +
                      " to " + c.protocol);
    } else if (c.t_ns < d.last_t_ns) {
      throw FileError(where + ": device " + c.device + "'s time goes backwards (" +
                      std::to_string(c.t_ns) + " ns after " + std::to_string(d.last_t_ns) + " ns)");
    }
    d.last_t_ns = c.t_ns;
    ++d.chunks;
    if (n == 0 || c.t_ns < first_t_ns)
      first_t_ns = c.t_ns;
    ++n;
  });
  // Devices in the pipeline's order (STIM300, GNSS, encoders: that of recordings made by asvnav),
  // which breaks ties of receive time between devices as the recording the bag came from did.
  std::stable_sort(order.begin(), order.end(), [&](const std::string& a, const std::string& b) {
    return *nav::pipeline_device_for_protocol(devs[a].protocol) <
           *nav::pipeline_device_for_protocol(devs[b].protocol);
  });
  io::RecordingManifest m;
  m.software_version = ASVNAV_VERSION;
  m.start_time_utc = sim::format_utc_iso8601(first_t_ns); // ROS time: the wall clock
  m.start_host_ns = first_t_ns;
  std::map<std::string, std::size_t> index;
  for (const std::string& name : order) {
    io::RecordingDevice d;
    d.name = name;
    d.protocol = devs[name].protocol;
    d.file =
        name + device::recording_file_extension(*nav::pipeline_device_for_protocol(d.protocol));
    index[name] = m.devices.size();
    m.devices.push_back(d);
  }
  // Second pass: into a folder beside --out, renamed once complete.
  const std::string part = o.out + ".part";
  try {
    fs::remove_all(part);
    io::RecordingWriter w(part, m);
    rosnode::read_raw_chunks(o.bag, o.topic, [&](const rosnode::BagChunk& c) {
      w.write(index.at(c.device), c.t_ns, std::span<const std::uint8_t>(c.bytes));
    });
    w.close();
    fs::rename(part, o.out);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(part, ec);
    throw;
  }
  std::printf("asvnav import-bag: %llu chunks of %zu devices from %s into %s\n",
              static_cast<unsigned long long>(n), order.size(), o.bag.c_str(), o.out.c_str());
  return 0;
}

app::Registrar
    reg("import-bag",
        "Turn the raw bytes of a bag recorded from asvnav_ros (topic raw) into a "
        "recording (built with ROS only)",
        [](CLI::App& sub) {
          auto o = std::make_shared<Options>();
          sub.add_option("--bag", o->bag, "the bag")->required();
          sub.add_option("--out", o->out, "the recording folder to write (new)")->required();
          sub.add_option("--topic", o->topic,
                         "the raw bytes' topic (asvnav/RawBytes; default /raw)");
          return [o] { return run(*o); };
        });

} // namespace
} // namespace asvnav::app::import_bag_command
