#include "worlds/noise.hpp"

#include <cmath>

#include "sim/rng.hpp"

namespace raydar {
namespace {

inline double lattice(std::uint64_t seed, std::int64_t i, std::int64_t j, std::int64_t k) {
  std::uint64_t h = seed;
  h = mix64(h ^ (static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull));
  h = mix64(h ^ (static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full));
  h = mix64(h ^ (static_cast<std::uint64_t>(k) * 0x165667B19E3779F9ull));
  return static_cast<double>(h >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

inline double fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }
inline double lerp(double a, double b, double t) { return a + (b - a) * t; }

}  // namespace

double value_noise2(std::uint64_t seed, double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy);
  const double u = fade(x - fx), v = fade(y - fy);
  const double a = lerp(lattice(seed, i, j, 0), lattice(seed, i + 1, j, 0), u);
  const double b = lerp(lattice(seed, i, j + 1, 0), lattice(seed, i + 1, j + 1, 0), u);
  return lerp(a, b, v);
}

double value_noise3(std::uint64_t seed, double x, double y, double z) {
  const double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy), k = static_cast<std::int64_t>(fz);
  const double u = fade(x - fx), v = fade(y - fy), w = fade(z - fz);
  double c[2];
  for (int dz = 0; dz < 2; ++dz) {
    const double a = lerp(lattice(seed, i, j, k + dz), lattice(seed, i + 1, j, k + dz), u);
    const double b = lerp(lattice(seed, i, j + 1, k + dz), lattice(seed, i + 1, j + 1, k + dz), u);
    c[dz] = lerp(a, b, v);
  }
  return lerp(c[0], c[1], w);
}

double fbm2(std::uint64_t seed, double x, double y, const FbmParams& p) {
  double f = 1.0 / p.wavelength_m, amp = 1.0, sum = 0.0, norm = 0.0;
  for (int o = 0; o < p.octaves; ++o) {
    sum += amp * value_noise2(seed + static_cast<std::uint64_t>(o) * 7919u, x * f, y * f);
    norm += amp;
    amp *= p.gain;
    f *= p.lacunarity;
  }
  return norm > 0.0 ? sum / norm : 0.0;
}

double fbm3(std::uint64_t seed, double x, double y, double z, const FbmParams& p) {
  double f = 1.0 / p.wavelength_m, amp = 1.0, sum = 0.0, norm = 0.0;
  for (int o = 0; o < p.octaves; ++o) {
    sum += amp * value_noise3(seed + static_cast<std::uint64_t>(o) * 7919u, x * f, y * f, z * f);
    norm += amp;
    amp *= p.gain;
    f *= p.lacunarity;
  }
  return norm > 0.0 ? sum / norm : 0.0;
}

}  // namespace raydar
