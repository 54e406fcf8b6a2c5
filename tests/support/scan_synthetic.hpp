#pragma once
// Synthetic scenes and scans for the scan-matching tests (the radar simulator is not part of
// raydar_odometry). A scene is a set of axis-aligned boxes: the inside of a room or tunnel plus
// solid boxes (pillars, crates) that pin the along-track direction. A scan casts random rays in a
// radar-like FOV from the sensor, takes the nearest box surface, adds range noise and reports the
// point in the sensor frame with its noise-free Doppler (v_d = −r̂·v_R, docs/CONVENTIONS.md).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "sim/measurements.hpp"
#include "sim/rng.hpp"
#include "sim/so3.hpp"
#include "sim/trajectory.hpp"
#include "sim/types.hpp"

namespace raydar::synth {

struct Box {
  Vec3 lo, hi;
  bool interior = false;  // true: the walls seen from inside (room, tunnel); false: a solid box
};

struct Scene {
  std::vector<Box> boxes;

  // Nearest hit distance along the unit ray o + t·d, or +inf.
  double cast(const Vec3& o, const Vec3& d) const {
    double best = std::numeric_limits<double>::infinity();
    for (const Box& b : boxes) {
      double t_near = -std::numeric_limits<double>::infinity(), t_far = std::numeric_limits<double>::infinity();
      bool miss = false;
      for (int a = 0; a < 3; ++a) {
        if (std::abs(d(a)) < 1e-12) {
          if (o(a) < b.lo(a) || o(a) > b.hi(a)) miss = true;
          continue;
        }
        double t0 = (b.lo(a) - o(a)) / d(a), t1 = (b.hi(a) - o(a)) / d(a);
        if (t0 > t1) std::swap(t0, t1);
        t_near = std::max(t_near, t0);
        t_far = std::min(t_far, t1);
      }
      if (miss || t_near > t_far) continue;
      const double t = b.interior ? t_far : t_near;
      if (t > 1e-6 && t < best) best = t;
    }
    return best;
  }

  // A 30 × 20 × 6 m hall centred at the origin with crates and pillars of varied sizes.
  static Scene room(std::uint64_t seed = 1) {
    Scene s;
    s.boxes.push_back({Vec3(-15, -10, -1), Vec3(15, 10, 5), true});
    Rng rng = Rng::stream(seed, "synth.room");
    for (int i = 0; i < 14; ++i) {
      const Vec3 c(rng.uniform(-13, 13), rng.uniform(-8, 8), -1);
      const Vec3 h(rng.uniform(0.3, 1.2), rng.uniform(0.3, 1.2), rng.uniform(0.5, 3.0));
      if (c.head<2>().norm() < 3.0) continue;  // keep the sensor's spot free
      s.boxes.push_back({c - Vec3(h.x(), h.y(), 0), c + h, false});
    }
    return s;
  }

