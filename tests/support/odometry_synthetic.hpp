#pragma once
// Synthetic measurement streams for the Doppler-odometry tests, made from one scripted truth
// (sim/trajectory.hpp): the radar and IMU simulators live in raydar_sensors, which the odometry
// tests must not link. Every measurement is a function of Trajectory::state(t), so with the noise
// switched off the streams are exact and any residual error is the method's own.
//
//   Trajectory truth = synth::make_drive(synth::DriveScript{});
//   Calibration calib = synth::default_calibration();
//   auto imu = synth::make_imu(truth, calib, synth::ImuSpec{}, rng);
//   auto scans = synth::make_scans(truth, calib, synth::RadarSpec{}, rng);
//   auto est = synth::replay(method, calib, imu, scans);   // bag (arrival) order
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "odometry/method.hpp"
#include "sim/rng.hpp"
#include "sim/so3.hpp"
#include "sim/trajectory.hpp"

namespace raydar::synth {


// A drive: standstill, smooth speed-up, cruise with weaving heading and bumps, slow-down,
// standstill. Heading, bumps and roll are functions of the distance travelled s, so the vehicle
// is exactly still when its speed is zero and the bumps' pitch is the terrain's slope.
struct DriveScript {
  double standstill_s = 3.0;        // at each end
  double ramp_s = 4.0;              // speed-up and slow-down
  double cruise_s = 20.0;
  double speed_mps = 6.0;           // the study's pickup averages 21 km/h
  double yaw_amplitude_rad = 0.6;   // heading weave ψ = A (1 − cos(2π s / λ))
  double yaw_wavelength_m = 120.0;
  double bump_amplitude_m = 0.0;    // terrain z = grade·s + A sin(2π s / λ_b)
  double bump_wavelength_m = 4.0;   // 1.5 Hz at 6 m/s
  double roll_amplitude_rad = 0.0;  // φ = A sin(2π s / λ_r)
  double roll_wavelength_m = 5.7;
  double grade = 0.02;              // a steady climb, as on a mine ramp
  double sample_dt_s = 0.01;        // spacing of the analytic samples the spline is fitted to
};

inline double smoothstep5(double x) {  // C² ramp 0 → 1 on [0, 1]
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
}

inline double duration(const DriveScript& d) { return 2.0 * d.standstill_s + 2.0 * d.ramp_s + d.cruise_s; }

inline Trajectory make_drive(const DriveScript& d) {
  const double T = duration(d);
  const double h = d.sample_dt_s;
  const std::size_t n = static_cast<std::size_t>(std::llround(T / h)) + 1;
  auto speed = [&](double t) {
    const double t1 = d.standstill_s, t2 = t1 + d.ramp_s, t3 = t2 + d.cruise_s, t4 = t3 + d.ramp_s;
    if (t < t1 || t > t4) return 0.0;
    if (t < t2) return d.speed_mps * smoothstep5((t - t1) / d.ramp_s);
    if (t < t3) return d.speed_mps;
    return d.speed_mps * (1.0 - smoothstep5((t - t3) / d.ramp_s));
  };
  auto heading = [&](double s) { return d.yaw_amplitude_rad * (1.0 - std::cos(2 * kPi * s / d.yaw_wavelength_m)); };
  PoseTrajectory samples(n);
  // Integrate the ground track on a fine grid (midpoint rule); its accuracy does not matter,
  // because the fitted spline, not this script, is the truth.
  double x = 0, y = 0, s = 0, t = 0;
  const int sub = 10;
  for (std::size_t k = 0; k < n; ++k) {
    const double tk = h * static_cast<double>(k);
    while (t < tk - 1e-12) {
      const double dt = h / sub;
      const double v = speed(t + 0.5 * dt);
      const double psi = heading(s + 0.5 * v * dt);
      x += v * std::cos(psi) * dt;
      y += v * std::sin(psi) * dt;
      s += v * dt;
      t += dt;
    }
    const double kb = 2 * kPi / d.bump_wavelength_m;
    const double z = d.grade * s + d.bump_amplitude_m * std::sin(kb * s);
    // Pitch follows the terrain, θ = −atan(dz/ds) (body x forward, z up).
    const double theta = -std::atan(d.grade + d.bump_amplitude_m * kb * std::cos(kb * s));
    const double phi = d.roll_amplitude_rad * std::sin(2 * kPi * s / d.roll_wavelength_m);
    const Quat q = Eigen::AngleAxisd(heading(s), Vec3::UnitZ()) * Eigen::AngleAxisd(theta, Vec3::UnitY()) *
                   Eigen::AngleAxisd(phi, Vec3::UnitX());
    samples[k].t = tk;
    samples[k].p_W = Vec3(x, y, z);
    samples[k].q_W_B = q.normalized();
  }
  return Trajectory::fit(samples);
}

inline Calibration default_calibration() {
  Calibration c;
  // Radar on the roof, ahead of the body origin, pitched 5° down; IMU behind it, rotated 90°
  // about z like the study's Xsens (x right, y forward).
  c.T_B_radar = make_iso(Quat(Eigen::AngleAxisd(5.0 * kPi / 180.0, Vec3::UnitY())), Vec3(1.2, 0.17, 1.1));
  c.T_B_imu = make_iso(Quat(Eigen::AngleAxisd(-kPi / 2, Vec3::UnitZ())), Vec3(0.3, -0.1, 0.9));
  return c;
}

struct ImuSpec {
  double dt_s = 0.0025;              // 400 Hz
  double gyro_density = 0.0;         // rad/s/√Hz (Xsens: 0.03°/s/√Hz = 5.2e-4)
  double accel_density = 0.0;        // m/s²/√Hz (Xsens: 60 µg/√Hz = 5.9e-4)
  Vec3 gyro_bias = Vec3::Zero();     // rad/s, constant
  Vec3 accel_bias = Vec3::Zero();    // m/s², constant
  double ahrs_yaw_offset_rad = 0.0;  // heading of N relative to W
  double ahrs_yaw_drift_rps = 0.0;   // heading drift of the AHRS
  double latency_s = 0.0;
};

// Frame of the IMU sample times: t = n·dt_s exactly, so radar times on the same grid coincide.
inline std::vector<ImuSample> make_imu(const Trajectory& tr, const Calibration& c, const ImuSpec& sp, Rng& rng) {
  std::vector<ImuSample> out;
  const Mat3 R_B_S = c.T_B_imu.linear();
  const Vec3 t_B_S = c.T_B_imu.translation();
  const Quat q_B_S(R_B_S);
  const double sg = sp.gyro_density / std::sqrt(sp.dt_s), sa = sp.accel_density / std::sqrt(sp.dt_s);
  for (std::size_t n = 0;; ++n) {
    const double t = static_cast<double>(n) * sp.dt_s;
    if (t > tr.t_end()) break;
    const TrajectoryState s = tr.state(t);
    const Mat3 R_W_B = s.q_W_B.toRotationMatrix();
    // Acceleration of the IMU point: a_W + R_W_B (α × t + ω × (ω × t)).
    const Vec3 a_S_W = s.a_W + R_W_B * (s.alpha_B.cross(t_B_S) + s.omega_B.cross(s.omega_B.cross(t_B_S)));
    ImuSample m;
    m.t_meas = t;
    m.stamp = t;
    m.arrival = t + sp.latency_s;
    m.gyro_rps = R_B_S.transpose() * s.omega_B + sp.gyro_bias + sg * Vec3(rng.normal(), rng.normal(), rng.normal());
    m.accel_mps2 = (R_W_B * R_B_S).transpose() * (a_S_W - gravity_W()) + sp.accel_bias +
                   sa * Vec3(rng.normal(), rng.normal(), rng.normal());
    m.has_orientation = true;
    const Quat q_N_W(Eigen::AngleAxisd(sp.ahrs_yaw_offset_rad + sp.ahrs_yaw_drift_rps * t, Vec3::UnitZ()));
    m.q_N_S = (q_N_W * s.q_W_B * q_B_S).normalized();
    out.push_back(m);
  }
  return out;
}

struct RadarSpec {
  double rate_hz = 16.0;
  double imu_dt_s = 0.0025;        // scan times are multiples of it (exactly on the IMU grid)
  int points = 400;
  double max_azimuth_rad = 40.0 * kPi / 180.0;
  double max_elevation_rad = 15.0 * kPi / 180.0;
  double min_range_m = 2.0, max_range_m = 40.0;
  double doppler_sigma_mps = 0.0;
  double angle_sigma_rad = 0.0;      // direction noise of the reported position
  double outlier_fraction = 0.0;     // Doppler uniform in ±outlier_doppler_mps
  double outlier_doppler_mps = 10.0;
  double mover_fraction = 0.0;       // points on a mover with world velocity mover_v_W
  Vec3 mover_v_W = Vec3(-8.0, 0.0, 0.0);
  double latency_s = 0.0;            // arrival − t_meas
  double stamp_offset_s = 0.0;       // stamp − t_meas
  double t_first_s = 0.0;            // first scan no earlier than this
};

// Radar velocity in R: v_R = R_R_B (v_B + ω_B × t_B_R) (docs/CONVENTIONS.md, Doppler).
inline Vec3 radar_velocity(const TrajectoryState& s, const Calibration& c) {
  const Mat3 R_B_R = c.T_B_radar.linear();
  const Vec3 v_B = s.q_W_B.conjugate() * s.v_W;
  return R_B_R.transpose() * (v_B + s.omega_B.cross(Vec3(c.T_B_radar.translation())));
}

inline RadarScan make_scan(const TrajectoryState& s, const Calibration& c, const RadarSpec& sp, Rng& rng,
                           std::uint32_t seq) {
  RadarScan scan;
  scan.seq = seq;
  scan.t_meas = s.t;
  scan.stamp = s.t + sp.stamp_offset_s;
  scan.arrival = s.t + sp.latency_s;
  const Vec3 v_R = radar_velocity(s, c);
  const Mat3 R_W_R = s.q_W_B.toRotationMatrix() * c.T_B_radar.linear();
  const Vec3 mover_R = R_W_R.transpose() * sp.mover_v_W;
  scan.points.resize(static_cast<std::size_t>(sp.points));
  for (RadarPoint& p : scan.points) {
    const double az = rng.uniform(-sp.max_azimuth_rad, sp.max_azimuth_rad);
    const double el = rng.uniform(-sp.max_elevation_rad, sp.max_elevation_rad);
    const double r = rng.uniform(sp.min_range_m, sp.max_range_m);
    const Vec3 u(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    double vd = -u.dot(v_R);
    const double kind = rng.uniform();
    if (kind < sp.outlier_fraction) vd = rng.uniform(-sp.outlier_doppler_mps, sp.outlier_doppler_mps);
    else if (kind < sp.outlier_fraction + sp.mover_fraction) vd = -u.dot(v_R - mover_R);
    vd += sp.doppler_sigma_mps * rng.normal();
    const double az_m = az + sp.angle_sigma_rad * rng.normal();
    const double el_m = el + sp.angle_sigma_rad * rng.normal();
    const Vec3 um(std::cos(el_m) * std::cos(az_m), std::cos(el_m) * std::sin(az_m), std::sin(el_m));
    p.x = static_cast<float>(r * um.x());
    p.y = static_cast<float>(r * um.y());
    p.z = static_cast<float>(r * um.z());
    p.doppler = static_cast<float>(vd);
    p.snr_db = 20.0f;
    p.power = 20.0f;
    p.range = static_cast<float>(r);
    p.azimuth = static_cast<float>(az_m);
    p.elevation = static_cast<float>(el_m);
  }
  return scan;
}

inline std::vector<RadarScan> make_scans(const Trajectory& tr, const Calibration& c, const RadarSpec& sp, Rng& rng) {
  std::vector<RadarScan> out;
  const long step = std::lround(1.0 / (sp.rate_hz * sp.imu_dt_s));  // IMU periods per scan
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k * step) * sp.imu_dt_s;
    if (t > tr.t_end()) break;
    if (t < sp.t_first_s) continue;
    out.push_back(make_scan(tr.state(t), c, sp, rng, static_cast<std::uint32_t>(out.size())));
  }
  return out;
}

