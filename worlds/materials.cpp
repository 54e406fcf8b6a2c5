#include "worlds/materials.hpp"

#include "sim/error.hpp"

namespace raydar {
namespace {

Material make(const char* name, double sigma0_db, double falloff, double specular, float r, float g, float b) {
  Material m;
  m.name = name;
  m.sigma0_db = sigma0_db;
  m.falloff_exponent = falloff;
  m.specular_fraction = specular;
  m.rgb[0] = r;
  m.rgb[1] = g;
  m.rgb[2] = b;
  return m;
}

std::vector<Material> build_table() {
  // σ⁰(θ) = σ⁰(0)·cos(θ)^n. Rough, diffuse surfaces (rock, gravel, bark) have n ≈ 1–1.5 and
  // little specular energy; smooth ones (asphalt, glass, metal panels) fall off fast and reflect
  // much of the energy specularly, which is what makes multipath ghosts.
  std::vector<Material> t(static_cast<std::size_t>(MaterialId::Count));
  t[mid(MaterialId::Rock)] = make("rock", -8.0, 1.2, 0.05, 0.45f, 0.42f, 0.40f);
  t[mid(MaterialId::Shotcrete)] = make("shotcrete", -10.0, 1.5, 0.10, 0.62f, 0.62f, 0.60f);
  t[mid(MaterialId::Gravel)] = make("gravel", -12.0, 1.3, 0.05, 0.55f, 0.50f, 0.44f);
  t[mid(MaterialId::Asphalt)] = make("asphalt", -18.0, 3.0, 0.30, 0.22f, 0.22f, 0.24f);
  t[mid(MaterialId::Concrete)] = make("concrete", -12.0, 2.0, 0.20, 0.72f, 0.70f, 0.66f);
  t[mid(MaterialId::Metal)] = make("metal", 0.0, 4.0, 0.70, 0.75f, 0.55f, 0.15f);
  t[mid(MaterialId::Wood)] = make("wood", -10.0, 1.2, 0.05, 0.40f, 0.28f, 0.18f);
  t[mid(MaterialId::Foliage)] = make("foliage", -16.0, 0.8, 0.00, 0.16f, 0.40f, 0.14f);
  t[mid(MaterialId::Glass)] = make("glass", -15.0, 6.0, 0.80, 0.45f, 0.65f, 0.80f);
  t[mid(MaterialId::Soil)] = make("soil", -13.0, 1.2, 0.05, 0.36f, 0.42f, 0.22f);
  t[mid(MaterialId::Rubber)] = make("rubber", -12.0, 1.5, 0.10, 0.08f, 0.08f, 0.08f);
  t[mid(MaterialId::Plastic)] = make("plastic", -14.0, 2.5, 0.30, 0.90f, 0.80f, 0.20f);
  t[mid(MaterialId::SteelMesh)] = make("steel_mesh", -4.0, 1.0, 0.10, 0.55f, 0.55f, 0.58f);
  t[mid(MaterialId::Human)] = make("human", -12.0, 1.0, 0.05, 0.85f, 0.30f, 0.25f);
  return t;
}

}  // namespace

const std::vector<Material>& standard_materials() {
  static const std::vector<Material> table = build_table();
  return table;
}

std::vector<std::string> material_names() {
  std::vector<std::string> names;
  for (const Material& m : standard_materials()) names.push_back(m.name);
  return names;
}

MaterialId material_by_name(std::string_view name) {
  const auto& t = standard_materials();
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i].name == name) return static_cast<MaterialId>(i);
  std::string allowed;
  for (const Material& m : t) allowed += (allowed.empty() ? "" : ", ") + m.name;
  throw UsageError("unknown material '" + std::string(name) + "' (allowed: " + allowed + ")");
}

}  // namespace raydar
