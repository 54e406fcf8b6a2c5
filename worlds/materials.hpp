#pragma once
// The standard material table shared by every world. Ids are stable: a world's mesh stores them
// per triangle, the radar looks σ⁰ up by id, and the preview colours triangles by id.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "worlds/world.hpp"

namespace raydar {

enum class MaterialId : std::uint16_t {
  Rock = 0,      // blasted rock face
  Shotcrete,     // sprayed concrete lining
  Gravel,        // mine floor, forest road, yard
  Asphalt,
  Concrete,      // facades, curbs, pillars, containers' floors
  Metal,         // machinery, containers, lamp posts, car bodies
  Wood,          // tree trunks (bark), timber
  Foliage,       // crowns: a weak, partly transparent scatterer
  Glass,         // windows: smooth, mostly specular
  Soil,          // forest floor, ditches, grass
  Rubber,        // tyres
  Plastic,       // ventilation ducts, cable sheaths
  SteelMesh,     // rock-support mesh over rock
  Human,         // pedestrians
  Count
};

inline std::uint16_t mid(MaterialId m) { return static_cast<std::uint16_t>(m); }

// The table, indexed by MaterialId. σ⁰ values are 77 GHz-band magnitudes typical for the surface
// class (rough surfaces scatter diffusely with a slow fall-off; smooth ones are specular).
const std::vector<Material>& standard_materials();

// Id of a material name ("rock", "shotcrete", …); throws UsageError listing the allowed names.
MaterialId material_by_name(std::string_view name);
std::vector<std::string> material_names();

}  // namespace raydar
