#pragma once
// What every procedural world provides: one triangle mesh with a material per triangle (shared by
// the radar's Embree scene and the vehicle's Bullet collision shape), a material table, a
// drivable route and optional moving actors.
#include <cstdint>
#include <string>
#include <vector>

#include "sim/trajectory.hpp"
#include "sim/types.hpp"

namespace raydar {

// Radar and render properties of a surface material.
struct Material {
  std::string name;
  // Backscatter coefficient σ⁰ at normal incidence (dB m²/m²) and its fall-off with incidence
  // angle θ: σ⁰(θ) = σ⁰(0) · cos(θ)^falloff_exponent.
  double sigma0_db = -10.0;
  double falloff_exponent = 2.0;
  double specular_fraction = 0.0;  // share of energy reflected specularly (multipath ghosts)
  float rgb[3] = {0.5f, 0.5f, 0.5f};
};

// Indexed triangle mesh in the world frame. Normals (by winding, counter-clockwise seen from the
// front) face into the drivable space.
struct TriangleMesh {
  std::vector<float> vertices;          // x y z per vertex, world frame, metres
  std::vector<std::uint32_t> indices;   // three per triangle
  std::vector<std::uint16_t> material;  // one material id per triangle (index into the table)

  std::size_t vertex_count() const { return vertices.size() / 3; }
  std::size_t triangle_count() const { return indices.size() / 3; }
};

// The centre line a vehicle should drive.
struct RoutePoint {
  Vec3 p_W = Vec3::Zero();
  double target_speed_mps = 0.0;
  bool stop = false;       // stop marker: the vehicle halts here
  double stop_s = 0.0;     // how long it stands still at a stop marker (the start standstill too)
};

struct Route {
  std::vector<RoutePoint> points;
  double length_m() const;
};

// A moving object: its own mesh (in its own frame) and its own trajectory T_W_A(t).
struct Actor {
  std::uint32_t object_id = 0;  // ≥ 1; 0 is the static world
  std::string name;
  TriangleMesh mesh;            // in the actor frame
  Trajectory trajectory;        // T_W_A(t)
};

struct World {
  std::string kind;  // mine | forest | carpark | box (tests)
  TriangleMesh mesh;
  std::vector<Material> materials;
  Route route;
  std::vector<Actor> actors;
};

// FNV-1a over the mesh, the route and the actors: same seed and parameters → same hash.
std::uint64_t world_hash(const World& world);

}  // namespace raydar
