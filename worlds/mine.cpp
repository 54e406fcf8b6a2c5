#include "worlds/mine.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "sim/rng.hpp"
#include "worlds/materials.hpp"
#include "worlds/mesh_builder.hpp"
#include "worlds/noise.hpp"
#include "worlds/param_error.hpp"
#include "worlds/route_builder.hpp"
#include "worlds/surface_nets.hpp"

namespace raydar {

MineParams MineParams::short_variant() {
  MineParams p;
  p.upper_nx = 2;
  p.upper_ny = 2;
  p.lower_nx = 2;
  p.lower_ny = 2;
  p.straight_length_m = 220.0;
  p.dead_ends = 2;
  p.edge_drop_fraction = 0.0;
  p.route_length_m = 400.0;
  return p;
}

namespace {

using V2 = Eigen::Vector2d;

constexpr double kClamp = 4.0;    // field values are clamped to ≤ this (keeps blocks consistent)
constexpr double kMargin = 6.5;   // a primitive is a candidate within this distance of its bounds

// ---------------------------------------------------------------- plan
struct Node {
  Vec3 p;
  std::vector<int> edges;
  bool dead_end_tip = false;
};

struct Edge {
  int a = 0, b = 0;
  double length = 0.0;
  bool straight = false;  // the long straight
  bool dead_end = false;
  std::uint16_t wall = 0;
  bool mesh_roof = false, duct = false, tray = false;
  // Floor height along the edge: flat for `flat` metres at each end, a constant grade G in the
  // middle, joined by linear grade ramps of length `blend` (so the floor is C¹).
  double za = 0, zb = 0, flat = 0, blend = 0, grade = 0;

  double z(double u) const {
    u = std::clamp(u, 0.0, length);
    const double f = flat, b = blend, L = length, G = grade;
    if (G == 0.0 || u <= f) return za;
    if (u <= f + b) return za + G * (u - f) * (u - f) / (2 * b);
    if (u <= L - f - b) return za + G * b / 2 + G * (u - f - b);
    if (u <= L - f) return zb - G * (L - f - u) * (L - f - u) / (2 * b);
    return zb;
  }
};

struct Plan {
  std::vector<Node> nodes;
  std::vector<Edge> edges;
  int start_node = 0, straight_edge = 0;
};

int add_edge(Plan& plan, int a, int b) {
  Edge e;
  e.a = a;
  e.b = b;
  const Vec3 d = plan.nodes[b].p - plan.nodes[a].p;
  e.length = d.head<2>().norm();
  e.za = plan.nodes[a].p.z();
  e.zb = plan.nodes[b].p.z();
  plan.edges.push_back(e);
  const int id = static_cast<int>(plan.edges.size()) - 1;
  plan.nodes[a].edges.push_back(id);
  plan.nodes[b].edges.push_back(id);
  return id;
}

bool connected_without(const Plan& plan, int skip_edge) {
  std::vector<char> seen(plan.nodes.size(), 0);
  std::vector<int> stack{0};
  seen[0] = 1;
  std::size_t count = 1;
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    for (int e : plan.nodes[n].edges) {
      if (e == skip_edge) continue;
      const int m = plan.edges[e].a == n ? plan.edges[e].b : plan.edges[e].a;
      if (!seen[m]) {
        seen[m] = 1;
        ++count;
        stack.push_back(m);
      }
    }
  }
  return count == plan.nodes.size();
}

void remove_edge(Plan& plan, int e) {
  for (int end : {plan.edges[e].a, plan.edges[e].b}) {
    auto& v = plan.nodes[end].edges;
    v.erase(std::remove(v.begin(), v.end(), e), v.end());
  }
  plan.edges[e].length = -1.0;  // tombstone; compacted below
}

Plan make_plan(const MineParams& p, Rng& rng) {
  Plan plan;
  const double S = p.spacing_m;
  const double flat = p.junction_radius_m + p.turn_radius_m;
  const double blend = 10.0;
  auto jitter = [&]() { return rng.uniform(-p.node_jitter_m, p.node_jitter_m); };

  // Upper grid at z = 0; node (i, j) → index i * ny + j.
  for (int i = 0; i < p.upper_nx; ++i)
    for (int j = 0; j < p.upper_ny; ++j) plan.nodes.push_back({Vec3(i * S + jitter(), j * S + jitter(), 0.0), {}});
  const int jm = p.upper_ny / 2;
  const int west = (p.upper_nx - 1) * p.upper_ny + jm;  // west end of the long straight
  // Lower grid east of the straight; rows step down away from the straight's row (declines).
  const Vec3 east_end = plan.nodes[west].p + Vec3(p.straight_length_m, 0.0, -p.level_drop_m);
  const int jl = p.lower_ny / 2;
  const double row_drop = p.decline_grade * (S - 2 * flat - blend);
  const int lower0 = static_cast<int>(plan.nodes.size());
  for (int i = 0; i < p.lower_nx; ++i)
    for (int j = 0; j < p.lower_ny; ++j) {
      Vec3 q(east_end.x() + i * S, east_end.y() + (j - jl) * S, east_end.z() - row_drop * std::abs(j - jl));
      if (!(i == 0 && j == jl)) {
        q.x() += jitter();
        q.y() += jitter();
      }
      plan.nodes.push_back({q, {}});
    }
  auto grid_edges = [&](int base, int nx, int ny) {
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j) {
        if (i + 1 < nx) add_edge(plan, base + i * ny + j, base + (i + 1) * ny + j);
        if (j + 1 < ny) add_edge(plan, base + i * ny + j, base + i * ny + j + 1);
      }
  };
  grid_edges(0, p.upper_nx, p.upper_ny);
  grid_edges(lower0, p.lower_nx, p.lower_ny);
  plan.straight_edge = add_edge(plan, west, lower0 + jl);
  plan.edges[plan.straight_edge].straight = true;
  plan.start_node = west;

