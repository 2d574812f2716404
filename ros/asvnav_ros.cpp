// asvnav_ros: the onboard system as a ROS 1 node (docs/ros.md). Runs device::LiveSystem on the
// devices of a live file, exactly as `asvnav run` does (the same file, loader and system), and
// publishes its raw bytes, decoded samples and estimates as ROS messages; or, with ~mode fusion,
// runs the same estimators on other drivers' sensor topics. Parameters (private):
//   ~config (string, required)  the live file (config/live/*.yaml, docs/live.md)
//   ~mode (string)              devices (the default) or fusion
//   ~use_inclinometer (bool)    fusion: subscribe to imu/inclinometer (true) or take the
//                               accelerometer as the inclinometer (false)
//   ~thruster_joint (string)    fusion: the JointState joint of the thruster ("thruster")
//   ~devices (map NAME: URI)    replaces or adds devices, as `asvnav run --device NAME=URI`
//   ~outputs (list of strings)  FORMAT=URI[@RATE_HZ], added, as `--output`
//   ~record_dir, ~estimator (string), ~stim300_init (bool), ~duration_s (double, 0: until
//   shutdown), ~map_frame, ~base_frame, ~imu_frame, ~gnss_frame (string).
// Exit 0 on shutdown (SIGINT, SIGTERM, rosnode kill), 2 for a bad parameter or configuration,
// 1 when there is no ROS master within kMasterWaitS or the system fails at run time.
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <set>
#include <string>
#include <thread>

#include "asvnav/core/error.h"
#include "asvnav/device/live_config.h"
#include "asvnav/device/live_system.h"
#include "asvnav/device/posix_io.h"
#include "fusion.h"
#include "publisher.h"
#include "subscriber.h"

// roscpp's own master::init (libroscpp exports it; ros/master.h does not declare it): what
// ros::init calls first to read the master's URI, so that master::check() works before
// ros::init (below).
namespace ros::master {
void init(const M_string& remappings);
} // namespace ros::master

namespace {

using namespace asvnav;
using namespace asvnav::rosnode;

/// How long the node waits for the ROS master before it gives up [s].
constexpr double kMasterWaitS = 5.0;

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}

struct NodeParams {
  std::string config;
  bool fusion = false;
  bool use_inclinometer = true;
  std::string thruster_joint = "thruster";
  device::LiveOverrides overrides;
  double duration_s = 0.0;
  FrameIds frames;
};

// One private parameter of the expected XmlRpc type, or nothing when absent.
bool get_typed(const ros::NodeHandle& pnh, const std::string& key, XmlRpc::XmlRpcValue::Type type,
               const char* type_name, XmlRpc::XmlRpcValue& v) {
  if (!pnh.getParam(key, v))
    return false;
  if (v.getType() != type &&
      !(type == XmlRpc::XmlRpcValue::TypeDouble && v.getType() == XmlRpc::XmlRpcValue::TypeInt))
    throw ConfigError("parameter ~" + key + " must be a " + type_name);
  return true;
}

std::string get_string(const ros::NodeHandle& pnh, const std::string& key,
                       const std::string& fallback) {
  XmlRpc::XmlRpcValue v;
  if (!get_typed(pnh, key, XmlRpc::XmlRpcValue::TypeString, "string", v))
    return fallback;
  return static_cast<std::string>(v);
}

