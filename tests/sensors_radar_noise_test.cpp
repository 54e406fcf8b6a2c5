// The random parts of the radar model match their parameters: noise σ per kind (paired against a
// noise-free run of the same scan), Doppler quantisation and wrapping, clutter rate, multipath
// ghost geometry and power, sidelobes.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <vector>

#include "tests/support/radar_worlds.hpp"
#include "sensors/radar.hpp"
#include "sensors/radar_config.hpp"
#include "sensors/radar_noise.hpp"
#include "sim/rng.hpp"

using namespace raydar;
using namespace raydar::radar_test;

namespace {


// Hugin geometry and power on the incoherent model, every random effect off and deterministic
// detection, so that two runs differing in one noise switch report the same detections in the same
// order (the coherent model's phases would move every point between the two).
RadarConfig quiet() {
  RadarConfig c = incoherent_model(radar_preset("hugin_a3"));
  c.range_noise = c.angle_noise = c.doppler_noise = c.snr_noise = false;
  c.doppler_quantisation = c.doppler_wrapping = false;
  c.clutter = c.ghosts = c.sidelobes = false;
  c.detection_model = "threshold";
  c.detection_threshold_db = -60.0;
  c.max_points = 1000000;
  c.timing.stamp_jitter_sigma_s = 0.0;
  return c;
}

struct NoiseRoom {
  World world = box_room(20, 10, 6);
  Trajectory traj = constant_motion(Vec3(3, 4, 1.2), Vec3(4.0, 1.5, 0.2), 0.1, 0.4);
  Iso3 T_B_R = mount(Vec3(0.6, 0.2, 0.9), 0.05, -0.1);
};

std::vector<RadarScan> scans(const RadarConfig& cfg, const NoiseRoom& room, int n, std::uint64_t seed = 11) {
  const RadarModel radar(cfg, room.world, room.T_B_R);
  std::vector<RadarScan> out;
  for (int k = 0; k < n; ++k) {
    Rng rng = Rng::stream(seed, "radar").child(static_cast<std::uint64_t>(k));
    out.push_back(radar.simulate_scan(room.traj, static_cast<std::uint32_t>(k), 0.3 + 0.1 * k, rng));
  }
  return out;
}

struct Moments {
  double mean = 0.0, std = 0.0;
  std::size_t n = 0;
};
template <class F>
Moments residual_moments(const std::vector<RadarScan>& clean, const std::vector<RadarScan>& noisy, F residual) {
  double s = 0.0, s2 = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < clean.size(); ++k) {
    EXPECT_EQ(clean[k].points.size(), noisy[k].points.size());
    for (std::size_t i = 0; i < std::min(clean[k].points.size(), noisy[k].points.size()); ++i) {
      const double r = residual(clean[k].points[i], noisy[k].points[i]);
      s += r;
      s2 += r * r;
      ++n;
    }
  }
  Moments m;
  m.n = n;
  m.mean = s / n;
  m.std = std::sqrt(s2 / n - m.mean * m.mean);
  return m;
}

}  // namespace

TEST(RadarNoise, DopplerResidualHasTheConfiguredSigma) {
  const NoiseRoom room;
  const RadarConfig clean = quiet();
  RadarConfig noisy = clean;
  noisy.doppler_noise = true;
  noisy.doppler_sigma_mps = 0.1;
  const auto m = residual_moments(scans(clean, room, 8), scans(noisy, room, 8),
                                  [](const RadarPoint& a, const RadarPoint& b) { return b.doppler - a.doppler; });
  ASSERT_GT(m.n, 20000u);
  EXPECT_NEAR(m.std, 0.1, 0.005);
  EXPECT_NEAR(m.mean, 0.0, 4.0 * 0.1 / std::sqrt(m.n));
}

TEST(RadarNoise, RangeResidualHasTheConfiguredSigma) {
  const NoiseRoom room;
  const RadarConfig clean = quiet();
  RadarConfig noisy = clean;
  noisy.range_noise = true;
  noisy.range_sigma_m = 0.05;
  const auto m = residual_moments(scans(clean, room, 8), scans(noisy, room, 8),
                                  [](const RadarPoint& a, const RadarPoint& b) { return b.range - a.range; });
  ASSERT_GT(m.n, 20000u);
  EXPECT_NEAR(m.std, 0.05, 0.0025);
  EXPECT_NEAR(m.mean, 0.0, 4.0 * 0.05 / std::sqrt(m.n));
}