  // Leave out some grid tunnels, keeping the network connected and every junction ≥ 2 ways.
  const int grid_edge_count = plan.straight_edge;
  const int drops = static_cast<int>(std::floor(p.edge_drop_fraction * grid_edge_count + 0.5));
  for (int attempt = 0, dropped = 0; dropped < drops && attempt < 20 * grid_edge_count + 20; ++attempt) {
    const int e = static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(grid_edge_count)));
    if (plan.edges[e].length < 0) continue;
    if (plan.nodes[plan.edges[e].a].edges.size() <= 2 || plan.nodes[plan.edges[e].b].edges.size() <= 2) continue;
    if (!connected_without(plan, e)) continue;
    remove_edge(plan, e);
    ++dropped;
  }

  // Dead-end drifts: outward from boundary junctions (never from the straight's ends).
  std::vector<std::pair<int, V2>> candidates;
  auto boundary = [&](int base, int nx, int ny) {
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j) {
        const int n = base + i * ny + j;
        if (n == west || n == lower0 + jl) continue;
        if (i == 0) candidates.push_back({n, V2(-1, 0)});
        if (i == nx - 1) candidates.push_back({n, V2(1, 0)});
        if (j == 0) candidates.push_back({n, V2(0, -1)});
        if (j == ny - 1) candidates.push_back({n, V2(0, 1)});
      }
  };
  boundary(0, p.upper_nx, p.upper_ny);
  boundary(lower0, p.lower_nx, p.lower_ny);
  std::vector<char> used_node(plan.nodes.size(), 0);
  for (int k = 0; k < p.dead_ends && !candidates.empty(); ++k) {
    const std::size_t c = rng.uniform_index(candidates.size());
    const auto [n, dir] = candidates[c];
    candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(c));
    if (used_node[n]) {
      --k;
      continue;
    }
    used_node[n] = 1;
    const double len = p.dead_end_length_m * rng.uniform(0.7, 1.3) + flat;
    const double a = rng.uniform(-0.2, 0.2);  // a few degrees off the grid direction
    const V2 d(dir.x() * std::cos(a) - dir.y() * std::sin(a), dir.x() * std::sin(a) + dir.y() * std::cos(a));
    Node tip{plan.nodes[n].p + Vec3(d.x() * len, d.y() * len, 0.0), {}, true};
    plan.nodes.push_back(tip);
    const int e = add_edge(plan, n, static_cast<int>(plan.nodes.size()) - 1);
    plan.edges[e].dead_end = true;
  }

  // Compact away dropped edges.
  std::vector<int> remap(plan.edges.size(), -1);
  std::vector<Edge> kept;
  for (std::size_t e = 0; e < plan.edges.size(); ++e)
    if (plan.edges[e].length >= 0) {
      remap[e] = static_cast<int>(kept.size());
      kept.push_back(plan.edges[e]);
    }
  plan.edges = std::move(kept);
  for (Node& n : plan.nodes)
    for (int& e : n.edges) e = remap[e];
  plan.straight_edge = remap[plan.straight_edge];

  // Floor profiles and surface classes.
  const std::uint16_t base_wall = mid(material_by_name(p.wall_material));
  for (Edge& e : plan.edges) {
    e.flat = flat;
    e.blend = blend;
    const double middle = e.length - 2 * flat - blend;
    if (e.za == e.zb) {
      e.grade = 0.0;
    } else if (middle <= 0.0) {
      throw WorldParamError("spacing_m", "tunnels of " + std::to_string(e.length) + " m are too short for junction zones of " +
                                             std::to_string(flat) + " m at each end (raise spacing_m)");
    } else {
      e.grade = (e.zb - e.za) / middle;
    }
    if (std::abs(e.grade) > 1.0 / 7.0 + 1e-9)
      throw WorldParamError("decline_grade", "a decline would be steeper than 1:7 (grade " + std::to_string(std::abs(e.grade)) + ")");
    const bool shot = rng.bernoulli(p.shotcrete_fraction);
    e.wall = shot ? mid(MaterialId::Shotcrete) : base_wall;
    e.mesh_roof = !shot && rng.bernoulli(p.mesh_fraction);
    e.duct = p.ducts && !e.dead_end && (e.straight || rng.bernoulli(0.5));
    e.tray = p.cable_trays && !e.dead_end && rng.bernoulli(0.6);
  }
  return plan;
}

// ---------------------------------------------------------------- field
struct Prim {
  bool chamber = false;
  V2 a = V2::Zero(), d = V2::UnitX();  // tunnel: start and unit direction; chamber: centre
  double length = 0.0;                  // tunnel length (u ∈ [0, length] for the floor profile)
  double u_lo = 0.0, u_hi = 0.0;        // tunnel extent (capped beyond)
  double half_w = 3.0, wall_h = 3.5, rise = 1.5;
  const Edge* edge = nullptr;           // floor profile (tunnels)
  double floor_z = 0.0;                 // chambers and niches: flat floor
  bool ruts = false;
  std::uint16_t wall = 0;
  bool mesh_roof = false;
  V2 lo, hi;  // plan bounds of the solid boundary
  double zlo = 0, zhi = 0;
};

