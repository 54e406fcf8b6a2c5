#include <cstring>

#include "worlds/mesh_builder.hpp"
#include "worlds/world.hpp"

namespace raydar {

std::uint64_t world_hash(const World& w) {
  std::uint64_t h = mesh_hash(w.mesh);
  auto mix = [&h](const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) {
      h ^= p[i];
      h *= 1099511628211ull;
    }
  };
  for (const RoutePoint& p : w.route.points) {
    mix(p.p_W.data(), 3 * sizeof(double));
    mix(&p.target_speed_mps, sizeof(double));
    const unsigned char stop = p.stop ? 1 : 0;
    mix(&stop, 1);
    mix(&p.stop_s, sizeof(double));
  }
  for (const Actor& a : w.actors) {
    h ^= mesh_hash(a.mesh);
    h *= 1099511628211ull;
    const StampedPose q = a.trajectory.pose(a.trajectory.t_begin());
    mix(q.p_W.data(), 3 * sizeof(double));
  }
  return h;
}

}  // namespace raydar
