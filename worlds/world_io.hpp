#pragma once
// Plain-text tables of a world: the route and the material table as CSV with a header row.
#include <string>
#include <vector>

#include "worlds/world.hpp"

namespace raydar {

// Columns: s_m,x,y,z,target_speed_mps,stop,stop_s (one row per route point; s_m = arc length).
void write_route_csv(const std::string& path, const Route& route);
// Columns: id,name,sigma0_db,falloff_exponent,specular_fraction,r,g,b.
void write_materials_csv(const std::string& path, const std::vector<Material>& materials);

}  // namespace raydar