struct FloorFeature {
  V2 c;
  V2 d;           // along-tunnel direction (bumps)
  double size;    // pothole radius or bump half length
  double height;  // + bump, − pothole
  double half_w;  // bumps: lateral half width
  bool bump;
};

// Cross-section: the union of a half-infinite box (walls up to the springline) and an ellipse
// (the arch). Box distance is exact; the ellipse uses the k0(k0−1)/k1 approximation (Quilez).
inline double profile(double s, double h, double a, double wall_h, double rise) {
  const double dx = std::abs(s) - a, dy = h - wall_h;
  const double box = (dx > 0 || dy > 0) ? std::hypot(std::max(dx, 0.0), std::max(dy, 0.0)) : std::max(dx, dy);
  const double t = h - wall_h;
  const double k0 = std::sqrt((s / a) * (s / a) + (t / rise) * (t / rise));
  const double k1 = std::sqrt((s / (a * a)) * (s / (a * a)) + (t / (rise * rise)) * (t / (rise * rise)));
  const double ell = k1 > 1e-12 ? k0 * (k0 - 1.0) / k1 : -std::min(a, rise);
  return std::min(box, ell);
}

class MineField {
 public:
  MineField(const MineParams& p, const Plan& plan, std::uint64_t seed) : p_(p), plan_(plan), seed_(seed) {
    noise_.wavelength_m = p.wall_noise_wavelength_m;
    noise_.octaves = 3;
  }

  std::vector<Prim> prims;
  std::vector<FloorFeature> features;

  Vec3 bounds_lo() const { return Vec3(lo_.x(), lo_.y(), zlo_ - 2.0); }
  Vec3 bounds_hi() const { return Vec3(hi_.x(), hi_.y(), zhi_ + 2.0); }

  // Primitives whose (margin-expanded) bounds overlap the box.
  void candidates(const Vec3& lo, const Vec3& hi, std::vector<int>& out) const {
    out.clear();
    const int i0 = cell_x(lo.x()), i1 = cell_x(hi.x()), j0 = cell_y(lo.y()), j1 = cell_y(hi.y());
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j)
        for (int q : bins_[static_cast<std::size_t>(i) * ny_ + j]) {
          const Prim& pr = prims[q];
          if (pr.lo.x() - kMargin > hi.x() || pr.hi.x() + kMargin < lo.x() || pr.lo.y() - kMargin > hi.y() ||
              pr.hi.y() + kMargin < lo.y() || pr.zlo - kMargin > hi.z() || pr.zhi + kMargin < lo.z())
            continue;
          out.push_back(q);
        }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

  double floor_disp(double x, double y) const {
    const int i = cell_x(x), j = cell_y(y);
    double d = 0.0;
    for (int q : fbins_[static_cast<std::size_t>(i) * ny_ + j]) {
      const FloorFeature& f = features[q];
      const V2 r(x - f.c.x(), y - f.c.y());
      if (f.bump) {
        const double along = r.dot(f.d), lat = f.d.x() * r.y() - f.d.y() * r.x();
        if (std::abs(along) >= f.size || std::abs(lat) >= f.half_w) continue;
        const double la = 0.5 * (1.0 + std::cos(M_PI * along / f.size));
        const double ll = std::min(1.0, 2.0 * (1.0 - std::abs(lat) / f.half_w));
        d += f.height * la * ll;
      } else {
        const double rr = r.norm() / f.size;
        if (rr >= 1.0) continue;
        d += f.height * (1.0 - rr * rr) * (1.0 - rr * rr);
      }
    }
    return d;
  }

  // Field value of one primitive (without the shared wall noise, added by the caller).
  void prim_terms(const Prim& q, const Vec3& x, double& shell, double& floor_term) const {
    if (q.chamber) {
      const double r = std::hypot(x.x() - q.a.x(), x.y() - q.a.y());
      shell = profile(r, x.z() - q.floor_z, q.half_w, q.wall_h, q.rise);
      floor_term = q.floor_z - x.z();
      return;
    }
    const double rx = x.x() - q.a.x(), ry = x.y() - q.a.y();
    const double u = rx * q.d.x() + ry * q.d.y();
    const double s = q.d.x() * ry - q.d.y() * rx;
    const double fz = q.edge ? q.edge->z(u) : q.floor_z;
    shell = std::max(profile(s, x.z() - fz, q.half_w, q.wall_h, q.rise), std::max(q.u_lo - u, u - q.u_hi));
    double rut = 0.0;
    if (q.ruts) {
      const double w = 0.5 * p_.rut_width_m, t = std::abs(std::abs(s) - 0.5 * p_.rut_track_m) / w;
      if (t < 1.0) {
        const double fade = std::clamp(std::min(u, q.length - u) / 6.0 - 1.0, 0.0, 1.0);
        rut = -p_.rut_depth_m * (1 - t * t) * (1 - t * t) * fade;
      }
    }
    floor_term = fz + rut - x.z();
  }

  double wall_noise(const Vec3& x) const {
    return p_.wall_noise_m > 0 ? p_.wall_noise_m * fbm3(seed_, x.x(), x.y(), x.z(), noise_) : 0.0;
  }

