#pragma once
// The fusion-only mode (docs/ros.md, "Fusion-only mode"): other drivers' samples -> the
// pipeline's estimator stage (nav::Pipeline::apply), the same estimators, options and epochs as
// `asvnav filter` and the node's device mode. No ROS header: the node's subscribers and the bag
// reader hand it asvnav's samples (fusion_input.h).
#include <optional>

#include "asvnav/geo/local_ned.h"
#include "asvnav/nav/pipeline.h"
#include "fusion_input.h"

namespace asvnav::rosnode {

struct FusionOptions {
  /// Inclinometer samples come from their own input (asvnav's imu/inclinometer); false: each
  /// IMU sample's specific force serves as the inclinometer (docs/deviations.md).
  bool inclinometer = true;
};

/// The pipeline options of the fusion-only mode without an inclinometer input: the EKF's
/// inclinometer noise becomes the accelerometer's white noise over gravity (small angles:
/// d(angle) = df / g), white, without delay; the INS predicts the inclinometer from gravity and
/// the centripetal acceleration (InsOptions::inclinometer_from_accelerometer false)
/// (docs/ros.md, docs/deviations.md).
nav::PipelineOptions accelerometer_as_inclinometer(nav::PipelineOptions o);

/// Assembles the pipeline's events from the samples and applies them in the order they arrive:
/// an IMU event once a sample and its inclinometer sample of the same time are both in (either
/// first; without an inclinometer input at once); a GNSS epoch, the parts of one time of validity
/// merged, once it has a fix, a heading and a velocity, or else when a part of a later time
/// arrives, when an IMU sample kGnssWaitNs after its time arrives, or at finish(). Fixes are
/// converted to {n} about the GNSS driver's reference: its base station when configured, else
/// the first fix, as the driver does (sensors/gnss_driver.h).
class Fusion {
public:
  /// How long an incomplete GNSS epoch waits for its other parts, in IMU time [ns]: parts of
  /// one epoch come on separate topics, and ROS keeps no order across topics.
  static constexpr TimeNs kGnssWaitNs = 200'000'000;

  Fusion(nav::Pipeline& p, const FusionOptions& o);
  /// The inputs, bound to this object.
  FusionInputs inputs();
  void imu(const sensors::ImuSample& s);
  void inclinometer(TimeNs t_ns, const Vector3d& f_b);
  void gnss(const sensors::GnssSample& part);
  void thruster(const filter::ThrusterMeasurement& m);
  /// Applies a GNSS epoch still waiting for parts.
  void finish();

  /// Samples dropped: IMU or inclinometer samples without a partner of their time, and inputs
  /// whose time is not after the last of their kind.
  std::uint64_t dropped() const { return dropped_; }

private:
  void apply(const nav::PipelineEvent& e);
  void flush_gnss();

  nav::Pipeline& pipe_;
  FusionOptions opt_;
  std::optional<geo::LocalNed> ref_;
  std::optional<geo::GeodeticPoint> ref_point_;
  std::optional<sensors::ImuSample> imu_;
  std::optional<sensors::InclinometerSample> incl_;
  std::optional<sensors::GnssSample> gnss_;
  std::optional<TimeNs> last_imu_t_, last_gnss_t_;
  std::uint64_t dropped_ = 0;
};

} // namespace asvnav::rosnode
