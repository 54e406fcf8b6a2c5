#pragma once
// The ROS1 message types raydar writes and reads, instantiated with an allocator that C++20 accepts.
// Debian's generated message headers and ros/serialization.h name Allocator::rebind<U>::other, which
// C++20 removed from std::allocator. The messages take their allocator as a template parameter, so an
// allocator that is std::allocator plus that member gives the same layout and the same wire format
// (md5sum, definition and serialisation are templates over the allocator). Strings and vectors in
// these messages are therefore basic_string / vector with Allocator<T>, not std::string.
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <memory>
#include <string>

namespace raydar::rosmsg {

template <class T>
struct Allocator : std::allocator<T> {
  Allocator() = default;
  template <class U>
  Allocator(const Allocator<U>&) noexcept {}
  template <class U>
  struct rebind {
    using other = Allocator<U>;
  };
};

using String = std::basic_string<char, std::char_traits<char>, Allocator<char>>;
inline String str(const std::string& s) { return String(s.data(), s.size()); }
inline std::string str(const String& s) { return std::string(s.data(), s.size()); }

using PointCloud2 = sensor_msgs::PointCloud2_<Allocator<void>>;
using PointField = sensor_msgs::PointField_<Allocator<void>>;
using Imu = sensor_msgs::Imu_<Allocator<void>>;
using Odometry = nav_msgs::Odometry_<Allocator<void>>;
using TFMessage = tf2_msgs::TFMessage_<Allocator<void>>;
using TransformStamped = geometry_msgs::TransformStamped_<Allocator<void>>;
using Transform = geometry_msgs::Transform_<Allocator<void>>;

}  // namespace raydar::rosmsg
