// Engine throughput: site-steps per second of undamped symplectic Euler on moore lattices with
// the full bond law (return mapping, fracture checks), clamped edges, a small smooth initial
// displacement so bonds do work. Counters: site_steps_per_s (per run, all threads) and
// bytes_per_site. Run with --benchmark_repetitions=5 and quote medians; compare against the
// LAMMPS peer with bench/run_engine_bench.sh, which runs both side by side.

#include "msdm/integrator.hpp"
#include "msdm/microstructure.hpp"
#include "msdm/parallel.hpp"
#include "support/test_materials.hpp"

#include <benchmark/benchmark.h>
#include <cmath>
#include <vector>

namespace {

using namespace msdm;

// The specimens the wear suite runs: one phase with uniform or node-based free surfaces, and
// the chapter-4 composite (20 % of 2 x 2-site ceramic particles at random in the metal, with
// unlike-site bonds between them).
enum class Plate { plain, node_based, composite };

Lattice make_lattice(int nx, int ny, Plate kind = Plate::plain) {
  const Material m = msdm::testing::hr_steel();
  LatticeSpec spec;
  spec.stencil = Stencil::moore;
  spec.l0_m = 1e-5;
  spec.t_m = 1e-5;
  if (kind == Plate::node_based)
    spec.surface = SurfaceRule::node_based;
  BodyLayout layout;
  layout.body = {"plate", nx, ny, 0, 0.0, 0.0, false};
  layout.phase.assign(std::size_t(nx) * ny, 0);
  if (kind == Plate::composite) {
    spec.interface_strength_Pa = 150e6;
    layout.phase = place_particles(nx, ny, 2, 0.2, 1).is_particle;
  }
  Lattice lat = kind == Plate::composite
                    ? build_lattice(spec, {m, msdm::testing::ceramic()}, {layout})
                    : build_lattice(spec, {m}, {layout});
  const Body& b = lat.bodies[0];
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t s = b.site(i, j);
      if (i == 0 || j == 0 || i == nx - 1 || j == ny - 1)
        lat.fix[s] = kFixXY;
      else
        lat.y[s] +=
            1e-3 * spec.l0_m * std::sin(M_PI * i / (nx - 1)) * std::sin(M_PI * j / (ny - 1));
    }
  return lat;
}

