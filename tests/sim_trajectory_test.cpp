// The continuous-time truth: analytic derivatives, integration consistency, fitting accuracy.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/so3.hpp"
#include "sim/trajectory.hpp"

using namespace raydar;

namespace {

// A curvy 3D path at 5–10 m/s: a Lissajous-like curve with heading along the velocity and gentle
// roll and pitch oscillations.
StampedPose analytic_pose(double t) {
  StampedPose p;
  p.t = t;
  p.p_W = Vec3(300.0 * std::sin(0.025 * t), 200.0 * std::sin(0.04 * t + 0.3), 5.0 * std::sin(0.05 * t));
  const double yaw = 0.5 * std::sin(0.1 * t) + 0.02 * t;
  const double pitch = 0.05 * std::sin(0.3 * t);
  const double roll = 0.04 * std::cos(0.7 * t);
  p.q_W_B = Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
            Eigen::AngleAxisd(roll, Vec3::UnitX());
  return p;
}

Trajectory fit_analytic(double duration, double dt) {
  PoseTrajectory s;
  const int n = static_cast<int>(std::round(duration / dt));
  for (int i = 0; i <= n; ++i) s.push_back(analytic_pose(i * dt));
  return Trajectory::fit(s);
}

}  // namespace

TEST(Trajectory, AnalyticDerivativesMatchCentralFiniteDifferences) {
  const Trajectory tr = fit_analytic(60.0, 0.05);
  const double h = 1e-4;
  for (double t = 1.013; t < 59.0; t += 3.37) {
    const TrajectoryState s = tr.state(t);
    const TrajectoryState sp = tr.state(t + h), sm = tr.state(t - h);
    const Vec3 v_fd = (sp.p_W - sm.p_W) / (2 * h);
    const Vec3 a_fd = (sp.v_W - sm.v_W) / (2 * h);
    // body rate: R(t)ᵀ Ṙ(t) ≈ Log(R(t−h)ᵀ R(t+h)) / 2h
    const Vec3 w_fd = so3::log(sm.q_W_B.conjugate() * sp.q_W_B) / (2 * h);
    const Vec3 alpha_fd = (sp.omega_B - sm.omega_B) / (2 * h);
    EXPECT_LT((s.v_W - v_fd).norm(), 1e-6 * std::max(1.0, s.v_W.norm())) << t;
    EXPECT_LT((s.a_W - a_fd).norm(), 1e-6 * std::max(1.0, s.a_W.norm())) << t;
    EXPECT_LT((s.omega_B - w_fd).norm(), 1e-6 * std::max(1.0, s.omega_B.norm())) << t;
    EXPECT_LT((s.alpha_B - alpha_fd).norm(), 1e-6 * std::max(1.0, s.alpha_B.norm())) << t;
  }
}

TEST(Trajectory, Rk4IntegrationOfItsOwnDerivativesReproducesThePose) {
  // 300 s of the curvy path at 1 kHz: integrate ṗ = v, v̇ = a, Ṙ = R [ω]× and compare.
  const Trajectory tr = fit_analytic(300.0, 0.02);
  const double dt = 1e-3;
  TrajectoryState s0 = tr.state(0.0);
  Vec3 p = s0.p_W, v = s0.v_W;
  Quat q = s0.q_W_B;
  const double speed = s0.v_W.norm();
  EXPECT_GT(speed, 4.0);
  for (int i = 0; i < 300000; ++i) {
    const double t = i * dt;
    const TrajectoryState k1s = tr.state(t), k2s = tr.state(t + dt / 2), k4s = tr.state(t + dt);
    // Translation: v and a at t, t+dt/2, t+dt (RK4 on the linear system with exact a(t)).
    const Vec3 k1p = v, k1v = k1s.a_W;
    const Vec3 k2p = v + dt / 2 * k1v, k2v = k2s.a_W;
    const Vec3 k3p = v + dt / 2 * k2v, k3v = k2s.a_W;
    const Vec3 k4p = v + dt * k3v, k4v = k4s.a_W;
    p += dt / 6 * (k1p + 2 * k2p + 2 * k3p + k4p);
    v += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    // Rotation: RK4 on the body-rate quaternion ODE q̇ = ½ q ⊗ (0, ω).
    auto qdot = [](const Quat& qq, const Vec3& w) {
      Quat o = qq * Quat(0, w.x(), w.y(), w.z());
      o.coeffs() *= 0.5;
      return o.coeffs();
    };
    const Eigen::Vector4d c1 = qdot(q, k1s.omega_B);
    Quat q2; q2.coeffs() = q.coeffs() + dt / 2 * c1;
    const Eigen::Vector4d c2 = qdot(q2, k2s.omega_B);
    Quat q3; q3.coeffs() = q.coeffs() + dt / 2 * c2;
    const Eigen::Vector4d c3 = qdot(q3, k2s.omega_B);
    Quat q4; q4.coeffs() = q.coeffs() + dt * c3;
    const Eigen::Vector4d c4 = qdot(q4, k4s.omega_B);
    q.coeffs() += dt / 6 * (c1 + 2 * c2 + 2 * c3 + c4);
    q.normalize();
  }
  const TrajectoryState end = tr.state(300.0);
  EXPECT_LT((p - end.p_W).norm(), 1e-3);
  EXPECT_LT(so3::angle(q.conjugate() * end.q_W_B), 1e-4);
}

