#include "msdm/memory_budget.hpp"

#include "msdm/input_error.hpp"
#include "msdm/stencil.hpp"

#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

namespace msdm {

namespace {

// The lattice's own arrays per site (lattice.hpp): nine doubles (X, Y, x, y, vx, vy, fx, fy,
// mass), four bytes (phase, fix, body, active), one int32 neighbour per direction, and per
// owned bond slot a class and flag byte and three doubles (rest length, plastic strain, force
// coefficient).
std::size_t lattice_bytes_per_site(Stencil s) {
  const std::size_t ndir = std::size_t(direction_count(s)), nown = std::size_t(owned_count(s));
  return 9 * sizeof(double) + 4 + ndir * sizeof(std::int32_t) + nown * (2 + 3 * sizeof(double));
}

// Beyond the lattice, a run holds the strain fields, the relaxation or integrator's work
// arrays, a checkpoint image and VTK's copy of the lattice while final.vtu is written. Measured
// peak RSS of `msdm run` (moore, 20 steps per pass): 409 MB at 5e5 sites, 1581 MB at 2e6, about
// 790 bytes per site against 216 for the lattice alone; the factor rounds that up.
constexpr double kRunOverLattice = 4.0;
constexpr std::size_t kBaseBytes = 64u << 20; // the program, its libraries, MPI

MemoryEstimate estimate(std::size_t sites, Stencil s) {
  const double bytes =
      double(kBaseBytes) + kRunOverLattice * double(sites) * double(lattice_bytes_per_site(s));
  return {sites, std::size_t(std::min(bytes, 1e19))};
}

std::string gib(std::size_t b) {
  return fmt::format("{:.2f} GiB", double(b) / double(1u << 30));
}

} // namespace

MemoryEstimate estimate_memory(const G65Case& c) {
  const std::size_t specimen = std::size_t(std::max(c.nx, 0)) * std::size_t(std::max(c.ny, 0));
  const std::size_t grain =
      std::size_t(std::max(c.grain_n, 0)) * std::size_t(std::max(c.grain_n, 0));
  return estimate(specimen + grain, c.lattice.stencil); // one grain body serves every pass
}

MemoryEstimate estimate_memory(const PressedSandCase& c) {
  const std::size_t block = std::size_t(std::max(c.nx, 0)) * std::size_t(std::max(c.ny, 0));
  const std::size_t grain =
      std::size_t(std::max(c.grain_n, 0)) * std::size_t(std::max(c.grain_n, 0));
  return estimate(block + grain, c.lattice.stencil);
}

std::size_t available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("MemAvailable:", 0) == 0) {
      std::istringstream f(line.substr(13));
      std::size_t kb = 0;
      f >> kb;
      return kb * 1024;
    }
  return 0;
}

std::size_t parse_memory_size(const std::string& text) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  const std::string unit = text.substr(used);
  const double scale = unit.empty()  ? 1.0
                       : unit == "K" ? 1024.0
                       : unit == "M" ? 1024.0 * 1024
                       : unit == "G" ? 1024.0 * 1024 * 1024
                                     : -1.0;
  if (used == 0 || scale < 0 || !(v > 0.0) || !std::isfinite(v))
    throw InputError({}, "--max-memory", "\"" + text + "\"",
                     "a positive size in bytes, or with K, M or G, e.g. 8G");
  return std::size_t(std::min(v * scale, 1e19));
}

void check_memory(const MemoryEstimate& e, int runs_at_once, std::size_t limit_bytes,
                  const std::string& file) {
  const bool machine = limit_bytes == 0;
  const std::size_t limit = machine ? available_memory_bytes() : limit_bytes;
  if (limit == 0)
    return; // unknown (no /proc): nothing to compare with
  const double need = double(e.bytes) * double(std::max(runs_at_once, 1));
  if (need <= double(limit))
    return;
  throw InputError(
      {file, 0}, "(memory)",
      fmt::format("{} sites{}", e.sites,
                  runs_at_once > 1 ? fmt::format(" x {} runs at once", runs_at_once) : ""),
      fmt::format("needs about {} ({} per run), more than the {} {}; make the lattice smaller{}",
                  gib(std::size_t(std::min(need, 1e19))), gib(e.bytes), gib(limit),
                  machine ? "this machine has available" : "allowed by --max-memory",
                  runs_at_once > 1 ? ", run fewer at once (--jobs)" : ""));
}

} // namespace msdm
