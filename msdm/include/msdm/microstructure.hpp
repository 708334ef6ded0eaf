#pragma once
// Composite microstructures (model.md section 4): square reinforcement particles of a given
// edge placed at random, without overlap, in a matrix to a target area fraction, from a seed.
// The fixed boundary (left, right, bottom edges) stays matrix.

#include <cstdint>
#include <string>
#include <vector>

namespace msdm {

struct ParticleLayout {
  std::vector<std::uint8_t> is_particle; // nx * ny, row-major from (0, 0)
  int particles = 0;
  double achieved_fraction = 0.0; // particle sites / all sites
};

// Places round(fraction * nx * ny / size^2) particles by random sequential addition; throws
// std::invalid_argument naming what was reached when the fraction cannot be placed.
ParticleLayout place_particles(int nx, int ny, int size_sites, double fraction, std::uint64_t seed);

} // namespace msdm