TEST(Trajectory, FitReproducesAKnownSmoothPathBetweenSamples) {
  // 100 Hz samples of the analytic path. Interpolating cubic spline error ≤ (5/384) h⁴ max|p⁗|;
  // here max|p⁗| ≈ 300·0.025⁴ + 200·0.04⁴ ≈ 6.3e-4 m/s⁴, so the bound is ~1e-12 m: we assert 1e-6 m
  // (float-level noise of the fit) and 1e-6 rad for rotation.
  const double dt = 0.01;
  const Trajectory tr = fit_analytic(60.0, dt);
  double worst_p = 0, worst_q = 0;
  for (double t = 0.5; t < 59.5; t += 0.1237) {
    const StampedPose a = analytic_pose(t);
    const StampedPose b = tr.pose(t);
    worst_p = std::max(worst_p, (a.p_W - b.p_W).norm());
    worst_q = std::max(worst_q, so3::angle(a.q_W_B.conjugate() * b.q_W_B));
  }
  EXPECT_LT(worst_p, 1e-6);
  EXPECT_LT(worst_q, 1e-6);
}

TEST(Trajectory, FitPassesThroughEverySample) {
  const double dt = 0.05;
  PoseTrajectory s;
  for (int i = 0; i <= 400; ++i) s.push_back(analytic_pose(i * dt));
  const Trajectory tr = Trajectory::fit(s);
  for (const auto& p : s) {
    const StampedPose q = tr.pose(p.t);
    EXPECT_LT((q.p_W - p.p_W).norm(), 1e-9);
    EXPECT_LT(so3::angle(q.q_W_B.conjugate() * p.q_W_B), 1e-9);
  }
}

TEST(Trajectory, StandstillGivesZeroVelocityAndRate) {
  PoseTrajectory s;
  for (int i = 0; i <= 100; ++i) {
    StampedPose p;
    p.t = 0.01 * i;
    p.p_W = Vec3(1, 2, 3);
    p.q_W_B = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()));
    s.push_back(p);
  }
  const Trajectory tr = Trajectory::fit(s);
  const TrajectoryState st = tr.state(0.437);
  EXPECT_LT(st.v_W.norm(), 1e-12);
  EXPECT_LT(st.a_W.norm(), 1e-9);  // 1/h² amplifies round-off of the control points
  EXPECT_LT(st.omega_B.norm(), 1e-12);
  EXPECT_LT(st.alpha_B.norm(), 1e-9);
}

TEST(Trajectory, QueryOutsideSpanIsAClearError) {
  const Trajectory tr = fit_analytic(10.0, 0.1);
  EXPECT_NO_THROW(tr.state(0.0));
  EXPECT_NO_THROW(tr.state(10.0));
  try {
    tr.state(10.5);
    FAIL() << "expected TrajectoryRangeError";
  } catch (const TrajectoryRangeError& e) {
    EXPECT_NE(std::string(e.what()).find("outside its span"), std::string::npos);
  }
  EXPECT_THROW(tr.pose(-0.01), TrajectoryRangeError);
}

TEST(Trajectory, FitRejectsNonUniformSamples) {
  PoseTrajectory s;
  for (int i = 0; i < 10; ++i) s.push_back(analytic_pose(i * 0.1 + (i == 5 ? 0.03 : 0.0)));
  EXPECT_THROW(Trajectory::fit(s), DataError);
}
