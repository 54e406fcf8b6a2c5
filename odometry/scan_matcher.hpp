#pragma once
// What the scan-matching methods add to OdometryMethod: their own loss-of-track verdict.
// diverged() latches true once divergence_streak registrations in a row have failed (no
// convergence within the iteration cap, too few correspondences, or a rejected jump); the method
// keeps running on its prior and marks those estimates non-fresh (docs/ODOMETRY_SCAN_MATCHING.md).
#include <cstddef>

#include "odometry/method.hpp"

namespace raydar {

class ScanMatcher : public OdometryMethod {
 public:
  virtual bool diverged() const = 0;
  virtual std::size_t failed_registrations() const = 0;
};

}  // namespace raydar
