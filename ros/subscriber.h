#pragma once
// The fusion-only mode's subscribers (docs/ros.md, "Fusion-only mode"): other drivers' messages on
// the node's sensor topics (imu/data, imu/inclinometer, gnss/fix, gnss/heading, gnss/vel,
// thruster/state, remapped by a launch file onto theirs) -> asvnav's samples (messages.h) ->
// the inputs. C++17, no ROS header here (publisher.h says why).
#include <memory>
#include <string>

#include "fusion_input.h"

namespace asvnav::rosnode {

class Subscriber {
public:
  /// Subscribes on the node's namespace (ros::init must have run); `inclinometer`: subscribe to
  /// imu/inclinometer too. The callbacks run in ros::spinOnce() on the caller's thread.
  Subscriber(const FusionInputs& in, bool inclinometer, const std::string& thruster_joint);
  ~Subscriber();
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace asvnav::rosnode
