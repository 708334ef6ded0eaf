// The fast bond kernel against the reference kernel (Ginkgo's habit: each optimised kernel
// tested against a simple one), on damaged, multi-phase, multi-body lattices under every
// bond-law option: same forces and same bond states, to the bit.

#include "msdm/forces.hpp"
#include "msdm/integrator.hpp"
#include "msdm/parallel.hpp"
#include "msdm/wear.hpp"
#include "support/test_materials.hpp"

#include <algorithm>
#include <gtest/gtest.h>
#include <omp.h>
#include <random>
#include <set>
#include <string>

namespace msdm {
namespace {

Material metal(const char* name, double E, double sy) {
  Material m;
  m.name = name;
  m.E_Pa = E;
  m.sigma_y_Pa = sy;
  m.sigma_T_Pa = 1.5 * sy;
  m.eps_f = 0.02;
  m.eps_T = 0.02;
  m.rho_kg_m3 = 5000;
  return m;
}

// particles: ceramic blocks in a metal, so the fast kernel meets long runs of one class (the
// matrix, a particle's inside, a wide particle's unlike edge bonds) and short mixed stretches.
enum class Phases { one, two_metals, metal_and_ceramic, particles };

// The fast kernel takes a bond's parameters as loop constants (one class per body and slot) or
// gathers them per bond (two phases, or node-based edge bonds: several classes per slot).
struct KernelCase {
  Stencil stencil;
  BondLawOptions law;
  Phases phases;
  SurfaceRule surface = SurfaceRule::uniform;
  // Columns of the first body (0: the default); a wide body spans several of the kernel's
  // chunks, so class runs are cut at chunk boundaries too.
  int nx = 0;
  int threads = 1;
};

bool has_ceramic(const KernelCase& kc) {
  return kc.phases == Phases::metal_and_ceramic || kc.phases == Phases::particles;
}

LatticeSpec spec_of(const KernelCase& kc) {
  LatticeSpec spec;
  spec.stencil = kc.stencil;
  spec.l0_m = 1e-5;
  spec.t_m = 1e-5;
  spec.law = kc.law;
  spec.surface = kc.surface;
  if (has_ceramic(kc))
    spec.interface_strength_Pa = 150e6;
  return spec;
}

// The first of sites [0, count) whose position, velocity or force differs in the last bit
// between a and b, as a message; empty when all agree.
std::string first_site_difference(const Lattice& a, const Lattice& b, std::size_t count) {
  for (std::size_t s = 0; s < count; ++s)
    if (a.x[s] != b.x[s] || a.y[s] != b.y[s] || a.vx[s] != b.vx[s] || a.vy[s] != b.vy[s] ||
        a.fx[s] != b.fx[s] || a.fy[s] != b.fy[s])
      return "site " + std::to_string(s);
  return "";
}

class BondKernels : public ::testing::TestWithParam<KernelCase> {};

TEST_P(BondKernels, FastMatchesReferenceBitForBit) {
  const KernelCase kc = GetParam();
  const LatticeSpec spec = spec_of(kc);
  const bool ceramic_phase = has_ceramic(kc);
  BodyLayout a, b, c;
  const int anx = kc.nx > 0 ? kc.nx : kc.phases == Phases::particles ? 70 : 23, any = 11;
  set_threads(kc.threads);
  a.body = {"a", anx, any, 0, 0.0, 0.0, true};
  a.phase.resize(std::size_t(anx * any));
  std::mt19937 rng(3);
  for (int j = 0; j < any; ++j)
    for (int i = 0; i < anx; ++i) {
      std::uint8_t& ph = a.phase[std::size_t(j * anx + i)];
      if (kc.phases == Phases::particles) // a wide block and a small one
        ph = (i >= 10 && i < 55 && j >= 4 && j < 8) || (i >= 60 && i < 63 && j >= 1 && j < 4);
      else
        ph = kc.phases != Phases::one ? std::uint8_t(rng() % 2) : 0;
    }
  b.body = {"b", 5, 4, 0, 80.0, 0.0, true};
  b.phase.assign(20, 0);
  c.body = {"c", 1, 3, 0, 90.0, 0.0, true}; // a degenerate body: one column
  c.phase.assign(3, 0);
  const Material second = ceramic_phase ? testing::ceramic() : metal("m2", 70e9, 200e6);
  Lattice lat = build_lattice(spec, {metal("m1", 200e9, 400e6), second}, {a, b, c});
  // Large random motion: bonds load, yield, unload and break over several evaluations.
  std::uniform_real_distribution<double> u(-0.012 * spec.l0_m, 0.012 * spec.l0_m);
  Lattice ref = lat;
  ForceField fast(lat, BondKernel::fast);
  ForceField slow(ref, BondKernel::reference);
  std::size_t broken_total = 0, yielded = 0;
  for (int round = 0; round < 6; ++round) {
    for (std::size_t s = 0; s < lat.size(); ++s) {
      const double dx = u(rng), dy = u(rng);
      lat.x[s] += dx;
      lat.y[s] += dy;
      ref.x[s] += dx;
      ref.y[s] += dy;
    }
    const ForceStats sf = fast.evaluate(lat, {});
    const ForceStats sr = slow.evaluate(ref, {});
    EXPECT_EQ(sf.newly_broken, sr.newly_broken);
    broken_total += sf.newly_broken;
    for (std::size_t s = 0; s < lat.size(); ++s) {
      ASSERT_EQ(lat.fx[s], ref.fx[s]) << "round " << round << " site " << s;
      ASSERT_EQ(lat.fy[s], ref.fy[s]) << "round " << round << " site " << s;
    }
    for (std::size_t k = 0; k < lat.rest_m.size(); ++k) {
      ASSERT_EQ(lat.rest_m[k], ref.rest_m[k]) << k;
      ASSERT_EQ(lat.alpha_m[k], ref.alpha_m[k]) << k;
      ASSERT_EQ(lat.bond_flags[k], ref.bond_flags[k]) << k;
      ASSERT_EQ(lat.coef[k], ref.coef[k]) << k;
    }
  }
  for (double al : lat.alpha_m)
    yielded += al > 0.0;
  EXPECT_GT(broken_total, 0u); // the comparison covered fracture
  EXPECT_GT(yielded, 0u);      // and plasticity
  set_threads(1);
}

// The integrator's update fused with the fast kernel (move_and_update_bonds) gives the bits of
// the separate passes: the same lattices and laws, 150 steps of a ringing, yielding, breaking,
// partly fixed and partly damped specimen, every position, velocity, force and bond state
// compared. On one thread the sweep is serial; on two and three the block's 29 rows are shared
// in bands (three bands of 9-10 rows are uneven, and a third thread on two cores runs late).
TEST_P(BondKernels, FusedStepMatchesSeparatePassesBitForBit) {
  const KernelCase kc = GetParam();
  const LatticeSpec spec = spec_of(kc);
  const bool ceramic_phase = has_ceramic(kc);
  const int anx = kc.nx > 0 ? kc.nx : 37, any = 29; // several strips of rows
  BodyLayout a, b;
  a.body = {"a", anx, any, 0, 0.0, 0.0, true};
  a.phase.resize(std::size_t(anx * any));
  std::mt19937 rng(5);
  for (std::uint8_t& ph : a.phase)
    ph = kc.phases != Phases::one ? std::uint8_t(rng() % 4 == 0) : 0;
  b.body = {"b", 3, 3, 0, 1000.0, 0.0, true}; // a grain, far away
  b.phase.assign(9, 0);
  const Material second = ceramic_phase ? testing::ceramic() : metal("m2", 70e9, 200e6);
  Lattice start = build_lattice(spec, {metal("m1", 200e9, 400e6), second}, {a, b});
  std::uniform_real_distribution<double> u(-0.012 * spec.l0_m, 0.012 * spec.l0_m);
  std::uniform_real_distribution<double> v(-2.0, 2.0);
  start.damping_1_s.assign(start.size(), 0.0);
  for (std::size_t s = 0; s < start.size(); ++s) {
    start.x[s] += u(rng);
    start.y[s] += u(rng);
    start.vx[s] = v(rng);
    start.vy[s] = v(rng);
    if (s < std::size_t(anx))
      start.fix[s] = kFixXY; // the bottom row
    if (s % std::size_t(anx) < 3)
      start.damping_1_s[s] = 1e7; // a damped strip along the left side
  }
  const double dt = 0.5 * estimate_stable_step(start, true).dt_critical_s;
  auto run = [&](bool fused, int threads, std::size_t& broken) {
    set_threads(threads);
    Lattice lat = start;
    ForceField ff(lat);
    ff.set_fusion(fused ? ForceField::Fusion::always : ForceField::Fusion::never);
    EXPECT_EQ(ff.fuses_moves(lat), fused);
    SymplecticEuler step(dt);
    broken = ff.evaluate(lat, {}).newly_broken;
    for (int k = 0; k < 150; ++k)
      broken += step.step(lat, ff, {}).newly_broken;
    set_threads(1);
    return lat;
  };
  std::size_t broken_apart = 0;
  const Lattice g = run(false, 1, broken_apart);
  EXPECT_GT(broken_apart, 0u);
  // The last case asks for three bands with no team to share them (regions made inactive):
  // one thread sweeps all three in turn.
  for (int threads : {1, 2, 3, -3}) {
    SCOPED_TRACE(::testing::Message() << threads << " threads");
    const int max_levels = omp_get_max_active_levels();
    if (threads < 0)
      omp_set_max_active_levels(0);
    std::size_t broken_fused = 0;
    const Lattice f = run(true, std::abs(threads), broken_fused);
    omp_set_max_active_levels(max_levels);
    EXPECT_EQ(broken_fused, broken_apart);
    ASSERT_EQ(first_site_difference(f, g, f.size()), "");
    for (std::size_t k = 0; k < f.rest_m.size(); ++k) {
      ASSERT_EQ(f.rest_m[k], g.rest_m[k]) << k;
      ASSERT_EQ(f.alpha_m[k], g.alpha_m[k]) << k;
      ASSERT_EQ(f.bond_flags[k], g.bond_flags[k]) << k;
    }
  }
}

// Bodies with no active site (a grain waiting for its pass, one that has left) take no part in
// the force evaluation (issue 18): the other bodies move exactly as in a lattice without them,
// for both kernels and the fused sweep; the idle sites get zero force and keep their bond
// states; a waiting body activated later is updated from then on, the kernels still agreeing.
TEST(IdleBodies, TakeNoPartAndChangeNothingElse) {
  set_threads(1);
  LatticeSpec spec;
  spec.l0_m = 1e-5;
  spec.t_m = 1e-5;
  const int nx = 23, ny = 11;
  BodyLayout block, grain, waiting, spent;
  block.body = {"block", nx, ny, 0, 0.0, 0.0, true};
  block.phase.assign(std::size_t(nx * ny), 0);
  grain.body = {"grain", 3, 3, 0, 100.0, 0.0, true};
  grain.phase.assign(9, 0);
  waiting = grain;
  waiting.body.name = "waiting";
  waiting.body.i0 = 200.0;
  spent = grain;
  spent.body.name = "spent";
  spent.body.i0 = 300.0;
  const std::vector<Material> phases = {metal("m1", 200e9, 400e6)};
  const Lattice alone = build_lattice(spec, phases, {block, grain});
  Lattice with_idle = build_lattice(spec, phases, {block, grain, waiting, spent});
  ASSERT_EQ(with_idle.bodies[2].first_site, alone.size()); // the idle bodies come after
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.01 * spec.l0_m, 0.01 * spec.l0_m);
  std::uniform_real_distribution<double> v(-2.0, 2.0);
  for (std::size_t s = 0; s < with_idle.size(); ++s) {
    with_idle.x[s] += u(rng); // the idle grains' bonds are strained too: an update would load them
    with_idle.y[s] += u(rng);
    if (s < alone.size()) {
      with_idle.vx[s] = v(rng);
      with_idle.vy[s] = v(rng);
    }
  }
  for (std::size_t s = 0; s < std::size_t(nx); ++s)
    with_idle.fix[s] = kFixXY;
  const Body& w = with_idle.bodies[2];
  for (std::size_t s = w.first_site; s < w.first_site + w.size(); ++s) {
    with_idle.active[s] = 0; // as a grain waits for its pass (abrasion.cpp)
    with_idle.fix[s] = kFixXY;
  }
  const Body& sp = with_idle.bodies[3];
  std::vector<std::size_t> gone;
  for (std::size_t s = sp.first_site; s < sp.first_site + sp.size(); ++s)
    gone.push_back(s);
  remove_sites(with_idle, gone);
  Lattice start_alone = alone;
  for (std::size_t s = 0; s < alone.size(); ++s) {
    start_alone.x[s] = with_idle.x[s];
    start_alone.y[s] = with_idle.y[s];
    start_alone.vx[s] = with_idle.vx[s];
    start_alone.vy[s] = with_idle.vy[s];
    start_alone.fix[s] = with_idle.fix[s];
  }
  const double dt = 0.5 * estimate_stable_step(start_alone, true).dt_critical_s;
  auto run = [&](Lattice lat, BondKernel kernel, ForceField::Fusion fusion, int steps) {
    ForceField ff(lat, kernel);
    ff.set_fusion(fusion);
    SymplecticEuler step(dt);
    ff.evaluate(lat, {});
    for (int k = 0; k < steps; ++k)
      step.step(lat, ff, {});
    return lat;
  };
  const Lattice ref_alone = run(start_alone, BondKernel::reference, ForceField::Fusion::never, 100);
  struct Path {
    BondKernel kernel;
    ForceField::Fusion fusion;
  };
  for (const Path path : {Path{BondKernel::fast, ForceField::Fusion::never},
                          Path{BondKernel::fast, ForceField::Fusion::always},
                          Path{BondKernel::reference, ForceField::Fusion::never}}) {
    const Lattice got = run(with_idle, path.kernel, path.fusion, 100);
    ASSERT_EQ(first_site_difference(got, ref_alone, alone.size()), "");
    for (std::size_t s = alone.size(); s < got.size(); ++s) {
      EXPECT_EQ(got.fx[s], 0.0) << "idle site " << s;
      EXPECT_EQ(got.fy[s], 0.0) << "idle site " << s;
      EXPECT_EQ(got.x[s], with_idle.x[s]) << "idle site " << s;
    }
    for (std::size_t k = 0; k < got.rest_m.size(); ++k) {
      const std::size_t owner = k % got.size();
      if (owner < alone.size())
        continue;
      EXPECT_EQ(got.rest_m[k], with_idle.rest_m[k]) << k;
      EXPECT_EQ(got.bond_flags[k], with_idle.bond_flags[k]) << k;
    }
  }
  // The waiting grain activated after 100 steps: from then on its strained bonds push its sites,
  // the fast kernel (apart and fused) and the reference kernel alike.
  auto activate = [&](Lattice lat) {
    for (std::size_t s = w.first_site; s < w.first_site + w.size(); ++s) {
      lat.active[s] = 1;
      lat.fix[s] = 0;
    }
    return lat;
  };
  const Lattice fast =
      run(activate(run(with_idle, BondKernel::fast, ForceField::Fusion::never, 100)),
          BondKernel::fast, ForceField::Fusion::never, 20);
  const Lattice fused =
      run(activate(run(with_idle, BondKernel::fast, ForceField::Fusion::always, 100)),
          BondKernel::fast, ForceField::Fusion::always, 20);
  const Lattice ref =
      run(activate(run(with_idle, BondKernel::reference, ForceField::Fusion::never, 100)),
          BondKernel::reference, ForceField::Fusion::never, 20);
  double moved = 0.0;
  for (std::size_t s = 0; s < ref.size(); ++s) {
    ASSERT_EQ(fast.x[s], ref.x[s]) << "site " << s;
    ASSERT_EQ(fast.fx[s], ref.fx[s]) << "site " << s;
    ASSERT_EQ(fused.x[s], ref.x[s]) << "site " << s;
    ASSERT_EQ(fused.fy[s], ref.fy[s]) << "site " << s;
    if (s >= w.first_site && s < w.first_site + w.size())
      moved = std::max(moved, std::abs(ref.x[s] - with_idle.x[s]));
  }
  EXPECT_GT(moved, 0.0);
}

// By default the fused sweep runs for lattices of at least kFuseMinSites sites and not below,
// on one thread or on two (a large body's sweep is then shared in bands of rows).
TEST(FusedStep, AutomaticFusesLargeLatticesOnAnyThreadCount) {
  LatticeSpec spec;
  spec.l0_m = 1e-5;
  spec.t_m = 1e-5;
  auto plate = [&](int nx, int ny) {
    BodyLayout a;
    a.body = {"a", nx, ny, 0, 0.0, 0.0, true};
    a.phase.assign(std::size_t(nx * ny), 0);
    return build_lattice(spec, {metal("m1", 200e9, 400e6)}, {a});
  };
  const Lattice small = plate(200, 50);
  const Lattice large = plate(512, 256);
  ASSERT_LT(small.size(), kFuseMinSites);
  ASSERT_GE(large.size(), kFuseMinSites);
  set_threads(1);
  EXPECT_FALSE(ForceField(small).fuses_moves(small));
  EXPECT_TRUE(ForceField(large).fuses_moves(large));
  ForceField reference(large, BondKernel::reference);
  EXPECT_FALSE(reference.fuses_moves(large));
  set_threads(2);
  EXPECT_TRUE(ForceField(large).fuses_moves(large));
  EXPECT_FALSE(ForceField(small).fuses_moves(small));
  set_threads(1);
}

// The class runs of every (body, slot) cover the slot's sites in order without gaps, and a
// run with a class holds only bonds of that class (or absent ones) and is not shorter than
// kMinUniformRun.
TEST(BondClassRuns, CoverEachSlotAndHoldOneClass) {
  for (const SurfaceRule surface : {SurfaceRule::uniform, SurfaceRule::node_based}) {
    LatticeSpec spec;
    spec.stencil = Stencil::moore;
    spec.l0_m = 1e-5;
    spec.t_m = 1e-5;
    spec.surface = surface;
    spec.interface_strength_Pa = 150e6;
    BodyLayout a;
    const int nx = 60, ny = 9;
    a.body = {"a", nx, ny, 0, 0.0, 0.0, true};
    a.phase.assign(std::size_t(nx * ny), 0);
    for (int i = 20; i < 23; ++i) // a short particle inside a long matrix row
      a.phase[std::size_t(4 * nx + i)] = 1;
    const Lattice lat = build_lattice(spec, {metal("m1", 200e9, 400e6), testing::ceramic()}, {a});
    const BondClassTable table(lat);
    ASSERT_EQ(table.runs.size(), 4u);
    std::size_t uniform_sites = 0, mixed_sites = 0;
    for (int slot = 0; slot < 4; ++slot) {
      const std::vector<ClassRun>& runs = table.runs[std::size_t(slot)];
      ASSERT_FALSE(runs.empty()) << "slot " << slot;
      for (std::size_t r = 0; r < runs.size(); ++r) {
        if (r > 0) {
          EXPECT_EQ(runs[r].begin, runs[r - 1].end) << "slot " << slot << " run " << r;
        }
        EXPECT_LT(runs[r].begin, runs[r].end);
        if (runs[r].cls < 0) {
          mixed_sites += runs[r].end - runs[r].begin;
          continue;
        }
        EXPECT_GE(runs[r].end - runs[r].begin, kMinUniformRun);
        uniform_sites += runs[r].end - runs[r].begin;
        for (std::size_t p = runs[r].begin; p < runs[r].end; ++p) {
          const std::size_t k = lat.bond(p, slot);
          if (lat.bond_flags[k] & kBondPresent) {
            EXPECT_EQ(int(lat.bond_class[k]), runs[r].cls) << "slot " << slot << " site " << p;
          }
        }
      }
    }
    // Most of the plate is matrix with one class per slot, so most bonds are in uniform runs.
    EXPECT_GT(uniform_sites, 4 * mixed_sites) << to_string(surface);
  }
}

// A mixed run lists the classes of its present bonds when they are at most kMaxLocalClasses
// (the kernel then picks parameters by selects), and none when there are more (gathered). A
// random two-phase plate with node-based edges has runs of both kinds, so the bit-for-bit test
// above covers both paths.
TEST(BondClassRuns, MixedRunsListTheirFewClasses) {
  LatticeSpec spec;
  spec.stencil = Stencil::moore;
  spec.l0_m = 1e-5;
  spec.t_m = 1e-5;
  spec.surface = SurfaceRule::node_based;
  spec.interface_strength_Pa = 150e6;
  BodyLayout a;
  const int nx = 23, ny = 11;
  a.body = {"a", nx, ny, 0, 0.0, 0.0, true};
  std::mt19937 rng(3);
  for (int k = 0; k < nx * ny; ++k)
    a.phase.push_back(std::uint8_t(rng() % 2));
  const Lattice lat = build_lattice(spec, {metal("m1", 200e9, 400e6), testing::ceramic()}, {a});
  const BondClassTable table(lat);
  std::size_t listed = 0, gathered = 0;
  for (int slot = 0; slot < 4; ++slot)
    for (const ClassRun& run : table.runs[std::size_t(slot)]) {
      if (run.cls >= 0)
        continue;
      (run.nlocal > 0 ? listed : gathered) += 1;
      std::set<int> classes;
      for (std::size_t p = run.begin; p < run.end; ++p)
        if (lat.bond_flags[lat.bond(p, slot)] & kBondPresent)
          classes.insert(lat.bond_class[lat.bond(p, slot)]);
      if (run.nlocal == 0) {
        EXPECT_GT(classes.size(), std::size_t(kMaxLocalClasses)) << "slot " << slot;
        continue;
      }
      EXPECT_EQ(classes.size(), std::size_t(run.nlocal)) << "slot " << slot;
      for (int c : classes)
        EXPECT_NE(std::find(run.local, run.local + run.nlocal, c), run.local + run.nlocal)
            << "slot " << slot << " class " << c;
    }
  EXPECT_GT(listed, 0u);
  EXPECT_GT(gathered, 0u);
}

BondLawOptions law(Plasticity p, YieldMode y, FractureCriterion f) {
  return {p, y, f};
}

INSTANTIATE_TEST_SUITE_P(
    AllOptions, BondKernels,
    ::testing::Values(
        KernelCase{Stencil::moore, {}, Phases::one},
        KernelCase{Stencil::moore, {}, Phases::two_metals},
        KernelCase{Stencil::moore, {}, Phases::metal_and_ceramic},
        KernelCase{Stencil::moore, {}, Phases::particles},
        KernelCase{
            Stencil::moore,
            law(Plasticity::thesis, YieldMode::tension_only, FractureCriterion::total_strain),
            Phases::particles},
        KernelCase{Stencil::moore, {}, Phases::one, SurfaceRule::node_based},
        KernelCase{Stencil::moore, {}, Phases::metal_and_ceramic, SurfaceRule::node_based},
        KernelCase{Stencil::von_neumann, {}, Phases::one},
        KernelCase{Stencil::von_neumann, {}, Phases::metal_and_ceramic},
        KernelCase{
            Stencil::moore,
            law(Plasticity::return_mapping, YieldMode::symmetric, FractureCriterion::total_strain),
            Phases::metal_and_ceramic},
        KernelCase{
            Stencil::moore,
            law(Plasticity::thesis, YieldMode::tension_only, FractureCriterion::total_strain),
            Phases::one},
        KernelCase{
            Stencil::moore,
            law(Plasticity::thesis, YieldMode::tension_only, FractureCriterion::total_strain),
            Phases::metal_and_ceramic},
        KernelCase{Stencil::von_neumann,
                   law(Plasticity::return_mapping, YieldMode::tension_only,
                       FractureCriterion::plastic_strain),
                   Phases::two_metals},
        KernelCase{Stencil::moore, {}, Phases::particles, SurfaceRule::uniform, 230},
        KernelCase{Stencil::moore, {}, Phases::particles, SurfaceRule::node_based, 230, 2},
        KernelCase{Stencil::moore, {}, Phases::one, SurfaceRule::node_based, 230, 2}));

} // namespace
} // namespace msdm
