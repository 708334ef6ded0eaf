// A body periodic along x (docs/decisions.md, "A window periodic along the sliding direction"):
// its seam must be invisible. Rolling a displacement field by whole columns rolls the forces and
// the motion; a rigid slide along x costs nothing; the forces of a free periodic body sum to
// zero; an elastic pulse across the seam keeps the energy; the fast and the reference kernel
// agree to the bit with the seam's bonds in; and contact finds a body by its nearest image.

#include "msdm/forces.hpp"
#include "msdm/integrator.hpp"
#include "support/leapfrog_energy.hpp"
#include "support/test_materials.hpp"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <random>

namespace msdm {
namespace {

constexpr double kL0 = 1e-4;

LatticeSpec spec(Stencil stencil = Stencil::moore) {
  LatticeSpec s;
  s.stencil = stencil;
  s.plane = PlaneMode::strain;
  s.l0_m = kL0;
  s.t_m = kL0;
  return s;
}

// A periodic block of nx x ny sites and, if grain > 0, a grain x grain block above its surface
// whose first column is over column 'over' (not periodic).
Lattice periodic_block(int nx, int ny, int grain = 0, double over = 0.0,
                       Stencil stencil = Stencil::moore,
                       SurfaceRule surface = SurfaceRule::uniform) {
  LatticeSpec s = spec(stencil);
  s.surface = surface;
  BodyLayout block;
  block.body.name = "block";
  block.body.nx = nx;
  block.body.ny = ny;
  block.body.periodic_x = true;
  block.phase.assign(block.body.size(), 0);
  std::vector<BodyLayout> layouts{block};
  if (grain > 0) {
    BodyLayout g;
    g.body.name = "grain";
    g.body.nx = g.body.ny = grain;
    g.body.i0 = over;
    g.body.j0 = ny;
    g.phase.assign(g.body.size(), 1);
    layouts.push_back(g);
  }
  return build_lattice(s, {testing::al6061(), testing::steel()}, layouts);
}

// A smooth field periodic in x plus seeded noise, per column and row, so that rolling it is
// exact: u(i, j) for the site in column i of row j.
struct Field {
  std::vector<double> ux, uy;
  int nx = 0;
};
Field random_field(int nx, int ny, double amplitude_m, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Field f;
  f.nx = nx;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      f.ux.push_back(amplitude_m * u(gen));
      f.uy.push_back(amplitude_m * u(gen));
    }
  return f;
}

// Puts the field on the block, rolled by k columns: column i gets the field's column i - k.
void apply(Lattice& lat, const Field& f, int k) {
  const Body& b = lat.bodies[0];
  for (int j = 0; j < b.ny; ++j)
    for (int i = 0; i < b.nx; ++i) {
      const int src = ((i - k) % b.nx + b.nx) % b.nx;
      const std::size_t s = b.site(i, j);
      lat.x[s] = lat.X[s] + f.ux[std::size_t(j) * b.nx + src];
      lat.y[s] = lat.Y[s] + f.uy[std::size_t(j) * b.nx + src];
    }
}

double largest_force(const Lattice& lat) {
  double m = 0.0;
  for (std::size_t s = 0; s < lat.size(); ++s)
    m = std::max({m, std::abs(lat.fx[s]), std::abs(lat.fy[s])});
  return m;
}

TEST(Periodic, TheSeamBondsCloseEveryRow) {
  const Lattice lat = periodic_block(7, 4);
  // Moore: per row one +x bond across the seam, and the +x+y and -x+y diagonals below the top.
  EXPECT_EQ(lat.seam.size(), std::size_t(4 + 2 * 3));
  EXPECT_DOUBLE_EQ(lat.period_x_m, 7 * kL0);
  for (const SeamBond& sb : lat.seam) {
    EXPECT_TRUE(lat.bond_flags[sb.bond] & kBondSeam);
    EXPECT_TRUE(bond_is_live(lat.bond_flags[sb.bond]));
    // The partner one period away is one spacing (or a diagonal) from the owner.
    const double dx = lat.X[sb.partner] + sb.shift_x_m - lat.X[sb.owner];
    EXPECT_NEAR(std::abs(dx), kL0, 1e-15);
  }
  // Every site has all 8 neighbours but the bottom and top rows, which miss 3 each.
  const Body& b = lat.bodies[0];
  for (int i = 0; i < b.nx; ++i) {
    int have = 0;
    for (int d = 0; d < lat.ndir(); ++d)
      have += lat.neighbour[b.site(i, 1) * lat.ndir() + d] != kNoSite;
    EXPECT_EQ(have, 8) << "column " << i;
  }
}

// The seam is where the rows were cut, nothing more: the same field rolled by k columns gives
// the same forces rolled by k columns (to rounding: the seam's lengths are formed with the
// period added), and elastoplastic steps and breaks included.
TEST(Periodic, RollingTheFieldRollsTheForces) {
  for (const Stencil st : {Stencil::moore, Stencil::von_neumann}) {
    const int nx = 9, ny = 6;
    const Field f = random_field(nx, ny, 0.004 * kL0, 3);
    Lattice a = periodic_block(nx, ny, 0, 0.0, st), b = periodic_block(nx, ny, 0, 0.0, st);
    apply(a, f, 0);
    ForceField fa(a), fb(b);
    fa.evaluate(a, {});
    const double scale = largest_force(a);
    ASSERT_GT(scale, 0.0);
    for (int k = 1; k < nx; ++k) {
      b = periodic_block(nx, ny, 0, 0.0, st);
      apply(b, f, k);
      ForceField fk(b);
      fk.evaluate(b, {});
      const Body& body = a.bodies[0];
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const std::size_t sa = body.site(i, j), sb = body.site((i + k) % nx, j);
          ASSERT_NEAR(b.fx[sb], a.fx[sa], 1e-9 * scale)
              << "roll " << k << " site " << i << "," << j;
          ASSERT_NEAR(b.fy[sb], a.fy[sa], 1e-9 * scale)
              << "roll " << k << " site " << i << "," << j;
        }
    }
  }
}

