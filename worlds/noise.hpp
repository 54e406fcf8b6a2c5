#pragma once
// Seeded lattice value noise and its fractal sum (fBm). Pure functions of (seed, position): the
// same inputs give bit-identical values on every run, so worlds are reproducible.
#include <cstdint>

namespace raydar {

// Smooth value noise in [-1, 1] with unit lattice spacing (C¹ quintic interpolation).
double value_noise2(std::uint64_t seed, double x, double y);
double value_noise3(std::uint64_t seed, double x, double y, double z);

struct FbmParams {
  double wavelength_m = 4.0;  // of the first octave
  int octaves = 3;
  double gain = 0.5;          // amplitude ratio between octaves
  double lacunarity = 2.0;    // frequency ratio between octaves
};

// Fractal sum normalised so that the result lies in [-1, 1].
double fbm2(std::uint64_t seed, double x, double y, const FbmParams& p);
double fbm3(std::uint64_t seed, double x, double y, double z, const FbmParams& p);

}  // namespace raydar
