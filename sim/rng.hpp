#pragma once
// One seeded generator type for the whole project. Every component draws from its own stream,
// derived from (scenario seed, component name), so adding draws in one component never shifts
// another's numbers. The generator (xoshiro256**) and the distributions are ours, so the numbers
// do not depend on the standard library's distribution implementations.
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

  std::uint64_t next_u64();
  double uniform();                              // [0, 1)
  double uniform(double lo, double hi);          // [lo, hi)
  std::uint64_t uniform_index(std::uint64_t n);  // [0, n), unbiased
  double normal();                               // N(0, 1), ziggurat
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  bool bernoulli(double p) { return uniform() < p; }
  std::uint64_t poisson(double mean);

 private:
  std::uint64_t s_[4];
  std::uint64_t origin_;  // the seed this stream was made from, for child()
};

// SplitMix64 finaliser: a good 64-bit mix, used to derive seeds.
std::uint64_t mix64(std::uint64_t x);
// FNV-1a of a name, for stream derivation.
std::uint64_t hash_name(std::string_view name);

}  // namespace raydar