  // A tunnel along +x (width 6 m, height 5 m, floor at z = −1) with pillars and niches on both
  // walls every few metres, so that no stretch is featureless.
  static Scene tunnel(double length_m, std::uint64_t seed = 2) {
    Scene s;
    s.boxes.push_back({Vec3(-10, -3, -1), Vec3(length_m + 10, 3, 4), true});
    Rng rng = Rng::stream(seed, "synth.tunnel");
    for (double x = -8; x < length_m + 8; x += rng.uniform(2.5, 5.0)) {
      const double side = rng.bernoulli(0.5) ? 1.0 : -1.0;
      const double depth = rng.uniform(0.4, 1.2), width = rng.uniform(0.4, 1.5), height = rng.uniform(1.0, 4.0);
      const double y_in = side * (3.0 - depth);
      s.boxes.push_back({Vec3(x, std::min(y_in, side * 3.0), -1), Vec3(x + width, std::max(y_in, side * 3.0), -1 + height), false});
    }
    return s;
  }
};

// A car-park-like hall along +x (20 m wide, 6 m high) with crates and pillars scattered away from
// the driving lane |y| < 2.5 m: structure in every direction.
inline Scene hall(double length_m, std::uint64_t seed = 3) {
  Scene s;
  s.boxes.push_back({Vec3(-10, -10, -1), Vec3(length_m + 10, 10, 5), true});
  Rng rng = Rng::stream(seed, "synth.hall");
  for (double x = -8; x < length_m + 8; x += rng.uniform(1.0, 2.5)) {
    const double side = rng.bernoulli(0.5) ? 1.0 : -1.0;
    const double y = side * rng.uniform(3.0, 9.0);
    const Vec3 h(rng.uniform(0.3, 1.0), rng.uniform(0.3, 1.0), rng.uniform(0.5, 3.0));
    s.boxes.push_back({Vec3(x - h.x(), y - h.y(), -1), Vec3(x + h.x(), y + h.y(), -1 + h.z()), false});
  }
  return s;
}

struct SensorModel {
  double fov_az_deg = 80.0;  // Hugin-like field of view
  double fov_el_deg = 30.0;
  double max_range_m = 42.0;
  int rays = 6000;
  double range_sigma_m = 0.02;
};

// Points in the sensor frame of pose T_W_S.
inline std::vector<Vec3> scan_points(const Scene& scene, const Iso3& T_W_S, const SensorModel& m, Rng& rng) {
  std::vector<Vec3> out;
  out.reserve(static_cast<std::size_t>(m.rays));
  const double deg = M_PI / 180.0;
  for (int i = 0; i < m.rays; ++i) {
    const double az = rng.uniform(-0.5, 0.5) * m.fov_az_deg * deg, el = rng.uniform(-0.5, 0.5) * m.fov_el_deg * deg;
    const Vec3 d_S(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const double t = scene.cast(T_W_S.translation(), T_W_S.linear() * d_S);
    if (!(t < m.max_range_m)) continue;
    out.push_back((t + rng.normal(0.0, m.range_sigma_m)) * d_S);
  }
  return out;
}

// Exact points on a fixed angular grid in the sensor frame (cell centres of daz × del over the
// FOV), as the radar simulator's stratified sub-rays sample a scene: two scans from different
// poses see the surfaces at different, systematically offset spots.
inline std::vector<Vec3> grid_scan_points(const Scene& scene, const Iso3& T_W_S, const SensorModel& m, double daz_deg, double del_deg) {
  std::vector<Vec3> out;
  const double deg = M_PI / 180.0;
  const int n_az = static_cast<int>(std::floor(m.fov_az_deg / daz_deg)), n_el = static_cast<int>(std::floor(m.fov_el_deg / del_deg));
  for (int i = 0; i < n_az; ++i)
    for (int j = 0; j < n_el; ++j) {
      const double az = (-0.5 * m.fov_az_deg + (i + 0.5) * daz_deg) * deg, el = (-0.5 * m.fov_el_deg + (j + 0.5) * del_deg) * deg;
      const Vec3 d_S(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const double t = scene.cast(T_W_S.translation(), T_W_S.linear() * d_S);
      if (t < m.max_range_m) out.push_back(t * d_S);
    }
  return out;
}

// A radar scan (radar frame R) with Doppler from the radar-frame velocity v_R of a static scene.
inline RadarScan radar_scan(const Scene& scene, const Iso3& T_W_R, const Vec3& v_R, double t, std::uint32_t seq,
                            const SensorModel& m, Rng& rng) {
  RadarScan s;
  s.seq = seq;
  s.t_meas = s.stamp = s.arrival = t;
  for (const Vec3& p : scan_points(scene, T_W_R, m, rng)) {
    RadarPoint rp;
    rp.x = static_cast<float>(p.x());
    rp.y = static_cast<float>(p.y());
    rp.z = static_cast<float>(p.z());
    rp.range = static_cast<float>(p.norm());
    rp.azimuth = static_cast<float>(std::atan2(p.y(), p.x()));
    rp.elevation = static_cast<float>(std::atan2(p.z(), std::hypot(p.x(), p.y())));
    rp.doppler = static_cast<float>(-(p / p.norm()).dot(v_R));
    rp.snr_db = 20.0f;
    rp.power = 20.0f;
    s.points.push_back(rp);
  }
  return s;
}

// A drive down the tunnel: x advances at speed_mps with a gentle lateral S, a small climb and the
// matching yaw and pitch, so every degree of freedom moves a little.
inline Trajectory tunnel_drive(double duration_s, double speed_mps) {
  PoseTrajectory samples;
  for (double t = 0.0; t <= duration_s + 1e-9; t += 0.05) {
    StampedPose p;
    p.t = t;
    const double x = speed_mps * t;
    const double y = 0.8 * std::sin(0.25 * t);
    const double z = 0.3 * std::sin(0.15 * t);
    const double yaw = std::atan2(0.8 * 0.25 * std::cos(0.25 * t), speed_mps);
    const double pitch = -std::atan2(0.3 * 0.15 * std::cos(0.15 * t), speed_mps);
    const double roll = 0.02 * std::sin(0.5 * t);
    p.p_W = Vec3(x, y, z);
    p.q_W_B = Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) * Eigen::AngleAxisd(roll, Vec3::UnitX());
    samples.push_back(p);
  }
  return Trajectory::fit(samples);
}

// An ideal IMU sample at t (IMU frame = body frame): gyro ω_B, specific force R_W_Bᵀ(a_W − g),
// AHRS orientation = truth (N ≡ W).
inline ImuSample ideal_imu(const Trajectory& traj, double t) {
  const TrajectoryState s = traj.state(t);
  ImuSample m;
  m.t_meas = m.stamp = m.arrival = t;
  m.gyro_rps = s.omega_B;
  m.accel_mps2 = s.q_W_B.conjugate() * (s.a_W - gravity_W());
  m.has_orientation = true;
  m.q_N_S = s.q_W_B;
  return m;
}

// The radar frame's velocity, in the radar frame, for a radar at T_B_R on the body.
inline Vec3 radar_velocity_R(const TrajectoryState& s, const Iso3& T_B_R) {
  const Vec3 v_B = s.q_W_B.conjugate() * s.v_W;
  return T_B_R.linear().transpose() * (v_B + s.omega_B.cross(T_B_R.translation()));
}

}  // namespace raydar::synth

namespace raydar::synth {

struct SequenceResult {
  double final_drift_pct = 0.0;  // ‖p_est − p_true‖ at the end / path length, origin-aligned
  double max_rot_err_deg = 0.0;
  double path_m = 0.0;
  std::size_t scans = 0, fresh = 0;
  std::vector<Iso3> est, truth;
};

struct SequenceOptions {
  double duration_s = 8.0;
  double speed_mps = 2.5;
  double radar_rate_hz = 10.0;
  double imu_rate_hz = 200.0;
  double doppler_scale = 1.0;  // a biased radar: every Doppler multiplied by this
  SensorModel sensor = [] {
    SensorModel m;
    m.rays = 3000;
    return m;
  }();
  Iso3 T_B_R = make_iso(Quat::Identity(), Vec3(1.2, 0.0, 0.6));
  std::uint64_t seed = 7;
  bool hall = false;  // Scene::hall instead of Scene::tunnel
  double imu_start_s = 0.0;  // no IMU samples before this (the method starts without an attitude)
};

// A radar whose every Doppler is 5 % too large: the IMU+Doppler prior alone then drifts 5 % of the
// distance, which a scan matcher must correct.
inline SequenceOptions biased_radar() {
  SequenceOptions o;
  o.doppler_scale = 1.05;
  return o;
}

// Drives down a synthetic tunnel, feeding the method IMU samples and radar scans in arrival order.
template <class Method>
SequenceResult run_tunnel_sequence(Method& method, const SequenceOptions& o) {
  const Trajectory traj = tunnel_drive(o.duration_s + 0.5, o.speed_mps);
  const double length_m = o.speed_mps * o.duration_s + 45.0;
  const Scene scene = o.hall ? hall(length_m) : Scene::tunnel(length_m);
  Calibration calib;
  calib.T_B_radar = o.T_B_R;
  method.set_calibration(calib);
  Rng rng = Rng::stream(o.seed, "synth.sequence");
  SequenceResult res;
  double t_imu = 0.0;
  const double dt_imu = 1.0 / o.imu_rate_hz;
  std::uint32_t seq = 0;
  for (double t = 0.1; t <= o.duration_s; t += 1.0 / o.radar_rate_hz, ++seq) {
    for (; t_imu <= t; t_imu += dt_imu)
      if (t_imu >= o.imu_start_s) method.add_imu(ideal_imu(traj, t_imu));
    const TrajectoryState s = traj.state(t);
    RadarScan scan = radar_scan(scene, s.T_W_B() * o.T_B_R, radar_velocity_R(s, o.T_B_R), t, seq, o.sensor, rng);
    for (RadarPoint& p : scan.points) p.doppler *= static_cast<float>(o.doppler_scale);
    const auto e = method.add_radar(scan);
    if (!e) continue;
    res.est.push_back(make_iso(e->q_W_B, e->p_W));
    res.truth.push_back(s.T_W_B());
    ++res.scans;
    res.fresh += e->fresh ? 1 : 0;
  }
  if (res.est.size() < 2) return res;
  const Iso3 align = res.truth.front() * res.est.front().inverse();
  for (std::size_t k = 1; k < res.truth.size(); ++k)
    res.path_m += (res.truth[k].translation() - res.truth[k - 1].translation()).norm();
  for (std::size_t k = 0; k < res.est.size(); ++k) {
    const Iso3 E = (align * res.est[k]).inverse() * res.truth[k];
    res.max_rot_err_deg = std::max(res.max_rot_err_deg, so3::angle(Quat(E.linear())) * 180.0 / M_PI);
  }
  res.final_drift_pct = 100.0 * ((align * res.est.back()).translation() - res.truth.back().translation()).norm() / res.path_m;
  return res;
}

}  // namespace raydar::synth
