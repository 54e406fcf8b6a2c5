#pragma once
// A closed box room (floor at z = 0, centred on the origin) with normals facing inwards, and a
// straight route along its x axis: the simplest world, for radar and vehicle tests.
#include <cstdint>
#include <string>

#include "worlds/world.hpp"

namespace raydar {

struct BoxParams {
  double length_m = 20.0, width_m = 10.0, height_m = 4.0;  // inner size along x, y, z
  std::string floor_material = "concrete";
  std::string wall_material = "concrete";
  double wall_clearance_m = 2.0;   // the route starts and ends this far from the end walls
  double speed_mps = 1.0;
  double start_standstill_s = 1.0;
  double route_spacing_m = 0.5;
  double floor_grid_m = 1.0;       // floor triangulation (a vehicle's physics prefers small triangles)
};

World make_box(const BoxParams& p, std::uint64_t seed);

}  // namespace raydar
