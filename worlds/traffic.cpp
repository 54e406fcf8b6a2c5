#include "worlds/traffic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "worlds/param_error.hpp"

namespace raydar {

namespace {

// One piece of an actor's schedule on [t0, t1): standing at u0 (u0 == u1) or moving u0 → u1, its
// heading offset turning yaw0 → yaw1 (about z, relative to the lane direction).
struct SchedulePiece {
  double t0, t1, u0, u1, yaw0, yaw1;
};

// Minimum-jerk blend 10τ³ − 15τ⁴ + 6τ⁵: zero speed and acceleration at both ends (Flash & Hogan
// 1985); its peak rate is 1.875 at τ = ½.
double min_jerk(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
}

std::vector<SchedulePiece> schedule(const ActorSpec& spec, const Lane& lane, double duration_s, Rng& rng) {
  const double v_peak = rng.uniform(spec.speed_min_mps, spec.speed_max_mps);
  const double move_s = 1.875 * lane.length_m / v_peak;
  bool at_far_end = rng.bernoulli(0.5);
  const double first_stop = rng.uniform(spec.stop_min_s, spec.stop_max_s);
  // A random phase: the schedule starts up to one cycle before t = 0.
  double t = -rng.uniform(0.0, first_stop + move_s);
  // A walker arrived facing the end it stands at and turns round during the stop.
  double yaw = spec.turns_at_ends && !at_far_end ? M_PI : 0.0;
  std::vector<SchedulePiece> pieces;
  for (double stop = first_stop; t < duration_s;) {
    const double u = at_far_end ? lane.length_m : 0.0;
    const double turned = spec.turns_at_ends ? yaw + M_PI : yaw;
    pieces.push_back({t, t + stop, u, u, yaw, turned});
    t += stop;
    yaw = turned;
    pieces.push_back({t, t + move_s, u, lane.length_m - u, yaw, yaw});
    t += move_s;
    at_far_end = !at_far_end;
    stop = rng.uniform(spec.stop_min_s, spec.stop_max_s);
  }
  return pieces;
}

// The lane's frame at u: x along the lane (its slope included), z as near up as that allows.
Quat lane_rotation(const Lane& lane, double u) {
  const double h = std::min(0.25, 0.5 * lane.length_m);
  const double a = std::clamp(u - h, 0.0, lane.length_m), b = std::clamp(u + h, 0.0, lane.length_m);
  const Vec3 x = (lane.at(b) - lane.at(a)).normalized();
  const Vec3 y = Vec3::UnitZ().cross(x).normalized();
  Mat3 R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = x.cross(y);
  return Quat(R);
}

double segment_distance(const Vec3& q, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = std::clamp((q - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
  return (a + t * ab - q).norm();
}

}  // namespace

Trajectory shuttle_trajectory(const ActorSpec& spec, const Lane& lane, double duration_s, Rng& rng) {
  const std::vector<SchedulePiece> pieces = schedule(spec, lane, duration_s, rng);
  const double dt = 0.1;
  const auto n = static_cast<std::size_t>(std::ceil(duration_s / dt));
  PoseTrajectory samples;
  samples.reserve(n + 1);
  std::size_t k = 0;
  for (std::size_t i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) * dt;
    while (k + 1 < pieces.size() && t >= pieces[k].t1) ++k;
    const SchedulePiece& pc = pieces[k];
    const double s = min_jerk((t - pc.t0) / (pc.t1 - pc.t0));
    const double u = pc.u0 + s * (pc.u1 - pc.u0);
    const double yaw = pc.yaw0 + s * (pc.yaw1 - pc.yaw0);
    StampedPose sp;
    sp.t = t;
    sp.p_W = lane.at(u);
    sp.q_W_B = lane_rotation(lane, u) * Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()));
    samples.push_back(sp);
  }
  return Trajectory::fit(samples);
}

Lane polyline_lane(const std::vector<Vec3>& path) {
  std::vector<double> s(path.size(), 0.0);  // distance along the path at each point
  for (std::size_t i = 1; i < path.size(); ++i) s[i] = s[i - 1] + (path[i] - path[i - 1]).norm();
  return Lane{s.back(), [path, s](double u) {
                const std::size_t i = static_cast<std::size_t>(std::upper_bound(s.begin() + 1, s.end() - 1, u) - s.begin());
                const double f = std::clamp((u - s[i - 1]) / std::max(s[i] - s[i - 1], 1e-12), 0.0, 1.0);
                return Vec3(path[i - 1] + f * (path[i] - path[i - 1]));
              }};
}

double lane_route_distance(const Lane& lane, const Route& route) {
  double best = std::numeric_limits<double>::infinity();
  const int steps = std::max(1, static_cast<int>(std::ceil(lane.length_m / 0.5)));
  for (int i = 0; i <= steps; ++i) {
    const Vec3 q = lane.at(lane.length_m * i / steps);
    for (std::size_t j = 1; j < route.points.size(); ++j)
      best = std::min(best, segment_distance(q, route.points[j - 1].p_W, route.points[j].p_W));
  }
  return best;
}

