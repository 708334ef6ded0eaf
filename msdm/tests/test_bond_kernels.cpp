// The fast bond kernel against the reference kernel (Ginkgo's habit: each optimised kernel
// tested against a simple one), on damaged, multi-phase, multi-body lattices under every
// bond-law option: same forces and same bond states, to the bit.

#include "msdm/forces.hpp"

#include <gtest/gtest.h>
#include <random>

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

enum class Phases { one, two_metals, metal_and_ceramic };

// A brittle, stiff particle phase: with a metal, unlike bonds whose halves and interface
// (interface_strength_Pa) can each fail first.
Material ceramic() {
  Material m;
  m.name = "ceramic";
  m.E_Pa = 430e9;
  m.eps_f = 0.004;
  m.sigma_y_Pa = m.E_Pa * m.eps_f;
  m.sigma_T_Pa = m.sigma_y_Pa;
  m.eps_T = m.eps_f;
  m.brittle = true;
  m.rho_kg_m3 = 3200;
  return m;
}

struct KernelCase {
  Stencil stencil;
  BondLawOptions law;
  Phases phases;
};

class BondKernels : public ::testing::TestWithParam<KernelCase> {};

TEST_P(BondKernels, FastMatchesReferenceBitForBit) {
  const KernelCase kc = GetParam();
  LatticeSpec spec;
  spec.stencil = kc.stencil;
  spec.l0_m = 1e-5;
  spec.t_m = 1e-5;
  spec.law = kc.law;
  if (kc.phases == Phases::metal_and_ceramic)
    spec.interface_strength_Pa = 150e6;
  BodyLayout a, b, c;
  a.body = {"a", 23, 11, 0, 0.0, 0.0, true};
  a.phase.resize(23 * 11);
  std::mt19937 rng(3);
  for (auto& ph : a.phase)
    ph = kc.phases != Phases::one ? std::uint8_t(rng() % 2) : 0;
  b.body = {"b", 5, 4, 0, 30.0, 0.0, true};
  b.phase.assign(20, 0);
  c.body = {"c", 1, 3, 0, 40.0, 0.0, true}; // a degenerate body: one column
  c.phase.assign(3, 0);
  const Material second =
      kc.phases == Phases::metal_and_ceramic ? ceramic() : metal("m2", 70e9, 200e6);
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
}

BondLawOptions law(Plasticity p, YieldMode y, FractureCriterion f) {
  return {p, y, f};
}

INSTANTIATE_TEST_SUITE_P(
    AllOptions, BondKernels,
    ::testing::Values(KernelCase{Stencil::moore, {}, Phases::one},
                      KernelCase{Stencil::moore, {}, Phases::two_metals},
                      KernelCase{Stencil::moore, {}, Phases::metal_and_ceramic},
                      KernelCase{Stencil::von_neumann, {}, Phases::one},
                      KernelCase{Stencil::von_neumann, {}, Phases::metal_and_ceramic},
                      KernelCase{Stencil::moore,
                                 law(Plasticity::return_mapping, YieldMode::symmetric,
                                     FractureCriterion::total_strain),
                                 Phases::metal_and_ceramic},
                      KernelCase{Stencil::moore,
                                 law(Plasticity::thesis, YieldMode::tension_only,
                                     FractureCriterion::total_strain),
                                 Phases::one},
                      KernelCase{Stencil::moore,
                                 law(Plasticity::thesis, YieldMode::tension_only,
                                     FractureCriterion::total_strain),
                                 Phases::metal_and_ceramic},
                      KernelCase{Stencil::von_neumann,
                                 law(Plasticity::return_mapping, YieldMode::tension_only,
                                     FractureCriterion::plastic_strain),
                                 Phases::two_metals}));

} // namespace
} // namespace msdm