  // Full field with the primitive that attains it. Far from the surface (further than the noise
  // and floor displacement can move it, plus two voxels) the noise-free value is returned: it has
  // the right sign there and such values never take part in surface interpolation.
  double eval(const Vec3& x, const std::vector<int>& cand, int* which = nullptr) const {
    const std::size_t n = cand.size();
    if (shell_.size() < n) {
      shell_.resize(n);
      fl_.resize(n);
    }
    double* shell = shell_.data();
    double* fl = fl_.data();
    double best0 = kClamp;
    int arg = -1;
    for (std::size_t i = 0; i < n; ++i) {
      prim_terms(prims[cand[i]], x, shell[i], fl[i]);
      const double v = std::max(shell[i], fl[i]);
      if (v < best0) {
        best0 = v;
        arg = cand[i];
      }
    }
    if (std::abs(best0) > far_band_) {
      if (which) *which = arg;
      return best0;
    }
    const double noise = wall_noise(x), disp = floor_disp(x.x(), x.y());
    double best = kClamp;
    arg = -1;
    for (std::size_t i = 0; i < n; ++i) {
      const double v = std::max(shell[i] + noise, fl[i] + disp);
      if (v < best) {
        best = v;
        arg = cand[i];
      }
    }
    if (which) *which = arg;
    return best;
  }

  void set_far_band(double m) { far_band_ = m; }

  double eval(const Vec3& x, int* which = nullptr) const {
    std::vector<int> cand;
    candidates(x, x, cand);
    return eval(x, cand, which);
  }

 private:
  static constexpr double kCell = 8.0;
  int cell_x(double x) const { return std::clamp(static_cast<int>(std::floor((x - lo_.x()) / kCell)), 0, nx_ - 1); }
  int cell_y(double y) const { return std::clamp(static_cast<int>(std::floor((y - lo_.y()) / kCell)), 0, ny_ - 1); }
  template <class F>
  void for_cells(const V2& lo, const V2& hi, double margin, F f) {
    const int i0 = cell_x(lo.x() - margin), i1 = cell_x(hi.x() + margin);
    const int j0 = cell_y(lo.y() - margin), j1 = cell_y(hi.y() + margin);
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j) f(bins_or_fbins_select(i, j));
  }
  std::vector<int>& bins_or_fbins_select(int i, int j) {
    return (filling_features_ ? fbins_ : bins_)[static_cast<std::size_t>(i) * ny_ + j];
  }

  const MineParams& p_;
  const Plan& plan_;
  std::uint64_t seed_;
  FbmParams noise_;
  V2 lo_, hi_;
  double zlo_ = 1e300, zhi_ = -1e300;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<int>> bins_, fbins_;
  bool filling_features_ = false;
  double far_band_ = 1.0;
  mutable std::vector<double> shell_, fl_;  // scratch of eval() (single-threaded use)

 public:
  void index_all() {
    filling_features_ = false;
    index_prims_and_features();
  }

 private:
  void index_prims_and_features() {
    lo_ = V2::Constant(1e300);
    hi_ = V2::Constant(-1e300);
    for (const Prim& q : prims) {
      lo_ = lo_.cwiseMin(q.lo);
      hi_ = hi_.cwiseMax(q.hi);
      zlo_ = std::min(zlo_, q.zlo);
      zhi_ = std::max(zhi_, q.zhi);
    }
    lo_ -= V2::Constant(kMargin + 1);
    hi_ += V2::Constant(kMargin + 1);
    nx_ = static_cast<int>(std::ceil((hi_.x() - lo_.x()) / kCell)) + 1;
    ny_ = static_cast<int>(std::ceil((hi_.y() - lo_.y()) / kCell)) + 1;
    bins_.assign(static_cast<std::size_t>(nx_) * ny_, {});
    fbins_.assign(static_cast<std::size_t>(nx_) * ny_, {});
    filling_features_ = false;
    for (std::size_t i = 0; i < prims.size(); ++i)
      for_cells(prims[i].lo, prims[i].hi, kMargin, [&](std::vector<int>& b) { b.push_back(static_cast<int>(i)); });
    filling_features_ = true;
    for (std::size_t i = 0; i < features.size(); ++i) {
      const double r = features[i].bump ? std::max(features[i].size, features[i].half_w) : features[i].size;
      for_cells(features[i].c, features[i].c, r, [&](std::vector<int>& b) { b.push_back(static_cast<int>(i)); });
    }
    filling_features_ = false;
  }
};

// ---------------------------------------------------------------- building
Vec3 edge_point(const Plan& plan, const Edge& e, double u, double s = 0.0, double h = 0.0) {
  const Vec3 a = plan.nodes[e.a].p, b = plan.nodes[e.b].p;
  const V2 d = (b - a).head<2>().normalized();
  const V2 left(-d.y(), d.x());
  const V2 xy = a.head<2>() + d * u + left * s;
  return Vec3(xy.x(), xy.y(), e.z(u) + h);
}

Iso3 frame_along(const Vec3& origin, const Vec3& forward, const Vec3& up_hint) {
  const Vec3 x = forward.normalized();
  Vec3 z = (up_hint - up_hint.dot(x) * x);
  if (z.norm() < 1e-9) z = x.unitOrthogonal();
  z.normalize();
  const Vec3 y = z.cross(x);
  Iso3 T = Iso3::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = origin;
  return T;
}

