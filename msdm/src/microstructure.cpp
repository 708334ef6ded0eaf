#include "msdm/microstructure.hpp"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace msdm {

namespace {
// splitmix64 as a stream: the layout depends on the seed only.
struct SplitMix {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t x = (s += 0x9e3779b97f4a7c15ULL);
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  }
  int below(int n) { return int(next() % std::uint64_t(n)); }
};
} // namespace

ParticleLayout place_particles(int nx, int ny, int size, double fraction, std::uint64_t seed) {
  ParticleLayout out;
  out.is_particle.assign(std::size_t(nx) * ny, 0);
  if (fraction <= 0.0)
    return out;
  const int target = int(std::lround(fraction * nx * ny / double(size * size)));
  // Particles sit inside the free sites: columns 1..nx-2, rows 1..ny-1.
  const int span_i = nx - 2 - size + 1, span_j = ny - 1 - size + 1;
  if (span_i < 1 || span_j < 1)
    throw std::invalid_argument(
        fmt::format("a particle of {} sites does not fit in a {} x {} specimen", size, nx, ny));
  SplitMix rng{seed};
  const long max_attempts = 2000L * target + 10000;
  for (long a = 0; a < max_attempts && out.particles < target; ++a) {
    const int i0 = 1 + rng.below(span_i), j0 = 1 + rng.below(span_j);
    bool free = true;
    for (int j = j0; j < j0 + size && free; ++j)
      for (int i = i0; i < i0 + size && free; ++i)
        free = !out.is_particle[std::size_t(j) * nx + i];
    if (!free)
      continue;
    for (int j = j0; j < j0 + size; ++j)
      for (int i = i0; i < i0 + size; ++i)
        out.is_particle[std::size_t(j) * nx + i] = 1;
    ++out.particles;
  }
  out.achieved_fraction = double(out.particles) * size * size / double(nx * ny);
  if (out.particles < target)
    throw std::invalid_argument(fmt::format(
        "placed only {} of {} particles ({:.1f} % of the {:.1f} % asked) after {} attempts",
        out.particles, target, 100 * out.achieved_fraction, 100 * fraction, max_attempts));
  return out;
}

} // namespace msdm
