#include "worlds/forest.hpp"

#include <algorithm>
#include <cmath>

#include "sim/rng.hpp"
#include "worlds/materials.hpp"
#include "worlds/mesh_builder.hpp"
#include "worlds/noise.hpp"
#include "worlds/param_error.hpp"
#include "worlds/route_builder.hpp"

namespace raydar {

ForestParams ForestParams::short_variant() {
  ForestParams p;
  p.loop_length_m = 400.0;
  p.laps = 1;
  p.yard_length_m = 60.0;
  p.yard_width_m = 50.0;
  p.buildings = 2;
  p.containers = 4;
  p.open_radius_m = 60.0;
  p.margin_m = 40.0;
  return p;
}

namespace {

using V2 = Eigen::Vector2d;

double smoothstep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// Nearest point on the road centre line (a closed polyline of samples), by a bin grid.
class RoadIndex {
 public:
  RoadIndex(const std::vector<V2>& xy, const std::vector<double>& z, double cell) : xy_(xy), z_(z), cell_(cell) {
    lo_ = V2::Constant(1e300);
    hi_ = V2::Constant(-1e300);
    for (const V2& p : xy) {
      lo_ = lo_.cwiseMin(p);
      hi_ = hi_.cwiseMax(p);
    }
    lo_ -= V2::Constant(cell);
    nx_ = static_cast<int>((hi_.x() - lo_.x()) / cell) + 2;
    ny_ = static_cast<int>((hi_.y() - lo_.y()) / cell) + 2;
    bins_.assign(static_cast<std::size_t>(nx_) * ny_, {});
    for (std::size_t i = 0; i < xy.size(); ++i) {
      const V2 a = xy[i], b = xy[(i + 1) % xy.size()];
      const V2 lo = a.cwiseMin(b), hi = a.cwiseMax(b);
      for (int gx = cx(lo.x()); gx <= cx(hi.x()); ++gx)
        for (int gy = cy(lo.y()); gy <= cy(hi.y()); ++gy) bins_[static_cast<std::size_t>(gx) * ny_ + gy].push_back(static_cast<int>(i));
    }
  }

  // Distance to the centre line within `radius` (else +inf) and the road height there.
  double nearest(const V2& p, double radius, double& z) const {
    double best = std::numeric_limits<double>::infinity();
    for (int gx = cx(p.x() - radius); gx <= cx(p.x() + radius); ++gx)
      for (int gy = cy(p.y() - radius); gy <= cy(p.y() + radius); ++gy)
        for (int i : bins_[static_cast<std::size_t>(gx) * ny_ + gy]) {
          const V2 a = xy_[i], b = xy_[(i + 1) % xy_.size()];
          const V2 ab = b - a;
          const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
          const double d = (a + t * ab - p).norm();
          if (d < best) {
            best = d;
            z = z_[i] + t * (z_[(i + 1) % z_.size()] - z_[i]);
          }
        }
    return best;
  }