NodeParams read_params(const ros::NodeHandle& pnh) {
  static const std::set<std::string> kKeys = {
      "config",       "devices",    "outputs",          "record_dir",    "estimator",
      "stim300_init", "duration_s", "map_frame",        "base_frame",    "imu_frame",
      "gnss_frame",   "mode",       "use_inclinometer", "thruster_joint"};
  std::vector<std::string> names;
  ros::param::getParamNames(names);
  const std::string prefix = pnh.getNamespace() + "/";
  for (const std::string& n : names) {
    if (n.rfind(prefix, 0) != 0)
      continue;
    const std::string key = n.substr(prefix.size(), n.find('/', prefix.size()) - prefix.size());
    if (!kKeys.count(key))
      throw ConfigError("unknown parameter ~" + key +
                        " (config, mode, devices, outputs, record_dir, estimator, stim300_init, "
                        "duration_s, map_frame, base_frame, imu_frame, gnss_frame, "
                        "use_inclinometer, thruster_joint)");
  }
  NodeParams p;
  const std::string mode = get_string(pnh, "mode", "devices");
  if (mode != "devices" && mode != "fusion")
    throw ConfigError("parameter ~mode must be devices or fusion, not '" + mode + "'");
  p.fusion = mode == "fusion";
  for (const char* k : {"devices", "outputs", "record_dir", "stim300_init"})
    if (p.fusion && pnh.hasParam(k))
      throw ConfigError(std::string("parameter ~") + k +
                        " is for ~mode devices; ~mode fusion opens no device");
  for (const char* k : {"use_inclinometer", "thruster_joint"})
    if (!p.fusion && pnh.hasParam(k))
      throw ConfigError(std::string("parameter ~") + k + " is for ~mode fusion");
  XmlRpc::XmlRpcValue b;
  if (get_typed(pnh, "use_inclinometer", XmlRpc::XmlRpcValue::TypeBoolean, "bool", b))
    p.use_inclinometer = static_cast<bool>(b);
  p.thruster_joint = get_string(pnh, "thruster_joint", p.thruster_joint);
  if (p.thruster_joint.empty())
    throw ConfigError("parameter ~thruster_joint must not be empty");
  p.overrides.without_devices = p.fusion;
  p.config = get_string(pnh, "config", "");
  if (p.config.empty())
    throw ConfigError("parameter ~config (the live file, e.g. config/live/falcon360t.yaml) is "
                      "required");
  XmlRpc::XmlRpcValue v;
  if (get_typed(pnh, "devices", XmlRpc::XmlRpcValue::TypeStruct, "map of NAME: URI", v))
    for (auto& [name, uri] : v) {
      if (uri.getType() != XmlRpc::XmlRpcValue::TypeString)
        throw ConfigError("parameter ~devices/" + name + " must be a URI string");
      p.overrides.devices.push_back(name + "=" + static_cast<std::string>(uri));
    }
  if (get_typed(pnh, "outputs", XmlRpc::XmlRpcValue::TypeArray, "list of FORMAT=URI[@RATE_HZ]", v))
    for (int i = 0; i < v.size(); ++i) {
      if (v[i].getType() != XmlRpc::XmlRpcValue::TypeString)
        throw ConfigError("parameter ~outputs: entry " + std::to_string(i) +
                          " must be a string FORMAT=URI[@RATE_HZ]");
      p.overrides.outputs.push_back(static_cast<std::string>(v[i]));
    }
  p.overrides.record_dir = get_string(pnh, "record_dir", "");
  p.overrides.estimator = get_string(pnh, "estimator", "");
  if (get_typed(pnh, "stim300_init", XmlRpc::XmlRpcValue::TypeBoolean, "bool", v))
    p.overrides.stim300_init = static_cast<bool>(v);
  if (get_typed(pnh, "duration_s", XmlRpc::XmlRpcValue::TypeDouble, "number", v)) {
    p.duration_s =
        v.getType() == XmlRpc::XmlRpcValue::TypeInt ? static_cast<int>(v) : static_cast<double>(v);
    if (!(p.duration_s >= 0.0))
      throw ConfigError("parameter ~duration_s must be >= 0");
  }
  p.frames.map = get_string(pnh, "map_frame", p.frames.map);
  p.frames.base = get_string(pnh, "base_frame", p.frames.base);
  p.frames.imu = get_string(pnh, "imu_frame", p.frames.imu);
  p.frames.gnss = get_string(pnh, "gnss_frame", p.frames.gnss);
  return p;
}

// The sensor file's angle and velocity random walks over one sample of `rate_hz`:
// sigma = N sqrt(f) (the figure the filter's defaults take, io/filter_config.cpp).
ImuNoise imu_noise(const io::Stim300Config& c, double rate_hz) {
  const sensors::ImuModelOptions& m = c.emulator.model;
  return {m.gyro_arw_rad_per_sqrt_s * std::sqrt(rate_hz),
          m.accel_vrw_m_per_s_per_sqrt_s * std::sqrt(rate_hz)};
}

