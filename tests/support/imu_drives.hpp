#pragma once
// Shared by the IMU and AHRS tests: scripted truth trajectories and a reference strapdown
// integrator for interval-average IMU samples.
#include <cmath>
#include <string>
#include <vector>

#include "sensors/imu_config.hpp"
#include "sim/config.hpp"
#include "sim/measurements.hpp"
#include "sim/so3.hpp"
#include "sim/trajectory.hpp"
#include "sim/types.hpp"

namespace raydar::test {

inline Quat euler_zyx(double yaw, double pitch, double roll) {
  return Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
              Eigen::AngleAxisd(roll, Vec3::UnitX()));
}

// A curvy, hilly, bumpy 3D drive: standstill for `still_s`, a smooth start, 5–10 m/s with
// curvature up to ~0.035 1/m (centripetal up to ~3.5 m/s²), grades of ±5 %, roll and pitch bumps
// at 1–2 Hz, a smooth stop and standstill at the end. Analytic speed, curvature and attitude;
// position integrated on a 1 ms grid; poses sampled every `sample_dt` and fitted as the truth.
inline Trajectory curvy_drive(double duration_s, double still_s = 3.0, double sample_dt = 0.05) {
  const double kPi = 3.14159265358979323846;
  auto smooth = [](double x) { return x <= 0 ? 0.0 : x >= 1 ? 1.0 : x * x * x * (10 - 15 * x + 6 * x * x); };
  const double ramp_s = 6.0;
  auto envelope = [&](double t) {
    return smooth((t - still_s) / ramp_s) * smooth((duration_s - still_s - t) / ramp_s);
  };
  auto speed = [&](double t) { return envelope(t) * (7.5 + 2.5 * std::sin(2 * kPi * t / 47.0)); };
  auto curvature = [&](double t) { return 0.02 * std::sin(2 * kPi * t / 31.0) + 0.015 * std::sin(2 * kPi * t / 13.0 + 1.0); };
  auto grade = [&](double t) { return 0.05 * std::sin(2 * kPi * t / 53.0); };
  auto bumps = [&](double t, double f, double amp) { return envelope(t) * amp * std::sin(2 * kPi * f * t); };

  PoseTrajectory poses;
  const double h = 1e-3;
  const long n_fine = static_cast<long>(std::llround(duration_s / h));
  const long every = static_cast<long>(std::llround(sample_dt / h));
  double yaw = 0.3, x = 10.0, y = -5.0, z = 2.0;
  for (long i = 0; i <= n_fine; ++i) {
    const double t = i * h;
    if (i % every == 0) {
      StampedPose p;
      p.t = t;
      p.p_W = Vec3(x, y, z);
      const double pitch = -std::atan(grade(t)) + bumps(t, 1.7, 0.004);
      const double roll = bumps(t, 1.1, 0.006) + 0.01 * std::sin(2 * kPi * t / 9.0) * envelope(t);
      p.q_W_B = euler_zyx(yaw, pitch, roll);
      poses.push_back(p);
    }
    // Midpoint rule for the planar kinematics (accuracy is irrelevant: the fit is the truth).
    const double tm = t + 0.5 * h, v = speed(tm);
    const double yaw_m = yaw + 0.5 * h * v * curvature(t);
    const double c = 1.0 / std::sqrt(1.0 + grade(tm) * grade(tm));
    x += h * v * c * std::cos(yaw_m);
    y += h * v * c * std::sin(yaw_m);
    z += h * v * c * grade(tm);
    yaw += h * v * curvature(tm);
  }
  return Trajectory::fit(poses);
}

