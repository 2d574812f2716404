#include "messages.h"

#include <cmath>

#include "asvnav/filter/state.h"
#include "frames.h"

namespace asvnav::rosnode {

namespace {

using filter::StateID;

constexpr double kTwoPi = 6.283185307179586476925286766559; // core/units.h is C++20

// A covariance into a message's array, row-major as ROS stores it.
template <std::size_t N, typename M> void put(boost::array<double, N>& out, const M& m) {
  static_assert(M::RowsAtCompileTime * M::ColsAtCompileTime == N);
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      out[static_cast<std::size_t>(r * m.cols() + c)] = m(r, c);
}

geometry_msgs::Vector3 vec(const Vector3d& v) {
  geometry_msgs::Vector3 m;
  m.x = v(0);
  m.y = v(1);
  m.z = v(2);
  return m;
}

geometry_msgs::Quaternion quat(const Eigen::Quaterniond& q) {
  geometry_msgs::Quaternion m;
  m.x = q.x();
  m.y = q.y();
  m.z = q.z();
  m.w = q.w();
  return m;
}

// A covariance with NaN entries (not known) -> zeros, as ROS has no "unknown" for it.
Matrix3d known(const Matrix3d& P) {
  return P.allFinite() ? P : Matrix3d::Zero();
}

} // namespace

ros::Time Stamper::operator()(TimeNs host_ns) const {
  ros::Time t;
  t.fromNSec(static_cast<std::uint64_t>(host_ns + offset_ns_));
  return t;
}

TimeNs stamp_ns(const ros::Time& t) {
  return static_cast<TimeNs>(t.toNSec());
}

RawBytes raw_message(const std::string& device, const std::string& protocol, TimeNs t_ns,
                     const std::uint8_t* bytes, std::size_t n, const Stamper& st) {
  RawBytes m;
  m.header.stamp = st(t_ns);
  m.device = device;
  m.protocol = protocol;
  m.data.assign(bytes, bytes + n);
  return m;
}

geometry_msgs::Vector3Stamped inclinometer_message(const sensors::InclinometerSample& s,
                                                   const Stamper& st, const std::string& frame) {
  geometry_msgs::Vector3Stamped m;
  m.header.stamp = st(s.t_ns);
  m.header.frame_id = frame;
  m.vector = vec(rep103::flu_from_frd(s.f_b));
  return m;
}

GnssMessages gnss_messages(const sensors::GnssSample& g, const Stamper& st, const FrameIds& f) {
  GnssMessages m;
  if (g.has_position())
    m.fix = fix_message(g, st, f.gnss);
  if (g.heading_rad)
    m.heading = heading_message(g, st, f.gnss);
  if (g.v_ne)
    m.velocity = gnss_velocity_message(g, st, f.map);
  if (g.utc_unix_ns)
    m.time_reference = time_reference_message(g, st);
  return m;
}

sensors::ImuSample imu_sample_from(const sensor_msgs::Imu& m) {
  sensors::ImuSample s;
  s.t_ns = stamp_ns(m.header.stamp);
  const auto v = [](const geometry_msgs::Vector3& x) { return Vector3d(x.x, x.y, x.z); };
  s.gyro_b = rep103::flu_from_frd(v(m.angular_velocity)); // the reflection is its own inverse
  s.accel_b = rep103::flu_from_frd(v(m.linear_acceleration));
  s.n_valid = s.n_expected = 1;
  return s;
}

Vector3d specific_force_from(const geometry_msgs::Vector3Stamped& m) {
  return rep103::flu_from_frd(Vector3d(m.vector.x, m.vector.y, m.vector.z));
}

void add_fix(const sensor_msgs::NavSatFix& m, sensors::GnssSample& g) {
  using S = sensor_msgs::NavSatStatus;
  g.fix = m.status.status == S::STATUS_FIX        ? FixQuality::kAutonomous
          : m.status.status == S::STATUS_SBAS_FIX ? FixQuality::kDgps
          : m.status.status == S::STATUS_GBAS_FIX ? FixQuality::kRtkFixed
                                                  : FixQuality::kNone;
  if (g.fix == FixQuality::kNone)
    return;
  g.geodetic = geo::GeodeticPoint{m.latitude, m.longitude, m.altitude};
  // ENU variances: east [0], north [4], up [8].
  const auto& c = m.position_covariance;
  g.sigma_p_n = Vector3d(std::sqrt(c[4]), std::sqrt(c[0]), std::sqrt(c[8]));
  g.sigma_from_gst =
      m.position_covariance_type == sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
}

void add_heading(const sensor_msgs::Imu& m, sensors::GnssSample& g) {
  const Eigen::Quaterniond q(m.orientation.w, m.orientation.x, m.orientation.y, m.orientation.z);
  const Matrix3d R_nb = rep103::R_nb_from_enu_flu(q.normalized());
  const double heading = std::atan2(R_nb(1, 0), R_nb(0, 0)); // ZYX yaw of R_nb, (-pi, pi]
  g.heading_rad = heading < 0.0 ? heading + kTwoPi : heading;
  g.heading_sigma_rad = std::sqrt(m.orientation_covariance[8]);
}

void add_velocity(const geometry_msgs::TwistWithCovarianceStamped& m, sensors::GnssSample& g) {
  g.v_ne = Vector2d(m.twist.twist.linear.y, m.twist.twist.linear.x);
  g.v_sigma_m_per_s = std::sqrt(m.twist.covariance[0]);
}

std::optional<filter::ThrusterMeasurement> thruster_from(const sensor_msgs::JointState& m,
                                                         const std::string& joint) {
  for (std::size_t i = 0; i < m.name.size(); ++i)
    if (m.name[i] == joint && i < m.position.size() && i < m.effort.size()) {
      filter::ThrusterMeasurement t;
      t.t_ns = stamp_ns(m.header.stamp);
      t.alpha_rad = m.position[i];
      t.f_N = m.effort[i];
      return t;
    }
  return std::nullopt;
}

sensor_msgs::Imu imu_message(const sensors::ImuSample& s, const ImuNoise& n, const Stamper& st,
                             const std::string& frame) {
  sensor_msgs::Imu m;
  m.header.stamp = st(s.t_ns);
  m.header.frame_id = frame;
  m.orientation.w = 1.0;
  m.orientation_covariance[0] = -1.0; // no orientation (sensor_msgs/Imu)
  m.angular_velocity = vec(rep103::flu_from_frd(s.gyro_b));
  m.linear_acceleration = vec(rep103::flu_from_frd(s.accel_b));
  const Matrix3d T = rep103::flu_from_frd();
  put(m.angular_velocity_covariance,
      rep103::transform_covariance(T, Matrix3d::Identity() * n.gyro_rad_s * n.gyro_rad_s));
  put(m.linear_acceleration_covariance,
      rep103::transform_covariance(T, Matrix3d::Identity() * n.accel_m_s2 * n.accel_m_s2));
  return m;
}

sensor_msgs::NavSatFix fix_message(const sensors::GnssSample& g, const Stamper& st,
                                   const std::string& frame) {
  sensor_msgs::NavSatFix m;
  m.header.stamp = st(g.t_ns);
  m.header.frame_id = frame;
  using S = sensor_msgs::NavSatStatus;
  m.status.status = g.fix == FixQuality::kNone         ? S::STATUS_NO_FIX
                    : g.fix == FixQuality::kAutonomous ? S::STATUS_FIX
                                                       : S::STATUS_GBAS_FIX; // DGPS, RTK
  m.status.service = S::SERVICE_GPS;
  if (g.geodetic) {
    m.latitude = g.geodetic->lat_deg;
    m.longitude = g.geodetic->lon_deg;
    m.altitude = g.geodetic->h_m;
  }
  const Vector3d var = g.sigma_p_n.cwiseProduct(g.sigma_p_n);
  put(m.position_covariance,
      rep103::transform_covariance(rep103::enu_from_ned(), Matrix3d(var.asDiagonal())));
  m.position_covariance_type = g.sigma_from_gst
                                   ? sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN
                                   : sensor_msgs::NavSatFix::COVARIANCE_TYPE_APPROXIMATED;
  return m;
}

sensor_msgs::Imu heading_message(const sensors::GnssSample& g, const Stamper& st,
                                 const std::string& frame) {
  sensor_msgs::Imu m;
  m.header.stamp = st(g.t_ns);
  m.header.frame_id = frame;
  const double heading = g.heading_rad.value_or(0.0);
  const Vector3d rpy = rep103::euler_enu_flu_from_ned_frd(Vector3d(0.0, 0.0, heading));
  m.orientation = quat(Eigen::Quaterniond(Eigen::AngleAxisd(rpy(2), Vector3d::UnitZ())));
  const double s = g.heading_sigma_rad.value_or(kNaN);
  m.orientation_covariance[0] = 1e6;
  m.orientation_covariance[4] = 1e6;
  m.orientation_covariance[8] = s * s;
  m.angular_velocity_covariance[0] = -1.0;
  m.linear_acceleration_covariance[0] = -1.0;
  return m;
}

geometry_msgs::TwistWithCovarianceStamped
gnss_velocity_message(const sensors::GnssSample& g, const Stamper& st, const std::string& frame) {
  geometry_msgs::TwistWithCovarianceStamped m;
  m.header.stamp = st(g.t_ns);
  m.header.frame_id = frame;
  const Vector2d v = g.v_ne.value_or(Vector2d::Zero());
  m.twist.twist.linear = vec(rep103::enu_from_ned(Vector3d(v(0), v(1), 0.0)));
  const double s = g.v_sigma_m_per_s.value_or(kNaN);
  // East and north known; up, and the angular part, not measured.
  Eigen::Matrix<double, 6, 6> C = Eigen::Matrix<double, 6, 6>::Zero();
  C(0, 0) = C(1, 1) = s * s;
  C(2, 2) = C(3, 3) = C(4, 4) = C(5, 5) = 1e6;
  put(m.twist.covariance, C);
  return m;
}

sensor_msgs::TimeReference time_reference_message(const sensors::GnssSample& g, const Stamper& st) {
  sensor_msgs::TimeReference m;
  m.header.stamp = st(g.t_ns);
  m.time_ref.fromNSec(static_cast<std::uint64_t>(g.utc_unix_ns.value_or(0)));
  m.source = "gnss";
  return m;
}

sensor_msgs::JointState thruster_message(const filter::ThrusterMeasurement& t, const Stamper& st) {
  sensor_msgs::JointState m;
  m.header.stamp = st(t.t_ns);
  m.name = {"thruster"};
  m.position = {t.alpha_rad};
  m.effort = {t.f_N};
  return m;
}

nav_msgs::Odometry odometry_message(const filter::Estimate& e, const Stamper& st,
                                    const FrameIds& f) {
  nav_msgs::Odometry m;
  m.header.stamp = st(e.t_ns);
  m.header.frame_id = f.map;
  m.child_frame_id = f.base;
  const Vector3d p_n = e.x.segment<3>(StateID::kPos);
  const Vector3d p_enu = rep103::enu_from_ned(p_n);
  m.pose.pose.position.x = p_enu(0);
  m.pose.pose.position.y = p_enu(1);
  m.pose.pose.position.z = p_enu(2);
  m.pose.pose.orientation =
      quat(rep103::orientation_enu_flu_from_euler(e.x.segment<3>(StateID::kAtt)));
  put(m.pose.covariance,
      rep103::pose_covariance_enu_flu(known(e.P_pos), known(e.P_att), known(e.P_pos_att)));
  m.twist.twist.linear = vec(rep103::flu_from_frd(e.x.segment<3>(StateID::kVel)));
  m.twist.twist.angular = vec(rep103::flu_from_frd(e.x.segment<3>(StateID::kRate)));
  const Vector3d s_w = e.sigma.segment<3>(StateID::kRate);
  put(m.twist.covariance, rep103::twist_covariance_flu(
                              known(e.P_vel), known(Matrix3d(s_w.cwiseProduct(s_w).asDiagonal()))));
  return m;
}

geometry_msgs::PoseWithCovarianceStamped pose_message(const nav_msgs::Odometry& o) {
  geometry_msgs::PoseWithCovarianceStamped m;
  m.header = o.header;
  m.pose = o.pose;
  return m;
}

geometry_msgs::TransformStamped transform_message(const nav_msgs::Odometry& o) {
  geometry_msgs::TransformStamped m;
  m.header = o.header;
  m.child_frame_id = o.child_frame_id;
  m.transform.translation.x = o.pose.pose.position.x;
  m.transform.translation.y = o.pose.pose.position.y;
  m.transform.translation.z = o.pose.pose.position.z;
  m.transform.rotation = o.pose.pose.orientation;
  return m;
}

geometry_msgs::TransformStamped lever_arm_transform(const Vector3d& r_b, const std::string& parent,
                                                    const std::string& child,
                                                    const ros::Time& stamp) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = stamp;
  m.header.frame_id = parent;
  m.child_frame_id = child;
  m.transform.translation = vec(rep103::flu_from_frd(r_b));
  m.transform.rotation.w = 1.0;
  return m;
}

