#pragma once
// One seeded generator type for the whole project. Every component draws from its own stream,
// derived from (scenario seed, component name), so adding draws in one component never shifts
// another's numbers. The generator (xoshiro256**) and the distributions are ours, so the numbers
// do not depend on the standard library's distribution implementations.
#include <cmath>
#include <cstdint>
#include <string_view>

namespace raydar {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0);
  // The stream of component `name` under scenario seed `seed`.
  static Rng stream(std::uint64_t seed, std::string_view name);
  // A child stream, e.g. one per scan: stream(seed, "radar").child(scan_index).
  Rng child(std::uint64_t index) const;

  // next_u64, uniform and normal's common path are inline: the radar draws ~10⁵ of them a scan.
  std::uint64_t next_u64();
  double uniform();                              // [0, 1)
  double uniform(double lo, double hi);          // [lo, hi)
  std::uint64_t uniform_index(std::uint64_t n);  // [0, n), unbiased
  double normal();                               // N(0, 1), ziggurat
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  bool bernoulli(double p) { return uniform() < p; }
  std::uint64_t poisson(double mean);

  // Equal generators draw the same numbers from here on.
  bool operator==(const Rng&) const = default;

 private:
  // The rest of normal() when the first draw (layer i, signed uniform u) is not inside its layer.
  double normal_slow(int i, double u);
  std::uint64_t s_[4];
  std::uint64_t origin_;  // the seed this stream was made from, for child()
};

namespace rng_detail {
// Ziggurat for N(0, 1) (Marsaglia & Tsang 2000, with Doornik's 2005 fix that takes the layer and
// the uniform from independent bits), 128 layers of equal area: sim/rng.cpp.
constexpr int kLayers = 128;
struct ZigguratTable {
  double x[kLayers + 1];
  double ratio[kLayers];  // x_{i+1}/x_i: |u| below it is inside f without evaluating f
  ZigguratTable();
};
inline const ZigguratTable& ziggurat() {
  static const ZigguratTable t;
  return t;
}
inline std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace rng_detail

inline std::uint64_t Rng::next_u64() {
  using rng_detail::rotl;
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

inline double Rng::uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

inline double Rng::normal() {
  const rng_detail::ZigguratTable& z = rng_detail::ziggurat();
  const std::uint64_t bits = next_u64();
  const int i = static_cast<int>(bits & (rng_detail::kLayers - 1));
  // A signed uniform in (−1, 1) from the top 53 bits, independent of the layer's 7 low bits.
  const double u = 2.0 * (static_cast<double>(bits >> 11) * 0x1.0p-53) - 1.0;
  if (std::abs(u) < z.ratio[i]) return u * z.x[i];
  return normal_slow(i, u);
}

// SplitMix64 finaliser: a good 64-bit mix, used to derive seeds.
std::uint64_t mix64(std::uint64_t x);
// FNV-1a of a name, for stream derivation.
std::uint64_t hash_name(std::string_view name);

}  // namespace raydar