TEST(RadarNoise, AngleResidualsFollowTheSnrDependentSigmaAndElevationIsNoisier) {
  const NoiseRoom room;
  const RadarConfig clean = quiet();
  RadarConfig noisy = clean;
  noisy.angle_noise = true;
  const auto c = scans(clean, room, 8), n = scans(noisy, room, 8);
  auto sigma = [&](const RadarPoint& p, bool elevation) {
    const double snr = std::pow(10.0, 0.1 * p.snr_db);
    return elevation ? angle_sigma_rad(noisy.elevation_beamwidth_deg * kDeg, noisy.angle_noise_k, snr,
                                       noisy.elevation_sigma_floor_deg * kDeg)
                     : angle_sigma_rad(noisy.azimuth_beamwidth_deg * kDeg, noisy.angle_noise_k, snr,
                                       noisy.azimuth_sigma_floor_deg * kDeg);
  };
  const auto az = residual_moments(
      c, n, [&](const RadarPoint& a, const RadarPoint& b) { return (b.azimuth - a.azimuth) / sigma(a, false); });
  const auto el = residual_moments(
      c, n, [&](const RadarPoint& a, const RadarPoint& b) { return (b.elevation - a.elevation) / sigma(a, true); });
  ASSERT_GT(az.n, 20000u);
  EXPECT_NEAR(az.std, 1.0, 0.05);
  EXPECT_NEAR(el.std, 1.0, 0.05);
  // Elevation is noisier than azimuth at every SNR (1.7° against 1.25° beams, docs/RADAR.md §4), so
  // the median absolute residual is too. Medians, not σ: the few detections near the −60 dB
  // threshold have σ of radians and would decide a raw σ on their own.
  std::vector<double> abs_az, abs_el;
  for (std::size_t k = 0; k < c.size(); ++k)
    for (std::size_t i = 0; i < std::min(c[k].points.size(), n[k].points.size()); ++i) {
      abs_az.push_back(std::abs(n[k].points[i].azimuth - c[k].points[i].azimuth));
      abs_el.push_back(std::abs(n[k].points[i].elevation - c[k].points[i].elevation));
    }
  auto median = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  EXPECT_GT(median(abs_el), 1.2 * median(abs_az));
}

TEST(RadarNoise, SnrResidualHasTheConfiguredSigma) {
  const NoiseRoom room;
  const RadarConfig clean = quiet();
  RadarConfig noisy = clean;
  noisy.snr_noise = true;
  noisy.snr_sigma_db = 2.0;
  const auto m = residual_moments(scans(clean, room, 6), scans(noisy, room, 6),
                                  [](const RadarPoint& a, const RadarPoint& b) { return b.snr_db - a.snr_db; });
  EXPECT_NEAR(m.std, 2.0, 0.1);
}

TEST(RadarNoise, QuantisationAndWrappingFoldDopplerOntoTheGrid) {
  EXPECT_DOUBLE_EQ(quantise(0.124, 0.05), 0.1);
  EXPECT_DOUBLE_EQ(quantise(-0.126, 0.05), -0.15);
  EXPECT_DOUBLE_EQ(wrap_doppler(25.0, 20.0), -15.0);
  EXPECT_DOUBLE_EQ(wrap_doppler(-21.0, 20.0), 19.0);
  EXPECT_DOUBLE_EQ(wrap_doppler(20.0, 20.0), -20.0);
  EXPECT_DOUBLE_EQ(wrap_doppler(3.0, 20.0), 3.0);

  // A fast ego (28 m/s) makes |Doppler| exceed v_max = 20 m/s; the reported values fold.
  NoiseRoom room;
  room.world = box_room(80, 20, 6);
  room.traj = constant_motion(Vec3(3, 10, 1.2), Vec3(28.0, 0.0, 0.0), 0.0, 0.0);
  RadarConfig cfg = quiet();
  cfg.doppler_quantisation = cfg.doppler_wrapping = true;
  const auto s = scans(cfg, room, 2);
  std::size_t folded = 0;
  for (const RadarScan& scan : s)
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      const double v = scan.points[i].doppler, truth = scan.truth[i].doppler;
      EXPECT_GE(v, -20.0);
      EXPECT_LT(v, 20.0 + 1e-6);
      EXPECT_NEAR(v, wrap_doppler(quantise(truth, 0.05), 20.0), 1e-5);
      EXPECT_NEAR(v / 0.05, std::round(v / 0.05), 1e-3);
      if (std::abs(truth) > 20.0) ++folded;
    }
  EXPECT_GT(folded, 1000u);
}