// Steps 'lat' at half its stable step for the benchmark's iterations; the rate in site-steps.
void time_steps(benchmark::State& state, Lattice& lat, ForceField& ff) {
  ff.evaluate(lat, {});
  SymplecticEuler integ(0.5 * estimate_stable_step(lat, false).dt_critical_s);
  for (auto _ : state)
    integ.step(lat, ff, {});
  state.counters["site_steps_per_s"] = benchmark::Counter(
      double(lat.size()) * double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_MooreStep(benchmark::State& state) {
  const int nx = int(state.range(0)), ny = int(state.range(1));
  set_threads(int(state.range(2)));
  Lattice lat = make_lattice(nx, ny);
  ForceField ff(lat);
  time_steps(state, lat, ff);
  state.counters["bytes_per_site"] = bytes_per_site(lat);
}

BENCHMARK(BM_MooreStep)
    ->ArgNames({"nx", "ny", "threads"})
    ->Args({200, 50, 1})
    ->Args({200, 50, 2})
    ->Args({2000, 500, 1})
    ->Args({2000, 500, 2})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

// The same step on one thread with the integrator's update and the bond passes fused into one
// sweep (1) or apart, three sweeps over the lattice (0), whatever the lattice's size: their
// ratio is what the fusion buys at each size, measured in one run (issue 18).
void BM_MooreStepFusion(benchmark::State& state) {
  const int nx = int(state.range(0)), ny = int(state.range(1));
  set_threads(1);
  Lattice lat = make_lattice(nx, ny);
  ForceField ff(lat);
  ff.set_fusion(state.range(2) ? ForceField::Fusion::always : ForceField::Fusion::never);
  time_steps(state, lat, ff);
  // What the fused sweep must move per site-step at the least, once its lattice is larger than
  // the cache: each site's position, velocity and force read and written back, its mass and fix
  // flag read; per owned bond the rest length and plastic slip read and written back, the force
  // coefficient written (its line read first: write-allocate), the flag byte read and written,
  // the class byte read. Divided into one core's bandwidth (BM_OneCoreBandwidth) it bounds the
  // rate a memory-bound sweep can reach (bench/run_engine_bench.sh prints the ratio).
  const double per_site = 6 * 2 * 8.0 + 8.0 + 1.0;
  const double per_bond = 2 * 8.0 + 2 * 8.0 + 2 * 8.0 + 2.0 + 1.0;
  state.counters["streamed_bytes_per_site_step"] = per_site + double(lat.nown()) * per_bond;
}
BENCHMARK(BM_MooreStepFusion)
    ->ArgNames({"nx", "ny", "fused"})
    ->Args({200, 50, 0})
    ->Args({200, 50, 1})
    ->Args({2000, 500, 0})
    ->Args({2000, 500, 1})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

// The same step on the wear suite's specimens at 200 x 50, one thread: plain (as above),
// node-based free surfaces (edge bond classes), the composite. Their ratios to the plain
// plate are the unlike-site and mixed-class kernels' cost (issue 18: composite as fast as plain).
void BM_SpecimenStep(benchmark::State& state) {
  set_threads(1);
  Lattice lat = make_lattice(200, 50, Plate(state.range(0)));
  ForceField ff(lat);
  time_steps(state, lat, ff);
}
BENCHMARK(BM_SpecimenStep)
    ->ArgNames({"plate"}) // 0 plain, 1 node_based, 2 composite
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

// What one core can move to and from memory, for the memory-bound goal at 10^6 sites (issue 18):
// the ceiling of a sweep is this rate over the bytes it moves per site-step. Arrays of 2^25
// doubles (256 MiB each, far beyond the last-level cache). Kernel 0 is STREAM's triad
// (a = b + s c), kernel 1 an in-place update (a += s b), the pattern of the lattice's state
// (positions, velocities, bond states are read and written back). bytes_per_s counts what the
// core really moves: a written line is read first (write-allocate), so triad moves 32 B per
// element and the update 24.
void BM_OneCoreBandwidth(benchmark::State& state) {
  set_threads(1);
  const std::size_t n = std::size_t(1) << 25;
  std::vector<double> a(n, 1.0), b(n, 2.0), c(n, 3.0);
  double* __restrict pa = a.data();
  const double* __restrict pb = b.data();
  const double* __restrict pc = c.data();
  const double s = 1.0000001;
  const bool triad = state.range(0) == 0;
  for (auto _ : state) {
    if (triad)
      for (std::size_t i = 0; i < n; ++i)
        pa[i] = pb[i] + s * pc[i];
    else
      for (std::size_t i = 0; i < n; ++i)
        pa[i] += s * pb[i];
    benchmark::DoNotOptimize(pa);
    benchmark::ClobberMemory();
  }
  const double bytes_per_element = triad ? 32.0 : 24.0;
  state.counters["bytes_per_s"] = benchmark::Counter(
      bytes_per_element * double(n) * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_OneCoreBandwidth)
    ->ArgNames({"kernel"}) // 0 triad, 1 in-place update
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Memory target: a 10^7-site lattice in at most 4 GiB (256 bytes per site). Built once and
// reported, not timed.
void BM_TenMillionSitesMemory(benchmark::State& state) {
  for (auto _ : state) {
    Lattice lat = make_lattice(4000, 2500);
    state.counters["bytes_per_site"] = bytes_per_site(lat);
    state.counters["GiB"] = bytes_per_site(lat) * double(lat.size()) / (1024.0 * 1024 * 1024);
    benchmark::DoNotOptimize(lat.x.data());
  }
}
BENCHMARK(BM_TenMillionSitesMemory)->Iterations(1)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
