#pragma once
// A short, time-ordered window of IMU samples (by header stamp) with interpolation: the AHRS
// orientation and the gyro at a radar scan's stamp, for the Doppler methods. Samples arrive in
// bag (arrival) order; a sample whose stamp does not increase is dropped and counted.
#include <cstddef>
#include <deque>
#include <optional>

#include "sim/measurements.hpp"

namespace raydar {

struct ImuAt {
  double t = 0.0;
  Vec3 gyro_rps = Vec3::Zero();    // IMU frame S
  Vec3 accel_mps2 = Vec3::Zero();  // IMU frame S
  bool has_orientation = false;
  Quat q_N_S = Quat::Identity();
  bool extrapolated = false;  // t outside the window: the nearest end sample, held
};

class ImuHistory {
 public:
  explicit ImuHistory(double keep_s = 2.0) : keep_s_(keep_s) {}

  // Appends a sample; returns false (and counts it) if its stamp does not increase.
  bool add(const ImuSample& s);
  bool empty() const { return samples_.empty(); }
  std::size_t size() const { return samples_.size(); }
  const ImuSample& back() const { return samples_.back(); }
  const ImuSample& front() const { return samples_.front(); }
  const std::deque<ImuSample>& samples() const { return samples_; }
  std::size_t dropped() const { return dropped_; }

  // Linear interpolation of rates, slerp of the orientation, between the samples bracketing t.
  // nullopt when empty.
  std::optional<ImuAt> at(double t) const;

 private:
  double keep_s_;
  std::deque<ImuSample> samples_;
  std::size_t dropped_ = 0;
};

}  // namespace raydar