 private:
  int cx(double x) const { return std::clamp(static_cast<int>((x - lo_.x()) / cell_), 0, nx_ - 1); }
  int cy(double y) const { return std::clamp(static_cast<int>((y - lo_.y()) / cell_), 0, ny_ - 1); }
  const std::vector<V2>& xy_;
  const std::vector<double>& z_;
  double cell_;
  V2 lo_, hi_;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<int>> bins_;
};

void validate(const ForestParams& p) {
  if (p.road_width_m <= 0) throw WorldParamError("road_width_m", "must be > 0");
  if (p.loop_length_m < 16 * p.turn_radius_m)
    throw WorldParamError("loop_length_m", "too short for turn_radius_m (need ≥ 16 × turn_radius_m)");
  if (p.laps < 1) throw WorldParamError("laps", "must be ≥ 1");
  if (p.grid_m > 0.5 * p.road_width_m) throw WorldParamError("grid_m", "must be ≤ road_width_m / 2 to resolve the road");
}

}  // namespace

World make_forest(const ForestParams& p, std::uint64_t seed) {
  validate(p);
  Rng rng = Rng::stream(seed, "worlds.forest.layout");
  Rng trees_rng = Rng::stream(seed, "worlds.forest.trees");
  const std::uint64_t terrain_seed = mix64(seed ^ hash_name("worlds.forest.terrain"));

  // Loop plan: corners on a jittered ellipse, scaled so one filleted lap is loop_length_m.
  const int n = 7;
  std::vector<V2> unit;
  for (int k = 0; k < n; ++k) {
    const double th = 2 * M_PI * (k + rng.uniform(-0.15, 0.15)) / n;
    const double r = 1.0 + rng.uniform(-0.18, 0.18);
    unit.push_back(V2(1.6 * r * std::cos(th), r * std::sin(th)));
  }
  auto lap_corners = [&](double scale, int laps) {
    std::vector<V2> c;
    c.push_back(0.5 * (unit[0] + unit[1]) * scale);
    for (int l = 0; l < laps; ++l)
      for (int k = 1; k <= n; ++k) c.push_back(unit[k % n] * scale);
    c.push_back(0.5 * (unit[0] + unit[1]) * scale);
    return c;
  };
  auto path_length = [&](double scale) {
    const auto c = lap_corners(scale, 1);
    const auto path = fillet_path(c, std::vector<double>(c.size(), p.turn_radius_m), 1.0);
    return path.back().s_m;
  };
  // Lap length is affine in the scale (fillets remove a scale-independent length) once the
  // tangent caps are inactive: two evaluations give the scale.
  const double l1 = path_length(100.0), l2 = path_length(200.0);
  const double scale = 100.0 + (p.loop_length_m - l1) * 100.0 / (l2 - l1);
  const std::vector<V2> corners = lap_corners(scale, p.laps);
  const std::vector<PathSample> path = fillet_path(corners, std::vector<double>(corners.size(), p.turn_radius_m), p.route_spacing_m);
  const double lap = path_length(scale);

  // Terrain.
  FbmParams relief;
  relief.wavelength_m = p.relief_wavelength_m;
  relief.octaves = 5;
  auto terrain = [&](double x, double y) { return p.relief_m * fbm2(terrain_seed, x, y, relief); };

  // Yard around the start: a flat rectangle aligned with the first leg.
  const V2 yard_c = corners[0];
  const V2 yard_x = (corners[1] - corners[0]).normalized(), yard_y(-yard_x.y(), yard_x.x());
  const double yard_z = terrain(yard_c.x(), yard_c.y());
  auto yard_weight = [&](const V2& q) {
    const V2 r = q - yard_c;
    const double ex = std::abs(r.dot(yard_x)) - 0.5 * p.yard_length_m, ey = std::abs(r.dot(yard_y)) - 0.5 * p.yard_width_m;
    return 1.0 - smoothstep(std::max(ex, ey) / 8.0);
  };

  // Road height: terrain along the centre line (yard flat), smoothed along the loop until its
  // grade is below road_max_grade.
  std::vector<V2> road_xy;
  std::vector<double> road_z;
  for (const PathSample& s : path) {
    if (s.s_m >= lap - 1e-9) break;
    road_xy.push_back(s.xy);
    const double w = yard_weight(s.xy);
    road_z.push_back(w * yard_z + (1 - w) * terrain(s.xy.x(), s.xy.y()));
  }
  const std::size_t m = road_z.size();
  for (int iter = 0; iter < 400; ++iter) {
    double max_grade = 0.0;
    for (std::size_t i = 0; i < m; ++i)
      max_grade = std::max(max_grade, std::abs(road_z[(i + 1) % m] - road_z[i]) / p.route_spacing_m);
    if (max_grade <= p.road_max_grade && iter >= 3) break;
    std::vector<double> next(m);
    const int half = std::max(1, static_cast<int>(std::lround(5.0 / p.route_spacing_m)));
    for (std::size_t i = 0; i < m; ++i) {
      double sum = 0.0;
      for (int k = -half; k <= half; ++k) sum += road_z[(i + m + static_cast<std::size_t>(k + static_cast<int>(m))) % m];
      const double w = yard_weight(road_xy[i]);
      next[i] = w * yard_z + (1 - w) * sum / (2 * half + 1);
    }
    road_z.swap(next);
  }
  const RoadIndex road(road_xy, road_z, 10.0);

  // Heightfield with the road cross-section cut in.
  const double hw = 0.5 * p.road_width_m, edge_d = hw + p.shoulder_m, ditch_d = edge_d + p.ditch_width_m, blend = 6.0;
  V2 lo = road_xy.front(), hi = road_xy.front();
  for (const V2& q : road_xy) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  lo -= V2::Constant(p.margin_m);
  hi += V2::Constant(p.margin_m);
  const int gx = static_cast<int>(std::ceil((hi.x() - lo.x()) / p.grid_m)), gy = static_cast<int>(std::ceil((hi.y() - lo.y()) / p.grid_m));
  std::vector<float> dist(static_cast<std::size_t>(gx + 1) * (gy + 1));
  std::vector<float> yardw(dist.size());
  World w;
  w.kind = "forest";
  w.materials = standard_materials();
  MeshBuilder mb(w.mesh);
  auto ground = [&](const V2& q, double* d_out) {
    double zr = 0.0;
    const double d = road.nearest(q, ditch_d + blend, zr);
    const double base = terrain(q.x(), q.y());
    double z = base;
    if (d <= edge_d) {
      z = zr - p.crossfall * d;
    } else if (d <= ditch_d) {
      const double e = zr - p.crossfall * edge_d;
      const double t = (d - edge_d) / p.ditch_width_m;
      z = e - p.ditch_depth_m * (1.0 - std::abs(2 * t - 1));
    } else if (d <= ditch_d + blend) {
      const double e = zr - p.crossfall * edge_d;
      z = e + (base - e) * smoothstep((d - ditch_d) / blend);
    }
    const double yw = yard_weight(q);
    if (yw > 0 && d > edge_d) z = yw * yard_z + (1 - yw) * z;
    if (d_out) *d_out = d;
    return z;
  };
  const std::uint32_t base_v = static_cast<std::uint32_t>(w.mesh.vertex_count());
  for (int i = 0; i <= gx; ++i)
    for (int j = 0; j <= gy; ++j) {
      const V2 q(lo.x() + i * p.grid_m, lo.y() + j * p.grid_m);
      double d = 0.0;
      const double z = ground(q, &d);
      mb.vertex(Vec3(q.x(), q.y(), z));
      dist[static_cast<std::size_t>(i) * (gy + 1) + j] = static_cast<float>(std::min(d, 1e6));
      yardw[static_cast<std::size_t>(i) * (gy + 1) + j] = static_cast<float>(yard_weight(q));
    }
  for (int i = 0; i < gx; ++i)
    for (int j = 0; j < gy; ++j) {
      const std::uint32_t a = base_v + i * (gy + 1) + j, b = a + (gy + 1), c = b + 1, dd = a + 1;
      const std::size_t k = static_cast<std::size_t>(i) * (gy + 1) + j;
      const double dm = 0.25 * (dist[k] + dist[k + gy + 1] + dist[k + gy + 2] + dist[k + 1]);
      const double ym = 0.25 * (yardw[k] + yardw[k + gy + 1] + yardw[k + gy + 2] + yardw[k + 1]);
      std::uint16_t mat = mid(MaterialId::Soil);
      if (dm <= edge_d || ym > 0.5) mat = mid(MaterialId::Gravel);
      mb.quad(a, b, c, dd, mat);
    }

  // Yard: buildings on the left of the road, containers on the right.
  auto yard_frame = [&](double x, double y, double z) {
    Iso3 T = Iso3::Identity();
    T.linear() << yard_x.x(), -yard_x.y(), 0, yard_x.y(), yard_x.x(), 0, 0, 0, 1;
    const V2 c = yard_c + yard_x * x + yard_y * y;
    T.translation() = Vec3(c.x(), c.y(), z);
    return T;
  };
  for (int b = 0; b < p.buildings; ++b) {
    const double x = -0.5 * p.yard_length_m + 10 + (p.yard_length_m - 20) * (b + 0.5) / p.buildings;
    const Vec3 half(rng.uniform(4.0, 7.0), rng.uniform(3.5, 5.0), rng.uniform(2.5, 4.0));
    const double y = hw + 8.0 + half.y();
    mb.box(yard_frame(x, y, yard_z + half.z() - 0.3), half + Vec3(0, 0, 0.3), mid(MaterialId::Concrete));
    mb.box(yard_frame(x, y, yard_z + 2 * half.z() + 0.1), Vec3(half.x() + 0.4, half.y() + 0.4, 0.15), mid(MaterialId::Metal));
  }
  for (int c = 0; c < p.containers; ++c) {
    const double x = -0.5 * p.yard_length_m + 8 + 7.0 * (c / 2);
    if (x > 0.5 * p.yard_length_m - 6) break;
    const double y = -(hw + 6.0 + 1.22 + (c % 2) * 3.0);
    mb.box(yard_frame(x, y, yard_z + 1.295 - 0.2), Vec3(3.03, 1.22, 1.295 + 0.2), mid(MaterialId::Metal));
  }

  // Trees: a jittered grid at the requested density, clear of the road, the yard and the open ground.
  const double clear = ditch_d + p.tree_clearance_m;
  if (p.tree_density_per_ha > 0) {
    const double g = std::sqrt(10000.0 / p.tree_density_per_ha);
    for (double x = lo.x() + 2; x < hi.x() - 2; x += g)
      for (double y = lo.y() + 2; y < hi.y() - 2; y += g) {
        const V2 q(x + trees_rng.uniform(0.0, g), y + trees_rng.uniform(0.0, g));
        const double dbh = trees_rng.uniform(p.trunk_diameter_min_m, p.trunk_diameter_max_m);
        const double h = (8.0 + 40.0 * dbh) * trees_rng.uniform(0.85, 1.15);
        const bool spruce = trees_rng.bernoulli(0.7);
        const double crown_r = (spruce ? 0.12 : 0.15) * h * trees_rng.uniform(0.8, 1.2);
        if (q.x() > hi.x() - 1 || q.y() > hi.y() - 1) continue;
        if ((q - yard_c).norm() < p.open_radius_m || yard_weight(q) > 0) continue;
        double zr = 0.0;
        if (road.nearest(q, clear + 0.5 * dbh + 1.0, zr) < clear + 0.5 * dbh) continue;
        const double z = ground(q, nullptr);
        Iso3 T = Iso3::Identity();
        T.translation() = Vec3(q.x(), q.y(), z - 0.3);
        mb.frustum(T, 0.5 * dbh, 0.175 * dbh, 0.95 * h + 0.3, 8, mid(MaterialId::Wood));
        if (spruce) {
          T.translation() = Vec3(q.x(), q.y(), z + 0.3 * h);
          mb.frustum(T, crown_r, 0.0, 0.7 * h, 8, mid(MaterialId::Foliage));
        } else {
          T.translation() = Vec3(q.x(), q.y(), z + 0.75 * h);
          mb.ellipsoid(T, Vec3(crown_r, crown_r, 0.25 * h), 8, mid(MaterialId::Foliage));
        }
      }
  }
  // Rocks: sunk ellipsoids, off the road.
  const double area_ha = (hi.x() - lo.x()) * (hi.y() - lo.y()) / 10000.0;
  const std::uint64_t rocks = rng.poisson(p.rocks_per_ha * area_ha);
  for (std::uint64_t r = 0; r < rocks; ++r) {
    const V2 q(rng.uniform(lo.x() + 3, hi.x() - 3), rng.uniform(lo.y() + 3, hi.y() - 3));
    const Vec3 radii(rng.uniform(0.3, 1.5), rng.uniform(0.3, 1.2), rng.uniform(0.25, 0.8));
    double zr = 0.0;
    if (road.nearest(q, ditch_d + 2.0 + radii.x(), zr) < ditch_d + 1.0 + std::max(radii.x(), radii.y())) continue;
    if (yard_weight(q) > 0) continue;
    Iso3 T = Iso3::Identity();
    T.linear() = Eigen::AngleAxisd(rng.uniform(0, 2 * M_PI), Vec3::UnitZ()).toRotationMatrix();
    T.translation() = Vec3(q.x(), q.y(), ground(q, nullptr) + 0.4 * radii.z());
    mb.ellipsoid(T, radii, 10, mid(MaterialId::Rock));
  }

  // Route: every lap on the road crown.
  for (const PathSample& s : path) {
    RoutePoint rp;
    const double sl = std::fmod(s.s_m, lap);
    const double fi = sl / p.route_spacing_m;
    const auto i0 = static_cast<std::size_t>(std::floor(fi)) % m;
    const double t = fi - std::floor(fi);
    const double z = road_z[i0] + t * (road_z[(i0 + 1) % m] - road_z[i0]);
    rp.p_W = Vec3(s.xy.x(), s.xy.y(), z);
    rp.target_speed_mps = p.cruise_speed_mps;
    if (s.corner >= 0) rp.target_speed_mps = std::min(rp.target_speed_mps, std::sqrt(p.lateral_accel_mps2 / std::abs(s.curvature)));
    w.route.points.push_back(rp);
  }
  w.route.points.front().stop = true;
  w.route.points.front().stop_s = p.start_standstill_s;
  w.route.points.back().stop = true;
  return w;
}

}  // namespace raydar