// A mine-like drive (the study's mine: long straights, 21 km/h average, Kubelka et al. 2024): 6 m/s on
// straights of 100–300 m, 4 m/s through 45–90° turns of 15–25 m radius (lateral ≈ 1 m/s²), speed
// changes as a 3 s first-order lag, ±3 % grades, 1–2 Hz roll/pitch bumps of ~0.3° and 1.5 Hz
// vertical bumps of 1 cm. Standstill for `still_s` at both ends.
inline Trajectory mine_drive(double duration_s, double still_s = 3.0, double sample_dt = 0.05) {
  const double kPi = 3.14159265358979323846;
  auto smooth = [](double x) { return x <= 0 ? 0.0 : x >= 1 ? 1.0 : x * x * x * (10 - 15 * x + 6 * x * x); };
  struct Turn {
    double s0, angle, radius;  // start (m along the path), signed angle (rad), radius (m)
  };
  std::vector<Turn> turns;
  {
    const double straights[] = {150, 250, 100, 300, 200, 120, 260, 180};
    const double angles[] = {kPi / 2, -kPi / 2, kPi / 4, kPi / 2, -kPi / 4, -kPi / 2, kPi / 2, -kPi / 2};
    const double radii[] = {20, 15, 25, 20, 25, 15, 20, 20};
    double s = 0;
    for (int i = 0; i < 8; ++i) {
      s += straights[i];
      turns.push_back({s, angles[i], radii[i]});
      s += std::abs(angles[i]) * radii[i];
    }
  }
  const double ramp_m = 6.0;  // curvature ramps in and out over 6 m (clothoid-like)
  auto curvature = [&](double s) {
    for (const auto& t : turns) {
      const double len = std::abs(t.angle) * t.radius;
      if (s > t.s0 - ramp_m / 2 && s < t.s0 + len + ramp_m / 2) {
        const double w = smooth((s - t.s0 + ramp_m / 2) / ramp_m) * smooth((t.s0 + len + ramp_m / 2 - s) / ramp_m);
        return w * (t.angle > 0 ? 1.0 : -1.0) / t.radius;
      }
    }
    return 0.0;
  };
  auto envelope = [&](double t) {
    return smooth((t - still_s) / 6.0) * smooth((duration_s - still_s - t) / 6.0);
  };
  auto grade = [&](double s) { return 0.03 * std::sin(2 * kPi * s / 700.0); };
  auto bumps = [&](double t, double f, double amp) { return envelope(t) * amp * std::sin(2 * kPi * f * t); };

  PoseTrajectory poses;
  const double h = 1e-3;
  const long n_fine = static_cast<long>(std::llround(duration_s / h));
  const long every = static_cast<long>(std::llround(sample_dt / h));
  double yaw = -0.4, x = 0, y = 0, z = 0, s = 0, v_cruise = 6.0;
  for (long i = 0; i <= n_fine; ++i) {
    const double t = i * h;
    if (i % every == 0) {
      StampedPose p;
      p.t = t;
      p.p_W = Vec3(x, y, z + bumps(t, 1.5, 0.01));
      const double pitch = -std::atan(grade(s)) + bumps(t, 1.7, 0.005) + bumps(t, 0.9, 0.003);
      const double roll = bumps(t, 1.1, 0.006) + bumps(t, 2.1, 0.003);
      p.q_W_B = euler_zyx(yaw, pitch, roll);
      poses.push_back(p);
    }
    const double kappa = curvature(s);
    v_cruise += h * ((6.0 - 2.0 * std::min(1.0, std::abs(kappa) * 15.0)) - v_cruise) / 3.0;
    const double v = envelope(t) * v_cruise;
    const double c = 1.0 / std::sqrt(1.0 + grade(s) * grade(s));
    x += h * v * c * std::cos(yaw);
    y += h * v * c * std::sin(yaw);
    z += h * v * c * grade(s);
    yaw += h * v * kappa;
    s += h * v;
  }
  return Trajectory::fit(poses);
}

// A body standing still at pose (p, q) for `duration_s`.
inline Trajectory static_pose(double duration_s, const Quat& q_W_B, const Vec3& p_W, double sample_dt = 1.0) {
  PoseTrajectory poses;
  const long n = static_cast<long>(std::llround(duration_s / sample_dt));
  for (long i = 0; i <= n; ++i) poses.push_back({i * sample_dt, p_W, q_W_B});
  return Trajectory::fit(poses);
}