TEST(RadarClutter, FalseAlarmCountMatchesPfaTimesCells) {
  const NoiseRoom room;
  RadarConfig cfg = quiet();
  cfg.detection_model = "swerling1";
  cfg.false_alarm_probability = 1e-3;
  cfg.clutter = true;
  const double expected = expected_clutter_per_scan(cfg);
  const int bins = cfg.range_bins() - static_cast<int>(std::ceil(cfg.min_range_m / cfg.range_resolution_m));
  EXPECT_NEAR(expected, 1e-3 * bins * cfg.azimuth_cells() * cfg.elevation_cells(), 1e-9);
  const auto s = scans(cfg, room, 20);
  double total = 0.0, near_half = 0.0;
  for (const RadarScan& scan : s)
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      if (!(scan.truth[i].flags & kPointClutter)) continue;
      ++total;
      EXPECT_EQ(scan.truth[i].material, 0xFFFF);
      const double r = scan.points[i].range;
      EXPECT_GE(r, cfg.min_range_m);
      EXPECT_LE(r, cfg.max_range_m);
      if (r < 0.5 * (cfg.min_range_m + cfg.max_range_m)) ++near_half;
    }
  EXPECT_NEAR(total / 20.0, expected, 0.05 * expected);
  EXPECT_NEAR(near_half / total, 0.5, 0.05);  // uniform over range bins
}

TEST(RadarClutter, NoClutterWhenSwitchedOff) {
  const NoiseRoom room;
  RadarConfig cfg = quiet();
  cfg.false_alarm_probability = 1e-3;
  cfg.clutter = false;
  for (const RadarScan& scan : scans(cfg, room, 3))
    for (const RadarPointTruth& t : scan.truth) EXPECT_EQ(t.flags & kPointClutter, 0);
}

namespace {
// The room's front wall (+x face, index 1) is a mirror (material 1 with specular fraction s).
NoiseRoom mirror_room(double s) {
  NoiseRoom room;
  room.world = World{};
  room.world.kind = "box";
  room.world.materials = {material("wall", -10.0, 1.5, 0.0), material("mirror", -5.0, 3.0, s)};
  add_box(room.world.mesh, Vec3(0, 0, 0), Vec3(12, 10, 6), true, {0, 1, 0, 0, 0, 0});
  room.traj = constant_motion(Vec3(3, 5, 2.0), Vec3(2.0, 0.3, 0.0), 0.0, 0.2);
  room.T_B_R = mount(Vec3(0.5, 0.0, 0.5));
  return room;
}
RadarConfig ghost_config() {
  RadarConfig c = quiet();
  c.ghosts = true;
  c.range_spread = false;
  c.position_refinement = "strongest_hit";
  c.antenna_edge_loss_azimuth_db = c.antenna_edge_loss_elevation_db = 0.0;
  return c;
}
}  // namespace

TEST(RadarGhosts, GhostsAreMirrorImagesWithStaticDoppler) {
  const NoiseRoom room = mirror_room(0.8);
  const RadarConfig cfg = ghost_config();
  const RadarModel radar(cfg, room.world, room.T_B_R);
  Rng rng = Rng::stream(5, "radar").child(0);
  RadarScanStats st;
  const double t = 1.0;
  const RadarScan scan = radar.simulate_scan(room.traj, 0, t, rng, &st);
  const Iso3 T = T_W_R(room.traj, room.T_B_R, t);
  const Vec3 v_R = radar_velocity_R(room.traj, room.T_B_R, t);
  EXPECT_GT(st.bounce_rays, 1000u);
  std::size_t ghosts = 0;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    if (!(scan.truth[i].flags & kPointGhost)) continue;
    ++ghosts;
    const RadarPoint& p = scan.points[i];
    const Vec3 q_W = T * Vec3(p.x, p.y, p.z);
    EXPECT_GT(q_W.x(), 12.0);                         // behind the mirror
    const Vec3 image(24.0 - q_W.x(), q_W.y(), q_W.z());  // reflected back across x = 12
    EXPECT_LT(distance_to_box_surface(image, Vec3(0, 0, 0), Vec3(12, 10, 6)), 1e-3);
    // A static world's mirror image is static: its Doppler is −r̂·v_R along the arrival direction.
    EXPECT_NEAR(p.doppler, -Vec3(p.x, p.y, p.z).normalized().dot(v_R), 1e-5);
    EXPECT_GT(scan.truth[i].range, 0.0f);
    EXPECT_LT(scan.truth[i].range, p.range);          // the reflector is nearer than the ghost
  }
  EXPECT_GT(ghosts, 500u);
  EXPECT_EQ(ghosts, st.ghosts);
}