sensor_msgs::NavSatFix origin_message(const geo::GeodeticPoint& p, const ros::Time& stamp,
                                      const std::string& frame) {
  sensor_msgs::NavSatFix m;
  m.header.stamp = stamp;
  m.header.frame_id = frame;
  m.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  m.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
  m.latitude = p.lat_deg;
  m.longitude = p.lon_deg;
  m.altitude = p.h_m;
  m.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN;
  return m;
}

tf2_msgs::TFMessage lever_arm_transforms(const PublisherOptions& o, const ros::Time& stamp) {
  tf2_msgs::TFMessage m;
  m.transforms = {lever_arm_transform(o.imu_lever_arm_b_m, o.frames.base, o.frames.imu, stamp),
                  lever_arm_transform(o.gnss_lever_arm_b_m, o.frames.base, o.frames.gnss, stamp)};
  return m;
}

diagnostic_msgs::DiagnosticArray diagnostics_message(const DiagnosticReport& r,
                                                     const ros::Time& stamp) {
  diagnostic_msgs::DiagnosticStatus d;
  d.name = "asvnav: navigation";
  d.hardware_id = "asvnav";
  d.level = static_cast<std::uint8_t>(r.level);
  d.message = r.message;
  for (const auto& [k, v] : r.values) {
    diagnostic_msgs::KeyValue kv;
    kv.key = k;
    kv.value = v;
    d.values.push_back(kv);
  }
  diagnostic_msgs::DiagnosticArray a;
  a.header.stamp = stamp;
  a.status.push_back(d);
  return a;
}

} // namespace asvnav::rosnode
