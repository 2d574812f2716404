#pragma once
// The node's publishers (docs/ros.md, "Topics"). ROS 1's generated message headers do not
// compile as C++20 (they use std::allocator<void>::rebind, removed in C++20), so everything that
// touches a message is compiled as C++17 (publisher.cpp, messages.cpp) behind this header, which
// includes no ROS header and only asvnav headers that are valid C++17.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "asvnav/core/types.h"
#include "asvnav/filter/types.h"
#include "asvnav/geo/local_ned.h"
#include "asvnav/sensors/samples.h"

namespace asvnav::rosnode {

/// The frame ids of the messages (node parameters ~map_frame, ~base_frame, ~imu_frame,
/// ~gnss_frame).
struct FrameIds {
  std::string map = "map";
  std::string base = "base_link";
  std::string imu = "imu_link";
  std::string gnss = "gnss_link";
};

/// White noise of one averaged IMU sample (1 sigma per axis).
struct ImuNoise {
  double gyro_rad_s = 0.0;
  double accel_m_s2 = 0.0;
};

/// One diagnostic status: level (0 OK, 1 WARN, 2 ERROR, diagnostic_msgs/DiagnosticStatus),
/// message and key-value pairs.
struct DiagnosticReport {
  int level = 0;
  std::string message;
  std::vector<std::pair<std::string, std::string>> values;
};

struct PublisherOptions {
  FrameIds frames;
  ImuNoise imu_noise;
  Vector3d imu_lever_arm_b_m = Vector3d::Zero();  ///< base_link -> imu_link, {b} [m]
  Vector3d gnss_lever_arm_b_m = Vector3d::Zero(); ///< base_link -> gnss_link, {b} [m]
  /// ROS time minus the host's monotonic time [ns] (both read at the same moment): what moves
  /// the pipeline's times onto ROS time. 0 in the fusion-only mode, which runs on ROS time.
  std::int64_t ros_minus_host_ns = 0;
  /// Advertise the devices' topics (samples, inputs, raw bytes); off in the fusion-only mode,
  /// which publishes the estimates only.
  bool devices = true;
};

/// Advertises the topics on the node's namespace (ros::init must have run and the master be
/// up) and publishes the static transforms; each call publishes one sample or estimate.
class Publisher {
public:
  explicit Publisher(const PublisherOptions& o);
  ~Publisher();
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  /// The IMU sample and its inclinometer's specific force.
  void imu(const sensors::ImuSample& s, const sensors::InclinometerSample& incl);
  /// One chunk of a device's bytes as received at host time t_ns (topic raw).
  void raw(const std::string& device, const std::string& protocol, TimeNs t_ns,
           const std::uint8_t* bytes, std::size_t n);
  void gnss(const sensors::GnssSample& g);
  void thruster(const filter::ThrusterMeasurement& m);
  /// Odometry, pose and the map -> base_link transform of the navigation estimate.
  void estimate(const filter::Estimate& e);
  /// The map frame's origin (latched; call once).
  void map_origin(const geo::GeodeticPoint& p);
  void diagnostics(const DiagnosticReport& r);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace asvnav::rosnode
