#pragma once
// The fusion-only mode's inputs as asvnav's samples (docs/ros.md, "Fusion-only mode"): what the
// node's subscribers and the bag reader (bag.h) make of other drivers' messages (messages.h),
// and what Fusion (fusion.h) applies. No ROS header; valid C++17 (publisher.h says why).
#include <functional>

#include "asvnav/core/time.h"
#include "asvnav/core/types.h"
#include "asvnav/filter/types.h"
#include "asvnav/sensors/samples.h"

namespace asvnav::rosnode {

struct FusionInputs {
  /// One IMU sample (rates and specific force in FRD).
  std::function<void(const sensors::ImuSample&)> imu;
  /// The inclinometer's specific force in FRD [m/s^2] at time t_ns.
  std::function<void(TimeNs, const Vector3d&)> inclinometer;
  /// One part of a GNSS epoch (fix, heading or velocity) at its time of validity t_ns.
  std::function<void(const sensors::GnssSample&)> gnss;
  std::function<void(const filter::ThrusterMeasurement&)> thruster;
};

} // namespace asvnav::rosnode