// State of the sensor frame S (position and velocity of the sensor point) at time t.
struct SensorNav {
  double t = 0.0;
  Quat q_W_S = Quat::Identity();
  Vec3 v_W = Vec3::Zero();
  Vec3 p_W = Vec3::Zero();
};

inline SensorNav sensor_truth(const Trajectory& tr, const Iso3& T_B_S, double t) {
  const TrajectoryState s = tr.state(t);
  const Vec3 r = T_B_S.translation();
  SensorNav n;
  n.t = t;
  n.q_W_S = (s.q_W_B * Quat(T_B_S.linear())).normalized();
  n.p_W = s.p_W + s.q_W_B * r;
  n.v_W = s.v_W + s.q_W_B * s.omega_B.cross(r);
  return n;
}

// Strapdown integration of interval-average samples (sample k averages over [t_k − T/2, t_k + T/2]),
// from `start` at t_0 − T/2 to t_last + T/2. Rates and specific forces are expanded about each
// window centre to first order (slopes by central differences of neighbouring averages):
//   rotation   φ_k = T ω̄ + (T³/12) ω̄ × ω̇                         (Bortz coning term, exact for linear ω)
//   mid frame  R_m = R_a Exp(T ω̄/2 − T² ω̇/8 + (T³/96) ω̄ × ω̇)
//   velocity   Δv = R_m [T f̄ + (T³/12) ω̄×ḟ + (T³/24) ω̇×f̄ + (T³/24) ω̄×(ω̄×f̄)] + g T   (sculling)
//   position   Δp = v_a T + g T²/2 + R_m [T² f̄/2 − (T³/12)(ḟ + ω̄×f̄)]
// Local errors are O(T⁵) in rotation and velocity, O(T⁴) in position: globally O(T⁴)·t² in position
// (see docs/IMU.md).
inline SensorNav strapdown(const std::vector<ImuSample>& s, const SensorNav& start, double T) {
  SensorNav n = start;
  const Vec3 g = gravity_W();
  const std::size_t N = s.size();
  for (std::size_t k = 0; k < N; ++k) {
    const std::size_t km = k == 0 ? 0 : k - 1, kp = k + 1 == N ? k : k + 1;
    const double span = static_cast<double>(kp - km) * T;
    const Vec3 w = s[k].gyro_rps, f = s[k].accel_mps2;
    const Vec3 wd = span > 0 ? Vec3((s[kp].gyro_rps - s[km].gyro_rps) / span) : Vec3::Zero();
    const Vec3 fd = span > 0 ? Vec3((s[kp].accel_mps2 - s[km].accel_mps2) / span) : Vec3::Zero();
    const double T2 = T * T, T3 = T2 * T;
    const Vec3 phi = T * w + (T3 / 12.0) * w.cross(wd);
    const Vec3 phi_half = 0.5 * T * w - (T2 / 8.0) * wd + (T3 / 96.0) * w.cross(wd);
    const Quat q_mid = n.q_W_S * so3::exp(phi_half);
    const Vec3 dv_S = T * f + (T3 / 12.0) * w.cross(fd) + (T3 / 24.0) * wd.cross(f) + (T3 / 24.0) * w.cross(w.cross(f));
    const Vec3 dp_S = (0.5 * T2) * f - (T3 / 12.0) * (fd + w.cross(f));
    n.p_W += n.v_W * T + 0.5 * T2 * g + q_mid * dp_S;
    n.v_W += q_mid * dv_S + g * T;
    n.q_W_S = (n.q_W_S * so3::exp(phi)).normalized();
    n.t += T;
  }
  return n;
}

// A shipped IMU preset as the scenario loader parses it ("ideal", "xsens_mti30", …).
inline ImuConfig preset_config(const std::string& name) {
  const Config cfg = Config::from_string("imu: {preset: " + name + "}", "test.yaml");
  return parse_imu_config(cfg.root().section_with_preset("imu", "imu"));
}

// curvy_drive over 300 s, made once per test process.
inline const Trajectory& drive_300s() {
  static const Trajectory t = curvy_drive(300.0);
  return t;
}

}  // namespace raydar::test