void build_prims(const MineParams& p, const Plan& plan, Rng& rng, MineField& field) {
  const double W = p.width_m, a = 0.5 * W, amp = p.wall_noise_m;
  const double top = p.wall_height_m + p.roof_rise_m;
  for (const Edge& e : plan.edges) {
    Prim q;
    const Vec3 A = plan.nodes[e.a].p, B = plan.nodes[e.b].p;
    q.a = A.head<2>();
    q.d = (B - A).head<2>().normalized();
    q.length = e.length;
    q.u_lo = plan.nodes[e.a].dead_end_tip ? 0.0 : -0.3 * W;
    q.u_hi = plan.nodes[e.b].dead_end_tip ? e.length : e.length + 0.3 * W;
    q.half_w = a;
    q.wall_h = p.wall_height_m;
    q.rise = p.roof_rise_m;
    q.edge = &e;
    q.ruts = !e.dead_end && p.rut_depth_m > 0;
    q.wall = e.wall;
    q.mesh_roof = e.mesh_roof;
    const V2 left(-q.d.y(), q.d.x());
    q.lo = V2::Constant(1e300);
    q.hi = V2::Constant(-1e300);
    for (double u : {q.u_lo, q.u_hi})
      for (double s : {-(a + amp), a + amp}) {
        const V2 c = q.a + q.d * u + left * s;
        q.lo = q.lo.cwiseMin(c);
        q.hi = q.hi.cwiseMax(c);
      }
    q.zlo = std::min(e.za, e.zb) - 0.5;
    q.zhi = std::max(e.za, e.zb) + top + amp;
    field.prims.push_back(q);
  }
  const std::uint16_t base_wall = mid(material_by_name(p.wall_material));
  for (const Node& n : plan.nodes) {
    if (n.edges.size() < 2) continue;
    Prim q;
    q.chamber = true;
    q.a = n.p.head<2>();
    q.half_w = p.junction_radius_m;
    q.wall_h = p.wall_height_m;
    q.rise = p.roof_rise_m;
    q.floor_z = n.p.z();
    q.wall = rng.bernoulli(p.shotcrete_fraction) ? mid(MaterialId::Shotcrete) : base_wall;
    q.lo = q.a - V2::Constant(q.half_w + amp);
    q.hi = q.a + V2::Constant(q.half_w + amp);
    q.zlo = n.p.z() - 0.5;
    q.zhi = n.p.z() + top + amp;
    field.prims.push_back(q);
  }
  // Niches: short capped side drifts (none on the long straight or in dead ends).
  const double depth = 4.0;
  for (const Edge& e : plan.edges) {
    if (e.straight || e.dead_end) continue;
    const double usable = e.length - 2 * e.flat - 6.0;
    if (usable <= 0) continue;
    const std::uint64_t count = rng.poisson(p.niches_per_km * usable / 1000.0);
    std::vector<double> placed;
    for (std::uint64_t k = 0; k < count; ++k) {
      const double u0 = e.flat + 3.0 + rng.uniform() * usable;
      const double side = rng.bernoulli(0.5) ? 1.0 : -1.0;
      bool clash = false;
      for (double u : placed) clash |= std::abs(u - u0) < 10.0;
      if (clash) continue;
      placed.push_back(u0);
      Prim q;
      const Vec3 c = edge_point(plan, e, u0);
      const V2 d = (plan.nodes[e.b].p - plan.nodes[e.a].p).head<2>().normalized();
      q.a = c.head<2>();
      q.d = side * V2(-d.y(), d.x());
      q.length = a + depth;
      q.u_lo = 0.0;
      q.u_hi = a + depth;
      q.half_w = 2.0;
      q.wall_h = 2.8;
      q.rise = 0.8;
      q.floor_z = c.z();
      q.wall = e.wall;
      const V2 far = q.a + q.d * q.u_hi;
      q.lo = q.a.cwiseMin(far) - V2::Constant(q.half_w + amp);
      q.hi = q.a.cwiseMax(far) + V2::Constant(q.half_w + amp);
      q.zlo = c.z() - 0.5;
      q.zhi = c.z() + q.wall_h + q.rise + amp;
      field.prims.push_back(q);
    }
  }
  // Floor features along the drivable tunnels.
  for (const Edge& e : plan.edges) {
    if (e.dead_end) continue;
    const V2 d = (plan.nodes[e.b].p - plan.nodes[e.a].p).head<2>().normalized();
    if (p.pothole_depth_m > 0 && p.pothole_spacing_m > 0)
      for (double u = -p.pothole_spacing_m * std::log(1.0 - rng.uniform()); u < e.length;
           u += -p.pothole_spacing_m * std::log(1.0 - rng.uniform())) {
        const Vec3 c = edge_point(plan, e, u, rng.uniform(-(a - 0.8), a - 0.8));
        field.features.push_back({c.head<2>(), d, 0.5 * p.pothole_diameter_m * rng.uniform(0.7, 1.3),
                                  -p.pothole_depth_m * rng.uniform(0.6, 1.2), 0.0, false});
      }
    if (p.bump_height_m > 0 && p.bump_spacing_m > 0)
      for (double u = -p.bump_spacing_m * std::log(1.0 - rng.uniform()); u < e.length;
           u += -p.bump_spacing_m * std::log(1.0 - rng.uniform())) {
        const Vec3 c = edge_point(plan, e, u);
        field.features.push_back({c.head<2>(), d, 0.5 * p.bump_length_m, p.bump_height_m * rng.uniform(0.6, 1.2), a, true});
      }
  }
}

