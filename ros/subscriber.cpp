#include "subscriber.h"

#include <ros/ros.h>

#include "messages.h"

namespace asvnav::rosnode {

struct Subscriber::Impl {
  Impl(const FusionInputs& i, bool inclinometer, const std::string& j) : in(i), joint(j) {
    ros::NodeHandle nh;
    // Queues of 2 s at the sensors' rates: a slow callback drops nothing in a burst.
    subs.push_back(nh.subscribe(topic::kImu, 400, &Impl::on_imu, this));
    if (inclinometer)
      subs.push_back(nh.subscribe(topic::kInclinometer, 400, &Impl::on_incl, this));
    subs.push_back(nh.subscribe(topic::kFix, 20, &Impl::on_fix, this));
    subs.push_back(nh.subscribe(topic::kHeading, 20, &Impl::on_heading, this));
    subs.push_back(nh.subscribe(topic::kGnssVelocity, 20, &Impl::on_vel, this));
    subs.push_back(nh.subscribe(topic::kThruster, 50, &Impl::on_thruster, this));
  }
  void on_imu(const sensor_msgs::Imu::ConstPtr& m) { in.imu(imu_sample_from(*m)); }
  void on_incl(const geometry_msgs::Vector3Stamped::ConstPtr& m) {
    in.inclinometer(stamp_ns(m->header.stamp), specific_force_from(*m));
  }
  void on_fix(const sensor_msgs::NavSatFix::ConstPtr& m) { in.gnss(gnss_part(*m, add_fix)); }
  void on_heading(const sensor_msgs::Imu::ConstPtr& m) { in.gnss(gnss_part(*m, add_heading)); }
  void on_vel(const geometry_msgs::TwistWithCovarianceStamped::ConstPtr& m) {
    in.gnss(gnss_part(*m, add_velocity));
  }
  void on_thruster(const sensor_msgs::JointState::ConstPtr& m) {
    if (const auto t = thruster_from(*m, joint))
      in.thruster(*t);
  }

  FusionInputs in;
  std::string joint;
  std::vector<ros::Subscriber> subs;
};

Subscriber::Subscriber(const FusionInputs& in, bool inclinometer, const std::string& joint)
    : impl_(std::make_unique<Impl>(in, inclinometer, joint)) {}

Subscriber::~Subscriber() = default;

} // namespace asvnav::rosnode