// A rigid slide along x, by any amount, strains no bond; a free periodic body's forces sum to
// zero (every bond, the seam's too, pulls its two ends equally and oppositely).
TEST(Periodic, ARigidSlideCostsNothingAndTheForcesSumToZero) {
  const int nx = 8, ny = 5;
  Lattice lat = periodic_block(nx, ny, 0, 0.0, Stencil::moore, SurfaceRule::node_based);
  for (std::size_t s = 0; s < lat.size(); ++s)
    lat.x[s] = lat.X[s] + 3.37 * kL0;
  ForceField ff(lat);
  ff.evaluate(lat, {});
  const double k = lat.bond_classes[0].k_e_N_m;
  EXPECT_LT(largest_force(lat), 1e-9 * k * kL0);
  const Field f = random_field(nx, ny, 0.002 * kL0, 11);
  apply(lat, f, 0);
  ff.evaluate(lat, {});
  double sx = 0.0, sy = 0.0;
  for (std::size_t s = 0; s < lat.size(); ++s) {
    sx += lat.fx[s];
    sy += lat.fy[s];
  }
  EXPECT_LT(std::abs(sx), 1e-12 * largest_force(lat) * double(lat.size()));
  EXPECT_LT(std::abs(sy), 1e-12 * largest_force(lat) * double(lat.size()));
  // Node-based surfaces: no edge at the seam, so every site of a middle row weighs a whole cell.
  const Body& b = lat.bodies[0];
  EXPECT_DOUBLE_EQ(lat.mass[b.site(0, 2)], lat.mass[b.site(4, 2)]);
}

// The fast kernel and the reference kernel with the seam's bonds: the same forces and bond
// states to the bit, through yield and fracture.
TEST(Periodic, FastAndReferenceKernelsAgreeToTheBit) {
  const int nx = 12, ny = 7;
  const Field f = random_field(nx, ny, 0.1 * kL0, 5); // beyond yield, some beyond fracture
  Lattice a = periodic_block(nx, ny), b = periodic_block(nx, ny);
  apply(a, f, 0);
  apply(b, f, 0);
  ForceField fast(a, BondKernel::fast), ref(b, BondKernel::reference);
  std::size_t broken = 0;
  for (int rep = 0; rep < 3; ++rep) {
    broken += fast.evaluate(a, {}).newly_broken;
    ref.evaluate(b, {});
    for (std::size_t s = 0; s < a.size(); ++s) {
      ASSERT_EQ(a.fx[s], b.fx[s]) << s;
      ASSERT_EQ(a.fy[s], b.fy[s]) << s;
    }
    EXPECT_EQ(a.bond_flags, b.bond_flags);
    EXPECT_EQ(a.rest_m, b.rest_m);
    EXPECT_EQ(a.alpha_m, b.alpha_m);
    EXPECT_EQ(a.seam_coef, b.seam_coef);
    for (std::size_t s = 0; s < a.size(); ++s) // a step further
      a.x[s] = b.x[s] = a.x[s] * (1.0 + 1e-4);
  }
  EXPECT_GT(broken, 0u);
  std::size_t seam_broken = 0;
  for (const SeamBond& sb : a.seam)
    seam_broken += (a.bond_flags[sb.bond] & kBondBroken) != 0;
  EXPECT_GT(seam_broken, 0u) << "the seam's bonds must be exercised past fracture";
}

