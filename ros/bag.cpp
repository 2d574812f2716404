#include "bag.h"

#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>

#include <algorithm>

#include "asvnav/core/error.h"
#include "messages.h"

namespace asvnav::rosnode {

namespace {

std::string abs_topic(const char* t) {
  return t[0] == '/' ? std::string(t) : "/" + std::string(t);
}

} // namespace

struct BagWriter::Impl {
  Impl(const std::string& p, const PublisherOptions& o)
      : path(p), opt(o), stamp(o.ros_minus_host_ns) {}

  // The next record time: the current receive time, or 1 ns after the last record.
  ros::Time next_time() {
    const TimeNs t = std::max(now_ns + opt.ros_minus_host_ns, last_ns + 1);
    last_ns = t;
    ros::Time r;
    r.fromNSec(static_cast<std::uint64_t>(t));
    return r;
  }
  template <typename M> void write(const char* topic, const M& m) {
    try {
      bag.write(abs_topic(topic), next_time(), m);
    } catch (const rosbag::BagException& e) {
      throw FileError(path + ": " + e.what());
    }
    ++count;
  }

  std::string path;
  PublisherOptions opt;
  Stamper stamp;
  rosbag::Bag bag;
  TimeNs now_ns = 0;
  TimeNs last_ns = 0;
  std::uint64_t count = 0;
};

BagWriter::BagWriter(const std::string& path, const PublisherOptions& o)
    : impl_(std::make_unique<Impl>(path, o)) {
  try {
    impl_->bag.open(path, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw FileError(path + ": cannot create the bag: " + e.what());
  }
}

BagWriter::~BagWriter() {
  try {
    close();
  } catch (...) { // close() reports it when called
  }
}

void BagWriter::at(TimeNs host_ns) {
  impl_->now_ns = host_ns;
}

void BagWriter::raw(const std::string& device, const std::string& protocol, TimeNs t_ns,
                    const std::uint8_t* bytes, std::size_t n) {
  impl_->write(topic::kRaw, raw_message(device, protocol, t_ns, bytes, n, impl_->stamp));
}

void BagWriter::imu(const sensors::ImuSample& s, const sensors::InclinometerSample& incl) {
  Impl& i = *impl_;
  i.write(topic::kImu, imu_message(s, i.opt.imu_noise, i.stamp, i.opt.frames.imu));
  i.write(topic::kInclinometer, inclinometer_message(incl, i.stamp, i.opt.frames.imu));
}

void BagWriter::gnss(const sensors::GnssSample& g) {
  Impl& i = *impl_;
  const GnssMessages m = gnss_messages(g, i.stamp, i.opt.frames);
  if (m.fix)
    i.write(topic::kFix, *m.fix);
  if (m.heading)
    i.write(topic::kHeading, *m.heading);
  if (m.velocity)
    i.write(topic::kGnssVelocity, *m.velocity);
  if (m.time_reference)
    i.write(topic::kTimeReference, *m.time_reference);
}

void BagWriter::thruster(const filter::ThrusterMeasurement& m) {
  impl_->write(topic::kThruster, thruster_message(m, impl_->stamp));
}

void BagWriter::estimate(const filter::Estimate& e) {
  Impl& i = *impl_;
  const nav_msgs::Odometry o = odometry_message(e, i.stamp, i.opt.frames);
  i.write(topic::kOdometry, o);
  i.write(topic::kPose, pose_message(o));
  tf2_msgs::TFMessage tf;
  tf.transforms.push_back(transform_message(o));
  i.write(topic::kTf, tf);
}

void BagWriter::map_origin(const geo::GeodeticPoint& p) {
  Impl& i = *impl_;
  ros::Time t;
  t.fromNSec(static_cast<std::uint64_t>(std::max<TimeNs>(i.now_ns + i.opt.ros_minus_host_ns, 1)));
  i.write(topic::kMapOrigin, origin_message(p, t, i.opt.frames.map));
  i.write(topic::kTfStatic, lever_arm_transforms(i.opt, t));
}

void BagWriter::close() {
  if (!impl_->bag.isOpen())
    return;
  try {
    impl_->bag.close();
  } catch (const rosbag::BagException& e) {
    throw FileError(impl_->path + ": " + e.what());
  }
}

std::uint64_t BagWriter::messages() const {
  return impl_->count;
}

namespace {

// Opens a bag for reading; rosbag's exceptions (not a bag, truncated, unindexed) as FileError.
void open_bag(rosbag::Bag& bag, const std::string& path) {
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagUnindexedException&) {
    throw FileError(path + ": the bag has no index (truncated, or not closed by its writer; "
                           "`rosbag reindex` rebuilds it)");
  } catch (const rosbag::BagException& e) {
    throw FileError(path + ": not a readable bag: " + e.what());
  }
}

// The message of type M, or a FileError naming the bag and topic.
template <typename M>
boost::shared_ptr<M> as(const rosbag::MessageInstance& m, const std::string& path) {
  boost::shared_ptr<M> p;
  try {
    p = m.instantiate<M>();
  } catch (const std::exception& e) {
    throw FileError(path + ": message on " + m.getTopic() + " at " +
                    std::to_string(m.getTime().toNSec()) + " ns cannot be read: " + e.what());
  }
  if (!p)
    throw FileError(path + ": topic " + m.getTopic() + " has type " + m.getDataType() + ", not " +
                    ros::message_traits::DataType<M>::value());
  return p;
}

// Reads every message of `topics` in time order; rosbag's read errors as FileError.
void read_topics(const std::string& path, const std::vector<std::string>& topics,
                 const std::function<void(const rosbag::MessageInstance&)>& fn) {
  rosbag::Bag bag;
  open_bag(bag, path);
  try {
    rosbag::View view(bag, rosbag::TopicQuery(topics));
    for (const rosbag::MessageInstance& m : view)
      fn(m);
  } catch (const rosbag::BagException& e) {
    throw FileError(path + ": " + e.what());
  }
}

} // namespace

void read_raw_chunks(const std::string& path, const std::string& topic,
                     const std::function<void(const BagChunk&)>& fn) {
  std::uint64_t n = 0;
  BagChunk c;
  read_topics(path, {topic}, [&](const rosbag::MessageInstance& m) {
    const auto r = as<RawBytes>(m, path);
    c.device = r->device;
    c.protocol = r->protocol;
    c.t_ns = stamp_ns(r->header.stamp);
    c.bytes = r->data;
    fn(c);
    ++n;
  });
  if (n == 0)
    throw FileError(path + ": no messages on " + topic +
                    " (asvnav/RawBytes, the node's raw bytes: docs/ros.md)");
}

bool bag_has_topic(const std::string& path, const std::string& topic) {
  rosbag::Bag bag;
  open_bag(bag, path);
  rosbag::View view(bag, rosbag::TopicQuery(topic));
  return view.size() > 0;
}

void read_fusion_inputs(const std::string& path, const FusionTopics& t, const FusionInputs& in) {
  std::vector<std::string> topics = {t.imu, t.fix, t.heading, t.velocity, t.thruster};
  if (!t.inclinometer.empty())
    topics.push_back(t.inclinometer);
  std::uint64_t imu = 0;
  read_topics(path, topics, [&](const rosbag::MessageInstance& m) {
    const std::string& name = m.getTopic();
    if (name == t.imu) {
      in.imu(imu_sample_from(*as<sensor_msgs::Imu>(m, path)));
      ++imu;
    } else if (name == t.inclinometer) {
      const auto v = as<geometry_msgs::Vector3Stamped>(m, path);
      in.inclinometer(stamp_ns(v->header.stamp), specific_force_from(*v));
    } else if (name == t.fix) {
      in.gnss(gnss_part(*as<sensor_msgs::NavSatFix>(m, path), add_fix));
    } else if (name == t.heading) {
      in.gnss(gnss_part(*as<sensor_msgs::Imu>(m, path), add_heading));
    } else if (name == t.velocity) {
      in.gnss(gnss_part(*as<geometry_msgs::TwistWithCovarianceStamped>(m, path), add_velocity));
    } else if (name == t.thruster) {
      if (const auto th = thruster_from(*as<sensor_msgs::JointState>(m, path), t.thruster_joint))
        in.thruster(*th);
    }
  });
  if (imu == 0)
    throw FileError(path + ": no IMU messages on " + t.imu + " (sensor_msgs/Imu)");
}

} // namespace asvnav::rosnode