// Feeds the streams in bag order (by arrival; an IMU sample before a scan at equal arrival).
inline std::vector<OdometryEstimate> replay(OdometryMethod& m, const Calibration& c, const std::vector<ImuSample>& imu,
                                            const std::vector<RadarScan>& scans) {
  m.set_calibration(c);
  std::vector<OdometryEstimate> out;
  std::size_t i = 0;
  for (const RadarScan& s : scans) {
    while (i < imu.size() && imu[i].arrival <= s.arrival) m.add_imu(imu[i++]);
    if (auto e = m.add_radar(s)) out.push_back(*e);
  }
  return out;
}

// Position error of estimates whose world frame is W_est = T_W_est⁻¹ · W.
inline std::vector<double> position_errors(const std::vector<OdometryEstimate>& est, const Trajectory& tr,
                                           const Iso3& T_W_est) {
  std::vector<double> e;
  for (const OdometryEstimate& x : est) e.push_back((T_W_est * x.p_W - tr.pose(x.t).p_W).norm());
  return e;
}

inline double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

// Path length of the truth between two times (fine sampling).
inline double path_length(const Trajectory& tr, double t0, double t1, double dt = 0.01) {
  double L = 0;
  Vec3 prev = tr.pose(t0).p_W;
  for (double t = t0 + dt; t <= t1; t += dt) {
    const Vec3 p = tr.pose(t).p_W;
    L += (p - prev).norm();
    prev = p;
  }
  return L;
}

}  // namespace raydar::synth
