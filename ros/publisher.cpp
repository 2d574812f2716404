#include "publisher.h"

#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include "messages.h"

namespace asvnav::rosnode {

struct Publisher::Impl {
  explicit Impl(const PublisherOptions& o) : opt(o), stamp(o.ros_minus_host_ns) {
    ros::NodeHandle nh;
    imu = nh.advertise<sensor_msgs::Imu>("imu/data", 400);
    fix = nh.advertise<sensor_msgs::NavSatFix>("gnss/fix", 20);
    heading = nh.advertise<sensor_msgs::Imu>("gnss/heading", 20);
    gnss_vel = nh.advertise<geometry_msgs::TwistWithCovarianceStamped>("gnss/vel", 20);
    time_ref = nh.advertise<sensor_msgs::TimeReference>("gnss/time_reference", 20);
    thruster = nh.advertise<sensor_msgs::JointState>("thruster/state", 50);
    odom = nh.advertise<nav_msgs::Odometry>("odometry", 400);
    pose = nh.advertise<geometry_msgs::PoseWithCovarianceStamped>("pose", 400);
    origin = nh.advertise<sensor_msgs::NavSatFix>("map_origin", 1, true);
    diag = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
    const ros::Time now = ros::Time::now();
    const FrameIds& f = o.frames;
    statics.sendTransform(std::vector<geometry_msgs::TransformStamped>{
        lever_arm_transform(o.imu_lever_arm_b_m, f.base, f.imu, now),
        lever_arm_transform(o.gnss_lever_arm_b_m, f.base, f.gnss, now)});
  }

  PublisherOptions opt;
  Stamper stamp;
  ros::Publisher imu, fix, heading, gnss_vel, time_ref, thruster, odom, pose, origin, diag;
  tf2_ros::TransformBroadcaster tf;
  tf2_ros::StaticTransformBroadcaster statics;
};

Publisher::Publisher(const PublisherOptions& o) : impl_(std::make_unique<Impl>(o)) {}

Publisher::~Publisher() = default;

void Publisher::imu(const sensors::ImuSample& s) {
  impl_->imu.publish(imu_message(s, impl_->opt.imu_noise, impl_->stamp, impl_->opt.frames.imu));
}

void Publisher::gnss(const sensors::GnssSample& g) {
  const Impl& i = *impl_;
  if (g.has_position())
    i.fix.publish(fix_message(g, i.stamp, i.opt.frames.gnss));
  if (g.heading_rad)
    i.heading.publish(heading_message(g, i.stamp, i.opt.frames.gnss));
  if (g.v_ne)
    i.gnss_vel.publish(gnss_velocity_message(g, i.stamp, i.opt.frames.map));
  if (g.utc_unix_ns)
    i.time_ref.publish(time_reference_message(g, i.stamp));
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
