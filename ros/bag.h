#pragma once
// Bags (docs/ros.md, "Bags"): a recording's topics written to a ROS 1 bag, and a bag's raw bytes
// and sensor topics read back. Through Debian's rosbag_storage, compiled as C++17 behind this
// header, which includes no ROS header (publisher.h says why).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "asvnav/core/time.h"
#include "asvnav/filter/types.h"
#include "asvnav/geo/local_ned.h"
#include "asvnav/sensors/samples.h"
#include "fusion_input.h"
#include "publisher.h"

namespace asvnav::rosnode {

/// Writes the node's topics (docs/ros.md, "Topics", names under "/") into a new bag, each
/// message at a record time that increases strictly in the order of the calls: max(the current
/// receive time set by at(), the last record time + 1 ns), on ROS time. So reading the bag in
/// time order gives the messages in the order they were written. The stamps are the pipeline's
/// times moved onto ROS time by PublisherOptions::ros_minus_host_ns, as the node's.
class BagWriter {
public:
  /// Creates `path`; throws FileError if it cannot.
  BagWriter(const std::string& path, const PublisherOptions& o);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  /// The host receive time of what is written next (the chunk being decoded).
  void at(TimeNs host_ns);
  void raw(const std::string& device, const std::string& protocol, TimeNs t_ns,
           const std::uint8_t* bytes, std::size_t n);
  void imu(const sensors::ImuSample& s, const sensors::InclinometerSample& incl);
  void gnss(const sensors::GnssSample& g);
  void thruster(const filter::ThrusterMeasurement& m);
  /// Odometry, pose and /tf of the navigation estimate.
  void estimate(const filter::Estimate& e);
  /// The map frame's origin and /tf_static (once, when the reference is known).
  void map_origin(const geo::GeodeticPoint& p);
  /// Writes the index and closes the bag; throws FileError. The destructor closes it too.
  void close();
  std::uint64_t messages() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One chunk of a device's bytes from the topic raw (asvnav/RawBytes).
struct BagChunk {
  std::string device, protocol;
  TimeNs t_ns = 0; ///< the stamp, on ROS time [ns]
  std::vector<std::uint8_t> bytes;
};

/// Calls fn for every message of `topic` (asvnav/RawBytes) of the bag at `path`, in the bag's
/// time order. Throws FileError naming the bag for a bag that cannot be opened or read (not a
/// bag, truncated, unindexed), a topic of another type, or a topic with no messages.
void read_raw_chunks(const std::string& path, const std::string& topic,
                     const std::function<void(const BagChunk&)>& fn);

/// The sensor topics of the fusion-only mode (docs/ros.md): names in a bag.
struct FusionTopics {
  std::string imu = "/imu/data";
  std::string inclinometer = "/imu/inclinometer"; ///< empty: none (the accelerometer instead)
  std::string fix = "/gnss/fix";
  std::string heading = "/gnss/heading";
  std::string velocity = "/gnss/vel";
  std::string thruster = "/thruster/state";
  std::string thruster_joint = "thruster";
};

/// True when the bag has messages on `topic`.
bool bag_has_topic(const std::string& path, const std::string& topic);

/// Hands every message of the fusion topics of the bag at `path` to `in`, in the bag's time
/// order (messages.h's conversions). Throws FileError for a bag that cannot be read, a topic
/// of an unexpected type, or a bag without IMU messages.
void read_fusion_inputs(const std::string& path, const FusionTopics& topics,
                        const FusionInputs& in);

} // namespace asvnav::rosnode