// Point on the wall: march from `from` along `dir` until the field turns solid, then bisect.
bool find_wall(const MineField& f, const Vec3& from, const Vec3& dir, double max_t, Vec3& hit, Vec3& normal) {
  double t0 = 0.0, t = 0.0;
  bool found = false;
  for (t = 0.25; t <= max_t; t += 0.25) {
    if (f.eval(from + dir * t) >= 0.0) {
      found = true;
      break;
    }
    t0 = t;
  }
  if (!found) return false;
  double lo = t0, hi = t;
  for (int i = 0; i < 10; ++i) {
    const double m = 0.5 * (lo + hi);
    (f.eval(from + dir * m) >= 0.0 ? hi : lo) = m;
  }
  hit = from + dir * lo;
  const double e = 0.05;
  Vec3 g;
  for (int k = 0; k < 3; ++k) {
    Vec3 dp = Vec3::Zero();
    dp[k] = e;
    g[k] = f.eval(hit + dp) - f.eval(hit - dp);
  }
  if (g.norm() < 1e-12) return false;
  normal = -g.normalized();  // the field grows into rock: free space is along −∇f
  return true;
}

void add_machine(MeshBuilder& mb, const Iso3& T) {
  const auto metal = mid(MaterialId::Metal), rubber = mid(MaterialId::Rubber), glass = mid(MaterialId::Glass);
  auto at = [&](const Vec3& c) {
    Iso3 L = Iso3::Identity();
    L.translation() = c;
    return T * L;
  };
  mb.box(at(Vec3(0.0, 0.0, 1.05)), Vec3(2.4, 1.1, 0.55), metal);    // frame and engine
  mb.box(at(Vec3(-0.8, 0.0, 2.1)), Vec3(0.7, 0.8, 0.5), glass);     // cab
  mb.box(at(Vec3(2.9, 0.0, 0.9)), Vec3(0.35, 1.2, 0.5), metal);     // bucket
  for (double x : {-1.5, 1.5})
    for (double y : {-1.15, 1.15}) {
      // Wheel axis along the machine's y: rotating z by −90° about x gives +y.
      Iso3 W = at(Vec3(x, y - 0.25, 0.6));
      W.linear() = T.linear() * Eigen::AngleAxisd(-M_PI / 2, Vec3::UnitX()).toRotationMatrix();
      mb.cylinder(W, 0.6, 0.5, 16, rubber);
    }
}

void add_clutter(const MineParams& p, const Plan& plan, Rng& rng, const MineField& field, TriangleMesh& mesh) {
  MeshBuilder mb(mesh);
  const double a = 0.5 * p.width_m;
  for (const Edge& e : plan.edges) {
    const Vec3 A = plan.nodes[e.a].p, B = plan.nodes[e.b].p;
    const Vec3 fwd = Vec3(B.x() - A.x(), B.y() - A.y(), 0.0).normalized();
    const double u0 = p.junction_radius_m + 1.0;
    const double u1 = e.length - (plan.nodes[e.b].dead_end_tip ? 1.0 : p.junction_radius_m + 1.0);
    if (e.duct) {  // ventilation duct under the roof on the right, in 10 m pieces along the floor profile
      for (double u = u0; u < u1; u += 10.0) {
        const double ue = std::min(u + 10.0, u1);
        const Vec3 s0 = edge_point(plan, e, u, -(a - 0.9), p.wall_height_m + 0.15);
        const Vec3 s1 = edge_point(plan, e, ue, -(a - 0.9), p.wall_height_m + 0.15);
        const Iso3 T = frame_along(s0, s1 - s0, Vec3::UnitZ());
        Iso3 C = T;
        C.linear() = T.linear() * Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()).toRotationMatrix();  // z along the duct
        mb.cylinder(C, 0.4, (s1 - s0).norm() + 0.02, 12, mid(MaterialId::Plastic));
      }
    }
    if (e.tray) {  // cable tray on the left wall
      for (double u = u0; u + 1.0 < u1; u += 6.0) {
        const double ue = std::min(u + 6.0, u1);
        const Vec3 s0 = edge_point(plan, e, u, a - 0.35, 2.6), s1 = edge_point(plan, e, ue, a - 0.35, 2.6);
        const Iso3 T = frame_along(0.5 * (s0 + s1), s1 - s0, Vec3::UnitZ());
        mb.box(T, Vec3(0.5 * (s1 - s0).norm(), 0.2, 0.04), mid(MaterialId::Metal));
      }
    }
    if (p.rock_bolts && p.rock_bolt_spacing_m > 0) {
      const double dirs[5][2] = {{-1.0, 0.15}, {-0.6, 0.8}, {0.0, 1.0}, {0.6, 0.8}, {1.0, 0.15}};
      for (double u = u0 + 0.5 * p.rock_bolt_spacing_m; u < u1; u += p.rock_bolt_spacing_m) {
        const Vec3 c = edge_point(plan, e, u, 0.0, 0.6 * p.wall_height_m);
        const Vec3 left(-fwd.y(), fwd.x(), 0.0);
        for (const auto& d2 : dirs) {
          const Vec3 dir = (left * d2[0] + Vec3::UnitZ() * d2[1]).normalized();
          Vec3 hit, n;
          if (!find_wall(field, c, dir, 8.0, hit, n)) continue;
          if (n.dot(-dir) < 0.5) continue;  // a niche mouth or a ragged spot: no plate
          // Plate frame: local z along the wall normal, x along the tunnel.
          Iso3 Q = Iso3::Identity();
          Q.linear().col(2) = n;
          Q.linear().col(0) = (fwd - fwd.dot(n) * n).normalized();
          Q.linear().col(1) = n.cross(Q.linear().col(0));
          Q.translation() = hit + n * 0.004;
          mb.box(Q, Vec3(0.075, 0.075, 0.012), mid(MaterialId::Metal));
        }
      }
    }
    if (p.machinery && e.dead_end) {  // a parked loader near the face of each dead end
      const int tip = plan.nodes[e.b].dead_end_tip ? e.b : e.a;
      const Vec3 base = plan.nodes[tip].p - (tip == e.b ? fwd : Vec3(-fwd)) * 6.0;
      const Vec3 heading = rng.bernoulli(0.5) ? fwd : Vec3(-fwd);
      add_machine(mb, frame_along(base, heading, Vec3::UnitZ()));
    }
  }
}