// An elastic pulse launched at the seam travels as the same pulse launched mid-block (rolled),
// and the energy the explicit scheme conserves stays put while it crosses.
TEST(Periodic, APulseAcrossTheSeamIsThePulseAwayFromIt) {
  const int nx = 24, ny = 8;
  auto launch = [&](int centre) {
    Lattice lat = periodic_block(nx, ny);
    const Body& b = lat.bodies[0];
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        int d = std::abs(i - centre);
        d = std::min(d, nx - d);
        lat.vx[b.site(i, j)] = 0.05 * std::exp(-0.5 * d * d / 4.0); // m/s, along x
      }
    return lat;
  };
  Lattice at_seam = launch(0), mid = launch(nx / 2);
  ForceField fs(at_seam), fm(mid);
  const StableStep limit = estimate_stable_step(at_seam, false);
  SymplecticEuler step(0.5 * limit.dt_critical_s);
  fs.evaluate(at_seam, {});
  fm.evaluate(mid, {});
  double e0 = 0.0, worst_drift = 0.0, largest_u = 0.0, worst_gap = 0.0;
  const Body& b = at_seam.bodies[0];
  for (int n = 0; n < 400; ++n) {
    const double e = testing::leapfrog_step_energy(at_seam, fs, step);
    step.step(mid, fm, {});
    if (n == 0)
      e0 = e;
    worst_drift = std::max(worst_drift, std::abs(e - e0) / e0);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t s = b.site(i, j), r = b.site((i + nx / 2) % nx, j);
        const double us = at_seam.x[s] - at_seam.X[s], um = mid.x[r] - mid.X[r];
        largest_u = std::max(largest_u, std::abs(us));
        worst_gap = std::max({worst_gap, std::abs(us - um),
                              std::abs((at_seam.y[s] - at_seam.Y[s]) - (mid.y[r] - mid.Y[r]))});
      }
  }
  ASSERT_GT(largest_u, 0.0);
  EXPECT_LT(worst_gap, 1e-9 * largest_u);
  EXPECT_LT(worst_drift, 1e-4); // as a block without a seam (test_energy.cpp)
}

// A grain over the seam presses on both of its sides, and a grain a whole number of periods
// away meets the block as if it were over it.
TEST(Periodic, ContactFindsTheNearestImage) {
  const int nx = 20, ny = 5;
  // The grain's 3 columns over block columns 19, 0 and 1 (x of column 19 = 19 l0, one period
  // minus a spacing left of column 0 at x = 0), pressed 0.2 spacings into the surface.
  auto pressed = [&](double over) {
    Lattice lat = periodic_block(nx, ny, 3, over);
    for (std::size_t s = lat.bodies[1].first_site; s < lat.size(); ++s)
      lat.y[s] -= 0.2 * kL0;
    ForceField ff(lat);
    ff.evaluate(lat, {});
    return lat;
  };
  const Lattice middle = pressed(8.0), seam = pressed(-1.0), far = pressed(8.0 + 3.0 * nx);
  auto net_on_grain = [](const Lattice& lat) { return body_net_force(lat, 1).fy_N; };
  const double f = net_on_grain(middle);
  ASSERT_GT(f, 0.0);
  EXPECT_NEAR(net_on_grain(seam), f, 1e-9 * f);
  EXPECT_NEAR(net_on_grain(far), f, 1e-9 * f);
  // And the block feels it under the grain at the seam: on column 19 and on column 1.
  const Body& b = seam.bodies[0];
  EXPECT_LT(seam.fy[b.site(19, ny - 1)], 0.0);
  EXPECT_LT(seam.fy[b.site(1, ny - 1)], 0.0);
  ForceField fe(const_cast<Lattice&>(seam));
  const double e_seam = fe.contact_energy(seam);
  ForceField fm(const_cast<Lattice&>(middle));
  EXPECT_NEAR(e_seam, fm.contact_energy(middle), 1e-9 * e_seam);
  EXPECT_GT(e_seam, 0.0);
}

} // namespace
} // namespace msdm
