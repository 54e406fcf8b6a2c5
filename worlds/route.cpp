#include "worlds/world.hpp"

namespace raydar {

double Route::length_m() const {
  double len = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) len += (points[i].p_W - points[i - 1].p_W).norm();
  return len;
}

}  // namespace raydar
