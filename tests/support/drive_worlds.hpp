#pragma once
// Small worlds for the drive tests: a triangulated floor z = f(x, y) and a filleted route.
#include <functional>
#include <vector>

#include "worlds/route_builder.hpp"
#include "worlds/world.hpp"

namespace raydar::test {

inline TriangleMesh grid_floor(double x0, double x1, double y0, double y1, double step,
                               const std::function<double(double, double)>& z = nullptr, double step_y = 0.0) {
  TriangleMesh m;
  if (step_y <= 0.0) step_y = step;
  const int nx = static_cast<int>((x1 - x0) / step) + 1, ny = static_cast<int>((y1 - y0) / step_y) + 1;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = x0 + step * i, y = y0 + step_y * j;
      m.vertices.insert(m.vertices.end(), {float(x), float(y), float(z ? z(x, y) : 0.0)});
    }
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const std::uint32_t a = j * nx + i, b = a + 1, c = a + nx, d = c + 1;
      m.indices.insert(m.indices.end(), {a, b, d, a, d, c});  // counter-clockwise seen from above
      m.material.insert(m.material.end(), {0, 0});
    }
  return m;
}

// A route through `corners` (z = 0 unless `z` is given) with fillets of `radius_m`, one target
// speed, a start standstill, and optional stop markers at the given interior corners' arcs.
inline Route filleted_route(const std::vector<Eigen::Vector2d>& corners, double radius_m, double speed_mps,
                            double start_hold_s, const std::function<double(double, double)>& z = nullptr,
                            double spacing_m = 1.0) {
  const std::vector<double> radius(corners.size(), radius_m);
  Route r;
  for (const PathSample& s : fillet_path(corners, radius, spacing_m)) {
    RoutePoint p;
    p.p_W = Vec3(s.xy.x(), s.xy.y(), z ? z(s.xy.x(), s.xy.y()) : 0.0);
    p.target_speed_mps = speed_mps;
    r.points.push_back(p);
  }
  r.points.front().stop = true;
  r.points.front().stop_s = start_hold_s;
  r.points.back().stop = true;
  return r;
}

inline World flat_world(const Route& route, double margin_m = 20.0) {
  World w;
  w.kind = "box";
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const RoutePoint& p : route.points) {
    x0 = std::min(x0, p.p_W.x()); x1 = std::max(x1, p.p_W.x());
    y0 = std::min(y0, p.p_W.y()); y1 = std::max(y1, p.p_W.y());
  }
  w.mesh = grid_floor(x0 - margin_m, x1 + margin_m, y0 - margin_m, y1 + margin_m, 5.0);
  w.materials.push_back(Material{});
  w.route = route;
  return w;
}

}  // namespace raydar::test
