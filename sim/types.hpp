#pragma once
// Shared plain types. Times are seconds (double) from scenario start; poses are Eigen types named
// T_A_B for "pose of frame B expressed in frame A" (maps B coordinates into A).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <numbers>
#include <vector>

namespace raydar {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
using Iso3 = Eigen::Isometry3d;

// π and one degree in radians: the one angle constant (config keys in degrees end in _deg).
inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDeg = kPi / 180.0;

// Standard gravity in the world frame W (x east, y north, z up).
inline constexpr double kGravity = 9.80665;
inline Vec3 gravity_W() { return Vec3(0.0, 0.0, -kGravity); }

// One pose of the body frame in the world frame at time t: the row of a TUM file.
struct StampedPose {
  double t = 0.0;
  Vec3 p_W = Vec3::Zero();
  Quat q_W_B = Quat::Identity();

  Iso3 T_W_B() const {
    Iso3 T = Iso3::Identity();
    T.linear() = q_W_B.toRotationMatrix();
    T.translation() = p_W;
    return T;
  }
};

using PoseTrajectory = std::vector<StampedPose>;

inline Iso3 make_iso(const Quat& q, const Vec3& p) {
  Iso3 T = Iso3::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = p;
  return T;
}

}  // namespace raydar