void order_by_view(std::vector<Lane>& lanes, const Route& route, Rng& rng) {
  const double cos_half_fov = std::cos(40.0 * M_PI / 180.0);
  std::vector<std::pair<double, double>> key;  // (view distance, random tie-break)
  for (const Lane& lane : lanes) {
    double seen = std::numeric_limits<double>::infinity();
    for (double f : {0.0, 0.5, 1.0}) {
      const Vec3 q = lane.at(f * lane.length_m);
      for (std::size_t j = 1; j < route.points.size(); ++j) {
        const Vec3 p = route.points[j - 1].p_W, d = (route.points[j].p_W - p).normalized(), r = q - p;
        if (r.dot(d) > cos_half_fov * r.norm()) seen = std::min(seen, r.norm());
      }
    }
    key.push_back({std::round(seen), rng.uniform()});
  }
  std::vector<std::size_t> order(lanes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  std::vector<Lane> sorted;
  for (std::size_t i : order) sorted.push_back(lanes[i]);
  lanes.swap(sorted);
}

double traffic_duration_s(const Route& route) {
  if (route.points.empty()) return kTrafficWithoutRouteS;
  double t = 0.0;
  for (std::size_t i = 0; i < route.points.size(); ++i) {
    const RoutePoint& rp = route.points[i];
    if (rp.stop) t += rp.stop_s;
    if (i > 0) t += (rp.p_W - route.points[i - 1].p_W).norm() / std::max(rp.target_speed_mps, 0.1);
  }
  return 1.5 * t + 120.0;
}

void add_traffic(const TrafficParams& p, const std::vector<Lane>& vehicle_lanes, const std::vector<Lane>& person_lanes,
                 Rng& rng, World& w) {
  if (!p.any()) return;
  const double duration = traffic_duration_s(w.route);
  std::size_t next_vehicle_lane = 0, next_person_lane = 0;
  int placed[3] = {0, 0, 0};  // per ActorKind, for the actors' names
  auto clear_by = [&](const ActorSpec& spec) { return p.route_clearance_m + spec.footprint_radius_m(); };
  auto add_actor = [&](ActorKind kind, const Lane& lane) {
    const ActorSpec& spec = actor_spec(kind);
    Actor a;
    a.object_id = static_cast<std::uint32_t>(w.actors.size() + 1);
    a.name = std::string(spec.name) + "_" + std::to_string(++placed[static_cast<int>(kind)]);
    a.mesh = actor_mesh(kind);
    Rng actor_rng = rng.child(a.object_id);
    a.trajectory = shuttle_trajectory(spec, lane, duration, actor_rng);
    w.actors.push_back(std::move(a));
  };
  auto place = [&](ActorKind kind, int count, const char* key) {
    const ActorSpec& spec = actor_spec(kind);
    const bool person = kind == ActorKind::Person;
    const std::vector<Lane>& lanes = person ? person_lanes : vehicle_lanes;
    std::size_t& next = person ? next_person_lane : next_vehicle_lane;
    for (int i = 0; i < count; ++i) {
      while (next < lanes.size() && lane_route_distance(lanes[next], w.route) < clear_by(spec)) ++next;
      if (next == lanes.size()) {
        char clearance[32];
        std::snprintf(clearance, sizeof clearance, "%g", p.route_clearance_m);
        throw WorldParamError(key, "room for only " + std::to_string(i) + " " + spec.name + (i == 1 ? "" : "s") + " (" +
                                       std::to_string(count) + " asked): this " + w.kind + " has no more " +
                                       (person ? "person" : "vehicle") + " lanes clear of the route by route_clearance_m = " +
                                       clearance + " m (docs/WORLDS.md, Traffic)");
      }
      add_actor(kind, lanes[next++]);
    }
  };
  place(ActorKind::Loader, p.loaders, "traffic.loaders");
  place(ActorKind::Pickup, p.pickups, "traffic.pickups");
  place(ActorKind::Person, p.persons, "traffic.persons");
  for (std::size_t i = 0; i < p.lanes.size(); ++i) {
    const ActorSpec& spec = actor_spec(p.lanes[i].kind);
    const Lane lane = polyline_lane(p.lanes[i].path);
    if (!w.route.points.empty()) {
      const double d = lane_route_distance(lane, w.route);
      if (d < clear_by(spec)) {
        char detail[256];
        std::snprintf(detail, sizeof detail,
                      "comes within %.2f m of the route's centre line; a %s's footprint centre must stay %.2f m from it "
                      "(route_clearance_m = %g plus half its footprint's diagonal, %.2f m)",
                      d, spec.name, clear_by(spec), p.route_clearance_m, spec.footprint_radius_m());
        throw WorldParamError("traffic.lanes[" + std::to_string(i) + "].path", detail);
      }
    }
    add_actor(p.lanes[i].kind, lane);
  }
}

}  // namespace raydar