TEST(RadarGhosts, GhostPowerScalesWithTheSquareOfTheSpecularFraction) {
  // Ghost points at the same place in two rooms whose mirror differs only in specular fraction
  // (0.8 vs 0.4): the double bounce gives s², i.e. 20·log10(2) dB more. Bins that also hold a
  // direct return (from a side wall at the same range) mix powers; they are the exception.
  auto ghosts = [](double s) {
    const NoiseRoom room = mirror_room(s);
    const RadarModel radar(ghost_config(), room.world, room.T_B_R);
    Rng rng = Rng::stream(5, "radar").child(0);
    const RadarScan scan = radar.simulate_scan(room.traj, 0, 1.0, rng);
    std::map<std::array<long, 3>, double> by_place;
    for (std::size_t i = 0; i < scan.points.size(); ++i)
      if (scan.truth[i].flags & kPointGhost) {
        const RadarPoint& p = scan.points[i];
        by_place[{std::lround(p.x * 1e3), std::lround(p.y * 1e3), std::lround(p.z * 1e3)}] = p.snr_db;
      }
    return by_place;
  };
  const auto a = ghosts(0.8), b = ghosts(0.4);
  ASSERT_GT(a.size(), 500u);
  std::size_t matched = 0, exact = 0;
  for (const auto& [place, snr] : a) {
    const auto it = b.find(place);
    if (it == b.end()) continue;
    ++matched;
    if (std::abs(snr - it->second - 20.0 * std::log10(2.0)) < 1e-3) ++exact;
  }
  EXPECT_GT(matched, a.size() * 8 / 10);
  EXPECT_GT(exact, matched * 9 / 10);
}

TEST(RadarGhosts, OnlySpecularEnoughMaterialsCastGhosts) {
  const NoiseRoom room = mirror_room(0.8);
  RadarConfig cfg = ghost_config();
  cfg.ghost_min_specular_fraction = 0.9;
  const RadarModel radar(cfg, room.world, room.T_B_R);
  Rng rng = Rng::stream(5, "radar").child(0);
  RadarScanStats st;
  radar.simulate_scan(room.traj, 0, 1.0, rng, &st);
  EXPECT_EQ(st.bounce_rays, 0u);
  EXPECT_EQ(st.ghosts, 0u);
}

TEST(RadarSidelobes, StrongReturnsLeakAtTheSidelobeLevel) {
  const NoiseRoom room;
  RadarConfig cfg = quiet();
  cfg.sidelobes = true;
  cfg.sidelobe_level_db = -25.0;
  cfg.sidelobe_offset_cells = 2;
  cfg.detection_threshold_db = 5.0;
  const RadarModel radar(cfg, room.world, room.T_B_R);
  Rng rng = Rng::stream(5, "radar").child(0);
  RadarScanStats st;
  const RadarScan scan = radar.simulate_scan(room.traj, 0, 1.0, rng, &st);
  ASSERT_GT(st.sidelobes, 50u);
  // Every sidelobe sits 25 dB below a main detection at the same range, two cells away in azimuth.
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    if (!(scan.truth[i].flags & kPointSidelobe)) continue;
    const RadarPoint& p = scan.points[i];
    EXPECT_GE(p.snr_db, 5.0 - 1e-4);
    bool found = false;
    for (std::size_t j = 0; j < scan.points.size() && !found; ++j) {
      const RadarPoint& q = scan.points[j];
      if (scan.truth[j].flags & kPointSidelobe) continue;
      found = std::abs(q.range - p.range) < 1e-4 && std::abs(q.snr_db - 25.0 - p.snr_db) < 1e-3 &&
              std::abs(std::abs(q.azimuth - p.azimuth) - 2 * cfg.azimuth_resolution_deg * kDeg) < 1e-5 &&
              std::abs(q.doppler - p.doppler) < 1e-6;
    }
    EXPECT_TRUE(found) << "sidelobe " << i;
  }
}
