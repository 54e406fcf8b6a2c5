#include "worlds/world_io.hpp"

#include <cstdio>
#include <memory>

#include "sim/error.hpp"

namespace raydar {
namespace {
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

File open_out(const std::string& path) {
  File f(std::fopen(path.c_str(), "w"));
  if (!f) throw DataError(path + ": cannot open for writing");
  return f;
}
void close_checked(File& f, const std::string& path) {
  if (std::ferror(f.get()) || std::fclose(f.release()) != 0) throw DataError(path + ": write failed");
}
}  // namespace

void write_route_csv(const std::string& path, const Route& route) {
  File f = open_out(path);
  std::fprintf(f.get(), "s_m,x,y,z,target_speed_mps,stop,stop_s\n");
  double s = 0.0;
  for (std::size_t i = 0; i < route.points.size(); ++i) {
    const RoutePoint& p = route.points[i];
    if (i > 0) s += (p.p_W - route.points[i - 1].p_W).norm();
    std::fprintf(f.get(), "%.4f,%.4f,%.4f,%.4f,%.4f,%d,%.3f\n", s, p.p_W.x(), p.p_W.y(), p.p_W.z(), p.target_speed_mps,
                 p.stop ? 1 : 0, p.stop_s);
  }
  close_checked(f, path);
}

void write_materials_csv(const std::string& path, const std::vector<Material>& materials) {
  File f = open_out(path);
  std::fprintf(f.get(), "id,name,sigma0_db,falloff_exponent,specular_fraction,r,g,b\n");
  for (std::size_t i = 0; i < materials.size(); ++i) {
    const Material& m = materials[i];
    std::fprintf(f.get(), "%zu,%s,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n", i, m.name.c_str(), m.sigma0_db, m.falloff_exponent,
                 m.specular_fraction, m.rgb[0], m.rgb[1], m.rgb[2]);
  }
  close_checked(f, path);
}

}  // namespace raydar
