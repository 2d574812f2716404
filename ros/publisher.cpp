#include "publisher.h"

#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include "messages.h"

namespace asvnav::rosnode {

struct Publisher::Impl {
  explicit Impl(const PublisherOptions& o) : opt(o), stamp(o.ros_minus_host_ns) {
    ros::NodeHandle nh;
    if (o.devices) {
      imu = nh.advertise<sensor_msgs::Imu>(topic::kImu, 400);
      incl = nh.advertise<geometry_msgs::Vector3Stamped>(topic::kInclinometer, 400);
      fix = nh.advertise<sensor_msgs::NavSatFix>(topic::kFix, 20);
      heading = nh.advertise<sensor_msgs::Imu>(topic::kHeading, 20);
      gnss_vel = nh.advertise<geometry_msgs::TwistWithCovarianceStamped>(topic::kGnssVelocity, 20);
      time_ref = nh.advertise<sensor_msgs::TimeReference>(topic::kTimeReference, 20);
      thruster = nh.advertise<sensor_msgs::JointState>(topic::kThruster, 50);
      raw_bytes = nh.advertise<RawBytes>(topic::kRaw, 4000); // 2 s of 2 kHz chunks
    }
    odom = nh.advertise<nav_msgs::Odometry>(topic::kOdometry, 400);
    pose = nh.advertise<geometry_msgs::PoseWithCovarianceStamped>(topic::kPose, 400);
    origin = nh.advertise<sensor_msgs::NavSatFix>(topic::kMapOrigin, 1, true);
    diag = nh.advertise<diagnostic_msgs::DiagnosticArray>(topic::kDiagnostics, 10);
    statics.sendTransform(lever_arm_transforms(o, ros::Time::now()).transforms);
  }

  PublisherOptions opt;
  Stamper stamp;
  ros::Publisher imu, incl, fix, heading, gnss_vel, time_ref, thruster, raw_bytes, odom, pose,
      origin, diag;
  tf2_ros::TransformBroadcaster tf;
  tf2_ros::StaticTransformBroadcaster statics;
};

Publisher::Publisher(const PublisherOptions& o) : impl_(std::make_unique<Impl>(o)) {}

Publisher::~Publisher() = default;

void Publisher::imu(const sensors::ImuSample& s, const sensors::InclinometerSample& incl) {
  const Impl& i = *impl_;
  i.imu.publish(imu_message(s, i.opt.imu_noise, i.stamp, i.opt.frames.imu));
  i.incl.publish(inclinometer_message(incl, i.stamp, i.opt.frames.imu));
}

void Publisher::raw(const std::string& device, const std::string& protocol, TimeNs t_ns,
                    const std::uint8_t* bytes, std::size_t n) {
  impl_->raw_bytes.publish(raw_message(device, protocol, t_ns, bytes, n, impl_->stamp));
}

void Publisher::gnss(const sensors::GnssSample& g) {
  const Impl& i = *impl_;
  const GnssMessages m = gnss_messages(g, i.stamp, i.opt.frames);
  if (m.fix)
    i.fix.publish(*m.fix);
  if (m.heading)
    i.heading.publish(*m.heading);
  if (m.velocity)
    i.gnss_vel.publish(*m.velocity);
  if (m.time_reference)
    i.time_ref.publish(*m.time_reference);
}

void Publisher::thruster(const filter::ThrusterMeasurement& m) {
  impl_->thruster.publish(thruster_message(m, impl_->stamp));
}

void Publisher::estimate(const filter::Estimate& e) {
  const nav_msgs::Odometry o = odometry_message(e, impl_->stamp, impl_->opt.frames);
  impl_->odom.publish(o);
  impl_->pose.publish(pose_message(o));
  impl_->tf.sendTransform(transform_message(o));
}

void Publisher::map_origin(const geo::GeodeticPoint& p) {
  impl_->origin.publish(origin_message(p, ros::Time::now(), impl_->opt.frames.map));
}

void Publisher::diagnostics(const DiagnosticReport& r) {
  impl_->diag.publish(diagnostics_message(r, ros::Time::now()));
}

} // namespace asvnav::rosnode