void assign_materials(const MineField& field, std::size_t first_tri, TriangleMesh& mesh, std::uint16_t fallback) {
  std::vector<int> cand;
  for (std::size_t t = first_tri; t < mesh.triangle_count(); ++t) {
    const Vec3 c = (triangle_vertex(mesh, t, 0) + triangle_vertex(mesh, t, 1) + triangle_vertex(mesh, t, 2)) / 3.0;
    field.candidates(c, c, cand);
    int which = -1;
    field.eval(c, cand, &which);
    if (which < 0) {
      mesh.material[t] = fallback;
      continue;
    }
    const Prim& q = field.prims[which];
    double fz = q.floor_z;
    if (!q.chamber && q.edge) fz = q.edge->z((c.head<2>() - q.a).dot(q.d));
    const double h = c.z() - fz;
    const Vec3 n = triangle_normal(mesh, t);
    if (n.z() > 0.6 && h < 0.6)
      mesh.material[t] = mid(MaterialId::Gravel);
    else if (q.mesh_roof && h > q.wall_h)
      mesh.material[t] = mid(MaterialId::SteelMesh);
    else
      mesh.material[t] = q.wall;
  }
}

// ---------------------------------------------------------------- route
Route make_route(const MineParams& p, const Plan& plan, Rng& rng) {
  // Walk: from the start node along the straight, then at each junction take the least-driven
  // tunnel other than the one just driven (no U-turns, no dead ends), ties broken at random.
  std::vector<int> visits(plan.edges.size(), 0);
  std::vector<int> walk_nodes{plan.start_node};
  std::vector<int> walk_edges;
  double length = 0.0;
  int node = plan.start_node, came = -1, next_edge = plan.straight_edge;
  // Fillets cut corners, so walk a little further than the route needs.
  const double need = 1.1 * p.route_length_m + 4.0 * p.spacing_m;
  while (length < need) {
    if (next_edge < 0) {
      int best = -1, best_visits = 1 << 30, ties = 0;
      for (int e : plan.nodes[node].edges) {
        if (e == came || plan.edges[e].dead_end) continue;
        if (visits[e] < best_visits) {
          best_visits = visits[e];
          best = e;
          ties = 1;
        } else if (visits[e] == best_visits && rng.uniform_index(static_cast<std::uint64_t>(++ties)) == 0) {
          best = e;
        }
      }
      if (best < 0 || best_visits >= p.max_passes) {
        double network = 0.0;
        for (const Edge& e : plan.edges)
          if (!e.dead_end) network += e.length;
        throw WorldParamError("route_length_m", "the network (" + std::to_string(static_cast<int>(network)) +
                                                    " m of drivable tunnels, each driven at most max_passes = " +
                                                    std::to_string(p.max_passes) + " times) cannot give a " +
                                                    std::to_string(p.route_length_m) + " m route");
      }
      next_edge = best;
    }
    const Edge& e = plan.edges[next_edge];
    ++visits[next_edge];
    length += e.length;
    node = e.a == node ? e.b : e.a;
    walk_edges.push_back(next_edge);
    walk_nodes.push_back(node);
    came = next_edge;
    next_edge = -1;
  }
  std::vector<V2> corners;
  std::vector<double> radius;
  for (int n : walk_nodes) {
    corners.push_back(plan.nodes[n].p.head<2>());
    radius.push_back(p.turn_radius_m);
  }
  const std::vector<PathSample> path = fillet_path(corners, radius, p.route_spacing_m);
  Route route;
  for (const PathSample& s : path) {
    RoutePoint rp;
    double z = 0.0, speed = p.cruise_speed_mps;
    if (s.leg >= 0) {
      const Edge& e = plan.edges[walk_edges[s.leg]];
      const bool fwd = e.a == walk_nodes[s.leg];
      z = e.z(fwd ? s.leg_u_m : e.length - s.leg_u_m);
      const double to_start = s.leg_u_m, to_end = e.length - s.leg_u_m;
      const double zone = p.junction_radius_m + 4.0;
      if ((to_start < zone && plan.nodes[walk_nodes[s.leg]].edges.size() >= 3) ||
          (to_end < zone && plan.nodes[walk_nodes[s.leg + 1]].edges.size() >= 3))
        speed = std::min(speed, p.junction_speed_mps);
    } else {
      const Node& n = plan.nodes[walk_nodes[s.corner]];
      z = n.p.z();
      speed = std::min(speed, std::sqrt(p.lateral_accel_mps2 / std::abs(s.curvature)));
      if (n.edges.size() >= 3) speed = std::min(speed, p.junction_speed_mps);
    }
    rp.p_W = Vec3(s.xy.x(), s.xy.y(), z);
    rp.target_speed_mps = speed;
    route.points.push_back(rp);
  }
  // Cut at route_length_m measured in 3-D (declines add a little to the plan length).
  double s3 = 0.0;
  for (std::size_t i = 1; i < route.points.size(); ++i) {
    const double ds = (route.points[i].p_W - route.points[i - 1].p_W).norm();
    if (s3 + ds >= p.route_length_m - 1e-9) {
      const double t = (p.route_length_m - s3) / ds;
      route.points[i].p_W = route.points[i - 1].p_W + t * (route.points[i].p_W - route.points[i - 1].p_W);
      route.points.resize(t < 1e-6 ? i : i + 1);
      break;
    }
    s3 += ds;
  }
  route.points.front().stop = true;
  route.points.front().stop_s = p.start_standstill_s;
  route.points.back().stop = true;
  return route;
}

