#pragma once
// asvnav's samples and estimates as ROS 1 messages (docs/ros.md, "Topics"): frames converted at
// this boundary through frames.h (NED/FRD inside asvnav, ENU/FLU in ROS), times converted from
// the host's monotonic clock to ROS time. Builds messages only; publishing is publisher.cpp's.
// C++17 (publisher.h says why).
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/TwistWithCovarianceStamped.h>
#include <geometry_msgs/Vector3Stamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/TimeReference.h>
#include <tf2_msgs/TFMessage.h>

#include <optional>
#include <string>
#include <vector>

#include "asvnav/core/time.h"
#include "asvnav/filter/types.h"
#include "asvnav/geo/local_ned.h"
#include "asvnav/sensors/samples.h"
#include "publisher.h"
#include "raw_bytes.h"

namespace asvnav::rosnode {

/// The topics (docs/ros.md, "Topics"), relative to the node's namespace; the same names in a bag
/// written by `asvnav export-bag` (there under "/").
namespace topic {
inline constexpr const char* kImu = "imu/data";
inline constexpr const char* kInclinometer = "imu/inclinometer";
inline constexpr const char* kFix = "gnss/fix";
inline constexpr const char* kHeading = "gnss/heading";
inline constexpr const char* kGnssVelocity = "gnss/vel";
inline constexpr const char* kTimeReference = "gnss/time_reference";
inline constexpr const char* kThruster = "thruster/state";
inline constexpr const char* kOdometry = "odometry";
inline constexpr const char* kPose = "pose";
inline constexpr const char* kMapOrigin = "map_origin";
inline constexpr const char* kRaw = "raw";
inline constexpr const char* kTf = "/tf";
inline constexpr const char* kTfStatic = "/tf_static";
inline constexpr const char* kDiagnostics = "/diagnostics";
} // namespace topic

/// Host monotonic time [ns] (the pipeline's clock) -> ROS time, by the offset between the two
/// clocks taken once at the start (PublisherOptions::ros_minus_host_ns).
class Stamper {
public:
  explicit Stamper(std::int64_t ros_minus_host_ns) : offset_ns_(ros_minus_host_ns) {}
  ros::Time operator()(TimeNs host_ns) const;

private:
  std::int64_t offset_ns_;
};

/// ROS time -> the pipeline's time [ns] (the fusion mode runs the estimators on ROS time).
TimeNs stamp_ns(const ros::Time& t);

/// One chunk of a device's bytes as received at host time t_ns.
RawBytes raw_message(const std::string& device, const std::string& protocol, TimeNs t_ns,
                     const std::uint8_t* bytes, std::size_t n, const Stamper& st);
/// The inclinometer's compensated specific force (InclinometerSample::f_b) in FLU [m/s^2], from
/// which roll and pitch follow (thesis eq. 2.11, 2.12).
geometry_msgs::Vector3Stamped inclinometer_message(const sensors::InclinometerSample& s,
                                                   const Stamper& st, const std::string& frame);
/// The GNSS epoch's messages: those of the parts it has (fix, heading, velocity, UTC).
struct GnssMessages {
  std::optional<sensor_msgs::NavSatFix> fix;
  std::optional<sensor_msgs::Imu> heading;
  std::optional<geometry_msgs::TwistWithCovarianceStamped> velocity;
  std::optional<sensor_msgs::TimeReference> time_reference;
};
GnssMessages gnss_messages(const sensors::GnssSample& g, const Stamper& st, const FrameIds& f);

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
/// The static transforms base_link -> imu_link and base_link -> gnss_link of the lever arms.
tf2_msgs::TFMessage lever_arm_transforms(const PublisherOptions& o, const ros::Time& stamp);

// The fusion-only mode's input (docs/ros.md, "Fusion-only mode"): messages of other drivers ->
// asvnav's samples, the inverses of the functions above (exact for the messages asvnav writes:
// reflections of axes, and square roots of squared sigmas, are exact in binary floating point).

/// An IMU message's rates and specific force in FRD, at its stamp; one valid raw sample.
sensors::ImuSample imu_sample_from(const sensor_msgs::Imu& m);
/// A specific force in FLU (inclinometer_message) -> FRD [m/s^2].
Vector3d specific_force_from(const geometry_msgs::Vector3Stamped& m);
/// The parts of one GNSS epoch in a message, into `g` (its t_ns the stamp): the fix (position,
/// sigmas from the covariance's diagonal, quality from the status: FIX autonomous, SBAS_FIX DGPS,
/// GBAS_FIX RTK fixed; NO_FIX none), the heading (true heading from the orientation's yaw; sigma
/// from its yaw variance) or the velocity (north, east; sigma from the east variance).
void add_fix(const sensor_msgs::NavSatFix& m, sensors::GnssSample& g);
void add_heading(const sensor_msgs::Imu& m, sensors::GnssSample& g);
void add_velocity(const geometry_msgs::TwistWithCovarianceStamped& m, sensors::GnssSample& g);
/// One GNSS epoch's part from a message of it (add_fix, add_heading, add_velocity), at its stamp.
template <typename M>
sensors::GnssSample gnss_part(const M& m, void (*add)(const M&, sensors::GnssSample&)) {
  sensors::GnssSample g;
  g.t_ns = g.t_receive_ns = stamp_ns(m.header.stamp);
  add(m, g);
  return g;
}
/// The thruster input of a JointState with a joint named `joint` (position alpha [rad], effort
/// f [N]); nullopt for a message without it.
std::optional<filter::ThrusterMeasurement> thruster_from(const sensor_msgs::JointState& m,
                                                         const std::string& joint);

/// The report as a diagnostic array of one status, "asvnav: navigation".
diagnostic_msgs::DiagnosticArray diagnostics_message(const DiagnosticReport& r,
                                                     const ros::Time& stamp);

} // namespace asvnav::rosnode