std::string num(double v, const char* fmt) {
  char b[64];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

// The status of the last interval (the counts since `prev`) as a diagnostic: level OK
// navigating, WARN otherwise, ERROR with a device down; the counters of status_line().
DiagnosticReport diagnostics(const device::LiveStatus& s, const device::LiveStatus& prev,
                             const std::vector<device::LiveDevice>& devs) {
  DiagnosticReport r;
  const filter::Mode mode = s.have_solution ? s.solution.mode : filter::Mode::kUninitialised;
  r.level = mode == filter::Mode::kAided ? 0 : 1;
  r.message = device::mode_name(mode);
  const double dt = s.t_s - prev.t_s;
  auto rate = [&](std::uint64_t now, std::uint64_t before) {
    return num(dt > 0 ? static_cast<double>(now - before) / dt : 0.0, "%.1f");
  };
  auto add = [&](const std::string& k, const std::string& v) { r.values.emplace_back(k, v); };
  add("mode", device::mode_name(mode));
  add("epochs", std::to_string(s.epochs));
  add("estimate_rate_hz", rate(s.epochs, prev.epochs));
  add("imu_rate_hz", rate(s.pipeline.imu_samples, prev.pipeline.imu_samples));
  add("gnss_rate_hz", rate(s.pipeline.gnss_epochs, prev.pipeline.gnss_epochs));
  add("encoder_rate_hz", rate(s.pipeline.encoder_lines, prev.pipeline.encoder_lines));
  for (std::size_t i = 0; i < devs.size() && i < s.inputs.size(); ++i) {
    const device::InputStats& in = s.inputs[i];
    if (!in.connected && !in.finished) {
      r.level = 2;
      r.message += ", " + devs[i].name + " down";
    }
    add(devs[i].name + "_connected", in.connected ? "true" : "false");
    add(devs[i].name + "_rate_bytes_per_s", num(s.input_rate_bytes_per_s[i], "%.0f"));
    add(devs[i].name + "_reconnects", std::to_string(in.reconnects()));
  }
  if (s.have_solution) {
    add("fix", fix_quality_name(s.solution.fix));
    add("time_since_fix_s", num(s.solution.time_since_fix_s, "%.3f"));
  }
  std::uint64_t dropped = 0;
  for (const device::OutputStats& o : s.outputs)
    dropped += o.dropped_messages;
  add("rejected_stim300_crc", std::to_string(s.stim300_crc_failures));
  add("rejected_nmea", std::to_string(s.nmea_rejected));
  add("rejected_nmea_time_jumps", std::to_string(s.nmea_time_jumps));
  add("rejected_fixes_gated", std::to_string(s.fixes_gated));
  add("rejected_headings_gated", std::to_string(s.headings_gated));
  add("rejected_encoder_lines", std::to_string(s.pipeline.encoder_lines_bad));
  add("imu_samples_invalid", std::to_string(s.pipeline.imu_samples_invalid));
  add("input_queue_dropped_bytes", std::to_string(s.queue_dropped_bytes));
  add("outputs_dropped_messages", std::to_string(dropped));
  return r;
}

// ~mode fusion: the estimators of the live file's pipeline on the sensor topics (subscriber.h,
// fusion.h), the estimates published as in the devices mode; stamps are ROS time throughout.
int run_fusion(const NodeParams& p, const device::LiveConfig& c) {
  nav::PipelineOptions po = c.live.pipeline;
  if (!p.use_inclinometer)
    po = rosnode::accelerometer_as_inclinometer(po);
  nav::Pipeline pipe(po);
  PublisherOptions pubo;
  pubo.frames = p.frames;
  pubo.imu_lever_arm_b_m = po.ekf.imu_lever_arm_b_m;
  pubo.gnss_lever_arm_b_m = po.ekf.gnss_lever_arm_b_m;
  pubo.devices = false;
  Publisher pub(pubo);
  bool origin_sent = false;
  std::uint64_t epochs = 0;
  pipe.set_epoch_sink([&](const nav::PipelineEpoch& e) {
    if (!origin_sent && pipe.gnss_reference()) {
      pub.map_origin(*pipe.gnss_reference());
      origin_sent = true;
    }
    pub.estimate(e.navigation());
    ++epochs;
  });
  rosnode::Fusion fusion(pipe, rosnode::FusionOptions{p.use_inclinometer});
  rosnode::Subscriber sub(fusion.inputs(), p.use_inclinometer, p.thruster_joint);
  ROS_INFO("asvnav_ros: fusion of the sensor topics with the %s (inclinometer: %s)",
           nav::estimator_name(po.estimator),
           p.use_inclinometer ? "imu/inclinometer" : "the accelerometer");
  const auto t0 = std::chrono::steady_clock::now();
  auto next_diag = t0 + std::chrono::seconds(1);
  std::uint64_t last_epochs = 0;
  while (!g_stop && ros::ok()) {
    ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.1));
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_diag) {
      const filter::Estimate e = pipe.navigation().estimate();
      DiagnosticReport r;
      r.level = e.mode == filter::Mode::kAided ? 0 : 1;
      r.message = device::mode_name(e.mode);
      r.values = {{"mode", device::mode_name(e.mode)},
                  {"epochs", std::to_string(epochs)},
                  {"estimate_rate_hz", std::to_string(epochs - last_epochs)},
                  {"inputs_dropped", std::to_string(fusion.dropped())}};
      pub.diagnostics(r);
      last_epochs = epochs;
      next_diag += std::chrono::seconds(1);
    }
    if (p.duration_s > 0 && std::chrono::duration<double>(now - t0).count() >= p.duration_s)
      break;
  }
  fusion.finish();
  ROS_INFO("asvnav_ros: stopped after %llu epochs", static_cast<unsigned long long>(epochs));
  ros::shutdown();
  return 0;
}