void validate(const MineParams& p) {
  auto pos = [](const char* key, double v) {
    if (!(v > 0.0)) throw WorldParamError(key, "must be > 0 (got " + std::to_string(v) + ")");
  };
  pos("width_m", p.width_m);
  pos("wall_height_m", p.wall_height_m);
  pos("roof_rise_m", p.roof_rise_m);
  pos("voxel_m", p.voxel_m);
  pos("spacing_m", p.spacing_m);
  pos("straight_length_m", p.straight_length_m);
  pos("route_length_m", p.route_length_m);
  pos("cruise_speed_mps", p.cruise_speed_mps);
  pos("junction_speed_mps", p.junction_speed_mps);
  pos("turn_radius_m", p.turn_radius_m);
  pos("route_spacing_m", p.route_spacing_m);
  if (p.upper_nx < 2 || p.upper_ny < 2) throw WorldParamError("upper_nx", "the upper grid needs ≥ 2 × 2 junctions");
  if (p.lower_nx < 2 || p.lower_ny < 2) throw WorldParamError("lower_nx", "the lower grid needs ≥ 2 × 2 junctions");
  if (p.junction_radius_m < 0.5 * p.width_m)
    throw WorldParamError("junction_radius_m", "must be ≥ width_m / 2 so junctions are open");
  if (p.voxel_m > p.width_m / 6) throw WorldParamError("voxel_m", "must be ≤ width_m / 6 to resolve the tunnel");
  if (p.wall_noise_m >= 0.25 * p.width_m) throw WorldParamError("wall_noise_m", "must be < width_m / 4");
  if (p.node_jitter_m > 0.2 * p.spacing_m) throw WorldParamError("node_jitter_m", "must be ≤ spacing_m / 5");
  try {
    material_by_name(p.wall_material);
  } catch (const UsageError& e) {
    throw WorldParamError("wall_material", e.what());
  }
}

}  // namespace

World make_mine(const MineParams& p, std::uint64_t seed) {
  validate(p);
  Rng plan_rng = Rng::stream(seed, "worlds.mine.plan");
  Rng detail_rng = Rng::stream(seed, "worlds.mine.detail");
  Rng route_rng = Rng::stream(seed, "worlds.mine.route");
  const Plan plan = make_plan(p, plan_rng);

  MineField field(p, plan, mix64(seed ^ hash_name("worlds.mine.noise")));
  build_prims(p, plan, detail_rng, field);
  field.index_all();

  World w;
  w.kind = "mine";
  w.materials = standard_materials();
  SurfaceNetsParams sn;
  sn.voxel_m = p.voxel_m;
  sn.bounds_lo = field.bounds_lo();
  sn.bounds_hi = field.bounds_hi();
  sn.activate_m = 1.5 * (8 * p.voxel_m * std::sqrt(3.0) / 2) + p.wall_noise_m;
  // Seeds: the floor on the axis of every tunnel; the mesher follows the connected surface.
  for (const Edge& e : plan.edges) sn.seeds.push_back(edge_point(plan, e, 0.5 * e.length));
  field.set_far_band(p.wall_noise_m + std::max(1.2 * p.bump_height_m, 2.4 * p.pothole_depth_m) + 2.0 * p.voxel_m);
  std::vector<int> cand;
  const BlockField f = [&](const Vec3& lo, const Vec3& hi, const std::vector<Vec3>& pts, std::vector<float>& out) {
    field.candidates(lo, hi, cand);
    for (std::size_t i = 0; i < pts.size(); ++i) out[i] = static_cast<float>(field.eval(pts[i], cand));
  };
  const std::uint16_t base_wall = mid(material_by_name(p.wall_material));
  surface_nets(f, sn, base_wall, w.mesh);
  assign_materials(field, 0, w.mesh, base_wall);
  add_clutter(p, plan, detail_rng, field, w.mesh);
  w.route = make_route(p, plan, route_rng);
  return w;
}

}  // namespace raydar
