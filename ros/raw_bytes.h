#pragma once
// The message asvnav/RawBytes (ros/msg/RawBytes.msg, docs/ros.md "Topics": raw): one chunk of a
// device's bytes as the node received it. Debian's ROS 1 has no message generation for a package
// outside catkin, so the C++ type and its traits are written here as genmsg's C++ generator
// would write them: the same serialisation (header, two strings, a byte array), data type and
// MD5 sum (genmsg's: of "<Header's MD5> header\nstring device\nstring protocol\nuint8[] data";
// tests/ros/bag_test.py recomputes it with genmsg from RawBytes.msg), and the full definition
// (RawBytes.msg followed by std_msgs/Header's, raw_bytes_definition.h is made from the .msg file
// by CMake). Python reads it from a bag's connection header (rosbag generates the class). C++17.
#include <ros/message_traits.h>
#include <ros/serialization.h>
#include <std_msgs/Header.h>

#include <boost/shared_ptr.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "raw_bytes_definition.h"

namespace asvnav::rosnode {

struct RawBytes {
  std_msgs::Header header;
  std::string device;
  std::string protocol;
  std::vector<std::uint8_t> data;

  using Ptr = boost::shared_ptr<RawBytes>;
  using ConstPtr = boost::shared_ptr<const RawBytes>;
};

} // namespace asvnav::rosnode

namespace ros {
namespace message_traits {

template <> struct IsMessage<asvnav::rosnode::RawBytes> : TrueType {};
template <> struct IsMessage<const asvnav::rosnode::RawBytes> : TrueType {};
template <> struct HasHeader<asvnav::rosnode::RawBytes> : TrueType {};
template <> struct HasHeader<const asvnav::rosnode::RawBytes> : TrueType {};

template <> struct MD5Sum<asvnav::rosnode::RawBytes> {
  static const char* value() { return "648a63f8adadca637efba57e5f82da37"; }
  static const char* value(const asvnav::rosnode::RawBytes&) { return value(); }
  static const std::uint64_t static_value1 = 0x648a63f8adadca63ULL;
  static const std::uint64_t static_value2 = 0x7efba57e5f82da37ULL;
};

template <> struct DataType<asvnav::rosnode::RawBytes> {
  static const char* value() { return "asvnav/RawBytes"; }
  static const char* value(const asvnav::rosnode::RawBytes&) { return value(); }
};

template <> struct Definition<asvnav::rosnode::RawBytes> {
  static const char* value() {
    static const std::string d = std::string(asvnav::rosnode::kRawBytesMsg) + "\n" +
                                 std::string(80, '=') + "\nMSG: std_msgs/Header\n" +
                                 Definition<std_msgs::Header>::value();
    return d.c_str();
  }
  static const char* value(const asvnav::rosnode::RawBytes&) { return value(); }
};

} // namespace message_traits

namespace serialization {

template <> struct Serializer<asvnav::rosnode::RawBytes> {
  template <typename Stream, typename T> inline static void allInOne(Stream& stream, T m) {
    stream.next(m.header);
    stream.next(m.device);
    stream.next(m.protocol);
    stream.next(m.data);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};

} // namespace serialization
} // namespace ros
