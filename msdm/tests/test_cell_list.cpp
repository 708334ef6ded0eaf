// Contact through the cell list against an all-pairs reference, on two bodies with random
// perturbations (Ginkgo's habit: every optimised kernel checked against a simple one).

#include "msdm/forces.hpp"
#include "msdm/integrator.hpp"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <random>

namespace msdm {
namespace {

Material stiff(const char* name, double E) {
  Material m;
  m.name = name;
  m.E_Pa = E;
  m.eps_f = 0.5;
  m.brittle = true;
  m.rho_kg_m3 = 1000;
  return m;
}

TEST(Contact, CellListMatchesAllPairs) {
  LatticeSpec spec;
  spec.l0_m = 1e-5;
  spec.t_m = 1e-5;
  BodyLayout a, b;
  a.body = {"a", 12, 6, 0, 0.0, 0.0, true};
  a.phase.assign(72, 0);
  b.body = {"b", 7, 7, 0, 2.0, 5.2, true}; // overlapping a's top rows
  b.phase.assign(49, 1);
  Lattice lat = build_lattice(spec, {stiff("m", 200e9), stiff("s", 70e9)}, {a, b});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.2 * spec.l0_m, 0.2 * spec.l0_m);
  for (std::size_t s = 0; s < lat.size(); ++s) {
    lat.x[s] += jitter(rng);
    lat.y[s] += jitter(rng);
  }
  // Reference: bond forces only, plus all-pairs contact.
  Lattice bonds_only = lat;
  for (Body& body : bonds_only.bodies)
    body.contact = false;
  ForceField ff_bonds(bonds_only);
  ff_bonds.evaluate(bonds_only, {});
  std::vector<double> rx = bonds_only.fx, ry = bonds_only.fy;
  std::size_t pairs = 0;
  for (std::size_t p = 0; p < lat.size(); ++p)
    for (std::size_t q = 0; q < lat.size(); ++q) {
      if (lat.body[p] == lat.body[q])
        continue;
      const double dx = lat.x[p] - lat.x[q], dy = lat.y[p] - lat.y[q];
      const double r = std::hypot(dx, dy);
      if (r >= spec.l0_m)
        continue;
      const double f = lat.contact_k(p, q) * (spec.l0_m - r);
      rx[p] += f * dx / r;
      ry[p] += f * dy / r;
      pairs += p < q;
    }
  ASSERT_GT(pairs, 10u);
  ForceField ff(lat);
  const ForceStats st = ff.evaluate(lat, {});
  EXPECT_EQ(st.contacts, pairs);
  double scale = 0.0;
  for (std::size_t p = 0; p < lat.size(); ++p)
    scale = std::max(scale, std::hypot(rx[p], ry[p]));
  for (std::size_t p = 0; p < lat.size(); ++p) {
    EXPECT_NEAR(lat.fx[p], rx[p], 1e-12 * scale) << p;
    EXPECT_NEAR(lat.fy[p], ry[p], 1e-12 * scale) << p;
  }
  // The unlike contact stiffness is the harmonic combination of section 6.2.2, with the
  // nearest-bond calibration factor of the (plane-stress moore) lattice.
  EXPECT_NEAR(lat.contact_k_N_m[1], 0.75 * 2 * 200e9 * 70e9 / 270e9 * spec.t_m, 1e-6);
}

TEST(Contact, RepulsiveOnlyAndSilentBeyondRange) {
  LatticeSpec spec;
  spec.l0_m = 1.0;
  spec.t_m = 1.0;
  BodyLayout a, b;
  a.body = {"a", 1, 1, 0, 0.0, 0.0, true};
  a.phase = {0};
  b.body = {"b", 1, 1, 0, 0.0, 1.0, true};
  b.phase = {0};
  Lattice lat = build_lattice(spec, {stiff("m", 1.0)}, {a, b});
  ForceField ff(lat);
  lat.y[1] = 1.5; // apart: no attraction
  ff.evaluate(lat, {});
  EXPECT_EQ(lat.fy[0], 0.0);
  lat.y[1] = 0.75; // overlap 0.25: push apart with k = E t c = 0.75 (plane-stress moore)
  ff.evaluate(lat, {});
  EXPECT_NEAR(lat.fy[1], 0.75 * 0.25, 1e-15);
  EXPECT_NEAR(lat.fy[0], -0.75 * 0.25, 1e-15);
  // Stored energy of the overlap, counted once for the pair: 1/2 k (l0 - r)^2.
  EXPECT_NEAR(ff.contact_energy(lat), 0.5 * 0.75 * 0.25 * 0.25, 1e-15);
  lat.y[1] = 1.5;
  EXPECT_EQ(ff.contact_energy(lat), 0.0);
}

// The integrator's move bound skips the contact list's staleness scan while no site can have
// left the skin: the same rebuilds, the same bits as scanning every step, and far fewer scans.
TEST(Contact, MoveBoundSkipsScansWithTheSameResult) {
  LatticeSpec spec;
  spec.l0_m = 1e-5;
  spec.t_m = 1e-5;
  BodyLayout block, grain;
  block.body = {"block", 30, 10, 0, 0.0, 0.0, true};
  block.phase.assign(300, 0);
  grain.body = {"grain", 3, 3, 0, 2.0, 9.9, true}; // resting on the block's top row
  grain.phase.assign(9, 1);
  const Lattice start = build_lattice(spec, {stiff("m", 200e9), stiff("s", 70e9)}, {block, grain});
  auto run = [&](bool bound, std::size_t& scans, std::size_t& builds) {
    Lattice lat = start;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> v(-1.0, 1.0);
    for (std::size_t s = 0; s < lat.size(); ++s) {
      const bool in_grain = lat.body[s] == 1;
      lat.vx[s] = in_grain ? 20.0 : 0.5 * v(rng); // the grain slides; the block rings
      lat.vy[s] = in_grain ? -2.0 : 0.5 * v(rng);
    }
    ForceField ff(lat);
    ff.use_move_bound(bound);
    SymplecticEuler step(0.5 * estimate_stable_step(lat, true).dt_critical_s);
    ff.evaluate(lat, {});
    for (int k = 0; k < 3000; ++k)
      step.step(lat, ff, {});
    scans = ff.contact_list_scans();
    builds = ff.contact_list_builds();
    return lat;
  };
  std::size_t scans_on = 0, builds_on = 0, scans_off = 0, builds_off = 0;
  const Lattice on = run(true, scans_on, builds_on);
  const Lattice off = run(false, scans_off, builds_off);
  std::printf("3000 steps: %zu list builds; %zu scans with the move bound, %zu without\n",
              builds_on, scans_on, scans_off);
  EXPECT_EQ(builds_on, builds_off);
  EXPECT_GT(builds_on, 3u); // the grain slid several skins: the bound had to give way
  EXPECT_EQ(scans_off, 3000u);
  // 865 of 3000 here: after each build the bound runs a few steps ahead of the fastest site.
  EXPECT_LT(scans_on, scans_off / 3);
  for (std::size_t s = 0; s < on.size(); ++s) {
    ASSERT_EQ(on.x[s], off.x[s]) << "site " << s;
    ASSERT_EQ(on.y[s], off.y[s]) << "site " << s;
    ASSERT_EQ(on.vx[s], off.vx[s]) << "site " << s;
  }
}

} // namespace
} // namespace msdm
