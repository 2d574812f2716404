#pragma once
// asvnav's samples and estimates as ROS 1 messages (docs/ros.md, "Topics"): frames converted at
// this boundary through frames.h (NED/FRD inside asvnav, ENU/FLU in ROS), times converted from
// the host's monotonic clock to ROS time. Builds messages only; publishing is publisher.cpp's.
// C++17 (publisher.h says why).
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/TwistWithCovarianceStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/TimeReference.h>

#include <string>
#include <vector>

#include "asvnav/core/time.h"
#include "asvnav/filter/types.h"
#include "asvnav/geo/local_ned.h"
#include "asvnav/sensors/samples.h"
#include "publisher.h"

namespace asvnav::rosnode {

/// Host monotonic time [ns] (the pipeline's clock) -> ROS time, by the offset between the two
/// clocks taken once at the start (PublisherOptions::ros_minus_host_ns).
class Stamper {
public:
  explicit Stamper(std::int64_t ros_minus_host_ns) : offset_ns_(ros_minus_host_ns) {}
  ros::Time operator()(TimeNs host_ns) const;

private:
  std::int64_t offset_ns_;
};

/// The driver's averaged sample in FLU; no orientation (orientation_covariance[0] = -1).
sensor_msgs::Imu imu_message(const sensors::ImuSample& s, const ImuNoise& n, const Stamper& st,
                             const std::string& frame);
/// The fix of a GNSS epoch with a position (WGS84, ellipsoidal height), its covariance in ENU.
sensor_msgs::NavSatFix fix_message(const sensors::GnssSample& g, const Stamper& st,
                                   const std::string& frame);
/// The dual-antenna heading of an epoch that has one, as an orientation whose yaw (ENU,
/// pi/2 - heading) is known and whose roll and pitch are not (variance 1e6 rad^2); no rates
/// or accelerations (their covariance[0] = -1).
sensor_msgs::Imu heading_message(const sensors::GnssSample& g, const Stamper& st,
                                 const std::string& frame);
/// The horizontal velocity over ground of an epoch that has one, ENU, in the map frame.
geometry_msgs::TwistWithCovarianceStamped
gnss_velocity_message(const sensors::GnssSample& g, const Stamper& st, const std::string& frame);
/// The epoch's UTC (time_ref) at its time of validity (header.stamp), source "gnss".
sensor_msgs::TimeReference time_reference_message(const sensors::GnssSample& g, const Stamper& st);
/// The thruster input: one joint "thruster", position alpha [rad] (about {b}'s z, down: positive
/// turns the thrust to starboard), effort the force f [N].
sensor_msgs::JointState thruster_message(const filter::ThrusterMeasurement& m, const Stamper& st);
/// The estimate of the CG: pose in the map frame (ENU about the GNSS driver's reference), twist
/// in base_link (FLU), with the estimator's covariances converted (frames.h).
nav_msgs::Odometry odometry_message(const filter::Estimate& e, const Stamper& st,
                                    const FrameIds& f);
geometry_msgs::PoseWithCovarianceStamped pose_message(const nav_msgs::Odometry& o);
geometry_msgs::TransformStamped transform_message(const nav_msgs::Odometry& o);
/// A fixed transform parent -> child at the lever arm r_b in {b} (FRD) [m].
geometry_msgs::TransformStamped lever_arm_transform(const Vector3d& r_b, const std::string& parent,
                                                    const std::string& child,
                                                    const ros::Time& stamp);
/// The {n} reference (the map frame's origin) as a fix.
sensor_msgs::NavSatFix origin_message(const geo::GeodeticPoint& p, const ros::Time& stamp,
                                      const std::string& frame);
/// The report as a diagnostic array of one status, "asvnav: navigation".
diagnostic_msgs::DiagnosticArray diagnostics_message(const DiagnosticReport& r,
                                                     const ros::Time& stamp);

} // namespace asvnav::rosnode
