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

// A grain sliding on a ringing block, 'steps' steps of the integrator with the given contact
// region margin and the move bound on or off, its top row pressed down with press_N per site;
// returns the lattice and the force field's counts.
struct SlideCounts {
  std::size_t scans = 0, builds = 0, region_builds = 0, region_sites = 0;
};
Lattice slide_on_block(int block_nx, int block_ny, int steps, bool bound, double margin_spacings,
                       SlideCounts& counts, double press_N = 0.0) {
  LatticeSpec spec;
  spec.l0_m = 1e-5;
  spec.t_m = 1e-5;
  BodyLayout block, grain;
  block.body = {"block", block_nx, block_ny, 0, 0.0, 0.0, true};
  block.phase.assign(std::size_t(block_nx) * block_ny, 0);
  // Resting on the block's top row.
  grain.body = {"grain", 3, 3, 0, 2.0, block_ny - 0.1, true};
  grain.phase.assign(9, 1);
  Lattice lat = build_lattice(spec, {stiff("m", 200e9), stiff("s", 70e9)}, {block, grain});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> v(-1.0, 1.0);
  for (std::size_t s = 0; s < lat.size(); ++s) {
    const bool in_grain = lat.body[s] == 1;
    lat.vx[s] = in_grain ? 20.0 : 0.5 * v(rng); // the grain slides; the block rings
    lat.vy[s] = in_grain ? -2.0 : 0.5 * v(rng);
  }
  ForceField ff(lat);
  ff.use_move_bound(bound);
  ff.set_contact_region_margin(margin_spacings * spec.l0_m);
  SymplecticEuler step(0.5 * estimate_stable_step(lat, true).dt_critical_s);
  std::vector<PointLoad> loads;
  if (press_N != 0.0)
    for (int i = 0; i < 3; ++i)
      loads.push_back({lat.bodies[1].site(i, 2), 0.0, -press_N});
  ff.evaluate(lat, loads);
  for (int k = 0; k < steps; ++k)
    step.step(lat, ff, loads);
  counts = {ff.contact_list_scans(), ff.contact_list_builds(), ff.contact_region_builds(),
            ff.contact_region_sites()};
  return lat;
}

void expect_same_bits(const Lattice& a, const Lattice& b) {
  for (std::size_t s = 0; s < a.size(); ++s) {
    ASSERT_EQ(a.x[s], b.x[s]) << "site " << s;
    ASSERT_EQ(a.y[s], b.y[s]) << "site " << s;
    ASSERT_EQ(a.vx[s], b.vx[s]) << "site " << s;
    ASSERT_EQ(a.vy[s], b.vy[s]) << "site " << s;
  }
}

// The integrator's move bound skips the contact list's staleness scan while no site can have
// left the skin: the same rebuilds, the same bits as scanning every step, and far fewer scans.
// With every site in the contact region (an infinite margin) and with the default one.
TEST(Contact, MoveBoundSkipsScansWithTheSameResult) {
  SlideCounts on, off, on_region, off_region;
  const Lattice lat_on = slide_on_block(30, 10, 3000, true, INFINITY, on);
  const Lattice lat_off = slide_on_block(30, 10, 3000, false, INFINITY, off);
  std::printf("3000 steps: %zu list builds; %zu scans with the move bound, %zu without\n",
              on.builds, on.scans, off.scans);
  EXPECT_EQ(on.builds, off.builds);
  EXPECT_GT(on.builds, 3u); // the grain slid several skins: the bound had to give way
  EXPECT_EQ(off.scans, 3000u);
  // 865 of 3000 here: after each build the bound runs a few steps ahead of the fastest site.
  EXPECT_LT(on.scans, off.scans / 3);
  expect_same_bits(lat_on, lat_off);

  const Lattice region_on =
      slide_on_block(30, 10, 3000, true, kContactRegionMarginSpacings, on_region);
  const Lattice region_off =
      slide_on_block(30, 10, 3000, false, kContactRegionMarginSpacings, off_region);
  std::printf("with the contact region: %zu list builds, %zu region builds; %zu scans with the "
              "move bound, %zu without\n",
              on_region.builds, on_region.region_builds, on_region.scans, off_region.scans);
  EXPECT_EQ(on_region.builds, off_region.builds);
  EXPECT_EQ(on_region.region_builds, off_region.region_builds);
  EXPECT_LT(on_region.scans, off_region.scans / 3);
  expect_same_bits(region_on, region_off);
  expect_same_bits(region_on, lat_on);
}

// The contact region follows the grain: on a block of 8 000 sites the pair list's rebuilds and
// scans visit a few dozen (33 here), the region is rebuilt less often than the list (8 against
// 18 times in 2000 steps), and the motion is the same to the bit as with every site in it.
TEST(Contact, RegionFollowsTheGrainWithTheSameBits) {
  SlideCounts narrow, all;
  const Lattice lat_narrow =
      slide_on_block(200, 40, 2000, true, kContactRegionMarginSpacings, narrow, 0.03);
  const Lattice lat_all = slide_on_block(200, 40, 2000, true, INFINITY, all, 0.03);
  const std::size_t grain_corner = lat_narrow.bodies[1].site(0, 0);
  std::printf("the grain's corner ends at (%.2f, %.2f) spacings\n",
              lat_narrow.x[grain_corner] / 1e-5, lat_narrow.y[grain_corner] / 1e-5);
  std::printf("2000 steps on 200 x 40: region of %zu sites (all: %zu), %zu region builds, %zu "
              "list builds (all: %zu)\n",
              narrow.region_sites, all.region_sites, narrow.region_builds, narrow.builds,
              all.builds);
  EXPECT_EQ(all.region_sites, 8009u);
  EXPECT_LT(narrow.region_sites, 200u);
  EXPECT_GT(narrow.region_sites, 9u); // the host's sites under the grain are in
  EXPECT_GT(narrow.builds, 3u);
  EXPECT_LT(narrow.region_builds, narrow.builds);
  expect_same_bits(lat_narrow, lat_all);
}

// A host site outside the region is only left out while it cannot reach the grain: an
// evaluation without a known move (sites moved by hand) puts every site back in the region.
TEST(Contact, UnknownMovesPutEverySiteInTheRegion) {
  LatticeSpec spec;
  spec.l0_m = 1.0;
  spec.t_m = 1.0;
  BodyLayout block, grain;
  block.body = {"block", 40, 4, 0, 0.0, 0.0, true};
  block.phase.assign(160, 0);
  grain.body = {"grain", 1, 1, 0, 2.0, 5.0, true}; // above column 2, out of range
  grain.phase = {0};
  Lattice lat = build_lattice(spec, {stiff("m", 1.0)}, {block, grain});
  ForceField ff(lat);
  ff.evaluate(lat, {}, 0.0); // a known move: the region is the grain and the host near it
  EXPECT_LT(ff.contact_region_sites(), 40u);
  // A far host site moved under the grain by hand, the caller saying so: it is found.
  const std::size_t far = lat.bodies[0].site(35, 3);
  lat.x[far] = 2.0;
  lat.y[far] = 4.5;
  ff.evaluate(lat, {});
  EXPECT_EQ(ff.contact_region_sites(), 161u);
  EXPECT_NEAR(lat.fy[lat.size() - 1], 0.75 * 0.5, 1e-12);
}
} // namespace
} // namespace msdm