int run(int argc, char** argv) {
  // ros::init sets the command line's private parameters (_name:=value) on the master and waits
  // for it forever to do so: check the master first, for a bounded time, from the same
  // remappings (__master:=URI) and environment (ROS_MASTER_URI) ros::init reads.
  ros::M_string remappings;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto at = a.find(":=");
    if (at != std::string::npos)
      remappings[a.substr(0, at)] = a.substr(at + 2);
  }
  ros::master::init(remappings);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const auto give_up =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(kMasterWaitS);
  while (!ros::master::check()) {
    if (g_stop)
      return 0;
    if (std::chrono::steady_clock::now() > give_up) {
      std::fprintf(stderr, "asvnav_ros: no ROS master at %s (waited %.0f s; is roscore running?)\n",
                   ros::master::getURI().c_str(), kMasterWaitS);
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ros::init(argc, argv, "asvnav", ros::init_options::NoSigintHandler);
  ros::NodeHandle pnh("~");
  const NodeParams p = read_params(pnh);
  const device::LiveConfig c = device::load_live_config(p.config, p.overrides, ASVNAV_VERSION);
  if (p.fusion)
    return run_fusion(p, c);
  if (c.stim300_init)
    ROS_INFO("asvnav_ros: %s", device::initialise_configured_stim300(c).c_str());
  device::LiveSystem live(c.live);
  PublisherOptions po;
  po.frames = p.frames;
  po.imu_noise = imu_noise(c.stim300, 1.0 / c.live.pipeline.ekf.Ts_s);
  po.imu_lever_arm_b_m = c.live.pipeline.ekf.imu_lever_arm_b_m;
  po.gnss_lever_arm_b_m = c.live.pipeline.ekf.gnss_lever_arm_b_m;
  po.ros_minus_host_ns = static_cast<std::int64_t>(ros::Time::now().toNSec()) - device::now_ns();
  Publisher pub(po);
  bool origin_sent = false;
  device::LiveTaps taps;
  taps.chunk = [&](std::size_t i, TimeNs t_ns, std::span<const std::uint8_t> b) {
    pub.raw(c.live.devices[i].name, c.live.devices[i].protocol, t_ns, b.data(), b.size());
  };
  taps.imu = [&](const sensors::ImuSample& s, const sensors::InclinometerSample& incl) {
    if (s.valid())
      pub.imu(s, incl);
  };
  taps.gnss = [&](const sensors::GnssSample& g) { pub.gnss(g); };
  taps.thruster = [&](const filter::ThrusterMeasurement& m) { pub.thruster(m); };
  taps.epoch = [&](const nav::PipelineEpoch& e, const nav::NavSolution&) {
    if (!origin_sent && live.pipeline().gnss_reference()) {
      pub.map_origin(*live.pipeline().gnss_reference());
      origin_sent = true;
    }
    pub.estimate(e.navigation());
  };
  live.set_taps(taps);
  ROS_INFO("asvnav_ros: running the %s on %zu devices",
           nav::estimator_name(c.live.pipeline.estimator), c.live.devices.size());
  device::LiveStatus last;
  live.run([] { return g_stop.load() || !ros::ok(); }, p.duration_s,
           [&](const device::LiveStatus& s) {
             pub.diagnostics(diagnostics(s, last, c.live.devices));
             last = s;
           });
  ROS_INFO("asvnav_ros: stopped after %llu epochs", static_cast<unsigned long long>(live.epochs()));
  ros::shutdown();
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "asvnav_ros: %s\n", e.what());
    return 2;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "asvnav_ros: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "asvnav_ros: %s\n", e.what());
    return 1;
  }
}
