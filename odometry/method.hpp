#pragma once
// The interface every odometry method implements. A method sees only the measurement stream, in
// the order a bag replay gives it (by arrival time), plus the calibration (/tf_static). It never
// sees truth (docs/ARCHITECTURE.md, rule 2). For each radar scan it returns at most one estimate of the body
// pose; the estimate's time `t` is the instant the method claims the pose is for (e.g. the scan's
// stamp, or its arrival for a filter that fuses late scans as if measured on arrival).
#include <memory>
#include <optional>
#include <string>

#include "sim/measurements.hpp"
#include "sim/types.hpp"

namespace raydar {

struct OdometryEstimate {
  double t = 0.0;
  Vec3 p_W = Vec3::Zero();
  Quat q_W_B = Quat::Identity();
  Vec3 v_W = Vec3::Zero();
  bool has_velocity = false;
  // Covariance of [δp_W, δv_W, δθ] (9×9) when the method has one (filters). δθ is the attitude
  // error in the world frame: R_true = Exp(δθ) · R_est.
  bool has_covariance = false;
  Eigen::Matrix<double, 9, 9> P = Eigen::Matrix<double, 9, 9>::Zero();
  // False when the method could not produce a fresh estimate for this scan (too few points, failed
  // registration) and repeats/propagates its last one.
  bool fresh = true;
};

class ScanProducts;  // odometry/scan_products.hpp

class OdometryMethod {
 public:
  virtual ~OdometryMethod() = default;
  virtual std::string id() const = 0;
  virtual void set_calibration(const Calibration& calib) = 0;
  virtual void add_imu(const ImuSample& sample) = 0;
  virtual std::optional<OdometryEstimate> add_radar(const RadarScan& scan) = 0;
  // Whether the method reports a covariance (NEES is computed only then).
  virtual bool has_covariance() const { return false; }
  // The method's own verdict that it lost track (e.g. a streak of failed registrations); the
  // pipeline also applies its APE rule (docs/RUN.md).
  virtual bool diverged() const { return false; }

  // The products of the scan the next add_radar() gets, shared with the other methods fed the same
  // scan (odometry/scan_products.hpp), or nullptr. A built-in method takes what it needs from them
  // instead of making it again; other methods may ignore them. The suite sets them around each
  // add_radar() call, from the method's own task.
  void share_products(ScanProducts* products) { products_ = products; }

 protected:
  ScanProducts* products_ = nullptr;
};

}  // namespace raydar
