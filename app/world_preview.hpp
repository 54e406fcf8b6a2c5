#pragma once
// Offscreen preview pictures of a world (OSMesa, legacy OpenGL), written as PNG:
//   - a top-down orthographic map with the route drawn on it (back faces are culled, so a tunnel's
//     roof, whose normals face down into the tunnel, is transparent from above and the floors show);
//   - a perspective view from the route's start, looking along the route, lit by a headlamp.
#include <string>
#include <vector>

#include "worlds/world.hpp"

namespace raydar {

struct PreviewOptions {
  int width_px = 1600, height_px = 1200;
  double eye_height_m = 1.8;   // start view: camera above the first route point
  double fov_deg = 75.0;       // start view: vertical field of view
  double look_ahead_m = 15.0;  // start view: look at the route point this far ahead
};

// Throws DataError if rendering or writing fails.
void render_top_png(const World& world, const std::string& path, const PreviewOptions& opt = {});
void render_start_png(const World& world, const std::string& path, const PreviewOptions& opt = {});

// RGB8 image (rows top to bottom) → PNG. Throws DataError on failure.
void write_png_rgb(const std::string& path, int width, int height, const std::vector<unsigned char>& rgb);

}  // namespace raydar
