// metrics.json's `heading` block and the per-block NEES (docs/RUN.md): the world-z part of the last estimate's attitude
// error, its sign, and for a method with a covariance its own σ at the end and the 1-DOF heading
// NEES over the run, against estimates with a known heading error.
#include <gtest/gtest.h>

#include <cmath>

#include "app/suite.hpp"
#include "odometry/nees.hpp"
#include "sim/config.hpp"
#include "sim/so3.hpp"
#include "tests/support/imu_drives.hpp"

namespace raydar {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Reports the truth's pose with a heading error δ(t) = rate·t (the estimate turned clockwise of the
// truth for rate > 0) and, when `with_covariance`, a covariance whose heading σ is `sigma_rad`.
class HeadingOffset : public OdometryMethod {
 public:
  HeadingOffset(const Trajectory& truth, double rate, bool with_covariance, double sigma_rad)
      : truth_(truth), rate_(rate), cov_(with_covariance), sigma_(sigma_rad) {}
  std::string id() const override { return "offset"; }
  void set_calibration(const Calibration&) override {}
  void add_imu(const ImuSample&) override {}
  bool has_covariance() const override { return cov_; }
  std::optional<OdometryEstimate> add_radar(const RadarScan& scan) override {
    const StampedPose p = truth_.pose(scan.t_meas);
    OdometryEstimate e;
    e.t = scan.t_meas;
    e.p_W = p.p_W;
    e.q_W_B = so3::exp(Vec3(0, 0, -rate_ * scan.t_meas)) * p.q_W_B;
    e.v_W = truth_.state(scan.t_meas).v_W;
    e.has_covariance = cov_;
    e.P = 1e-4 * Eigen::Matrix<double, 9, 9>::Identity();
    e.P(8, 8) = sigma_ * sigma_;
    return e;
  }

 private:
  const Trajectory& truth_;
  double rate_;
  bool cov_;
  double sigma_;
};

// The method's metrics.json entry.
nlohmann::ordered_json metrics_of(const Trajectory& truth, double rate, bool with_covariance, double sigma) {
  const Config cfg = Config::from_string("{}", "empty.yaml");
  OdometrySuite suite({}, cfg.root().section("odometry"), 1,
                      {UserMethod{"offset", [&](std::uint64_t) {
                        return std::make_unique<HeadingOffset>(truth, rate, with_covariance, sigma);
                      }}});
  std::vector<MeasurementEvent> events;
  for (int k = 0; k <= 100; ++k) {  // scans at 0, 0.1, … 10 s
    MeasurementEvent ev;
    ev.kind = MeasurementEvent::Kind::radar;
    ev.scan.t_meas = ev.scan.stamp = ev.scan.arrival = 0.1 * k;
    events.push_back(ev);
  }
  suite.feed(events);
  return suite.evaluate(&truth)["offset"];
}

TEST(HeadingMetrics, TheFinalHeadingErrorHasItsSizeAndSignAndAFilterItsSigmaAndNees) {
  const Trajectory truth = test::curvy_drive(12.0, 0.0);
  // 0.3 °/s for 10 s: the last estimate is 3° clockwise of the truth.
  const auto m = metrics_of(truth, 0.3 * kDeg, true, 2.0 * kDeg);
  const auto& h = m["heading"];
  EXPECT_NEAR(h["final_error_deg"].get<double>(), 3.0, 1e-6);
  EXPECT_NEAR(h["final_sigma_deg"].get<double>(), 2.0, 1e-9);
  // Mean over t_k = 0.1 k of (0.3 k·0.1 / 2)² = 0.0225 · mean(t²), mean(t²) = Σ(0.1k)²/101 = 33.5.
  double mean_t2 = 0.0;
  for (int k = 0; k <= 100; ++k) mean_t2 += 0.01 * k * k / 101.0;
  EXPECT_NEAR(h["nees_mean"].get<double>(), 0.0225 * mean_t2, 1e-6);
  // The error is all heading: the attitude block's 3-DOF NEES is the heading's, position and
  // velocity have none, and the 9-DOF NEES (block-diagonal P) is their sum.
  EXPECT_NEAR(m["nees"]["attitude_mean"].get<double>(), 0.0225 * mean_t2, 1e-6);
  EXPECT_NEAR(m["nees"]["position_mean"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(m["nees"]["velocity_mean"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(m["nees"]["mean"].get<double>(), 0.0225 * mean_t2, 1e-6);
  // In the estimate's own axes the right world velocity is wrong by the heading error, to first
  // order [v]×δθ, which its P covers with |v|²σ_ψ², so its NEES is near the heading's (0.75): the
  // suite reports the run mean of nees_body_velocity (odometry/nees.hpp) of the very estimates.
  HeadingOffset method(truth, 0.3 * kDeg, true, 2.0 * kDeg);
  double body = 0.0, body9 = 0.0;
  for (int k = 0; k <= 100; ++k) {
    RadarScan scan;
    scan.t_meas = scan.stamp = scan.arrival = 0.1 * k;
    const OdometryEstimate e = *method.add_radar(scan);
    const TrajectoryState s = truth.state(e.t);
    body += nees_body_velocity(e, s.v_W, s.q_W_B) / 101.0;
    body9 += nees_with_body_velocity(e, s.p_W, s.v_W, s.q_W_B) / 101.0;
  }
  EXPECT_GT(body, 0.5);
  EXPECT_NEAR(m["nees"]["velocity_body_mean"].get<double>(), body, 1e-9 * body);
  EXPECT_NEAR(m["nees"]["mean_with_body_velocity"].get<double>(), body9, 1e-9 * body9);
  EXPECT_GT(body9, body);
  // Counter-clockwise is negative; a method without a covariance has only the error.
  const auto ccw = metrics_of(truth, -0.3 * kDeg, false, 0.0)["heading"];
  EXPECT_NEAR(ccw["final_error_deg"].get<double>(), -3.0, 1e-6);
  EXPECT_TRUE(ccw["final_sigma_deg"].is_null());
  EXPECT_TRUE(ccw["nees_mean"].is_null());
}

}  // namespace
}  // namespace raydar
