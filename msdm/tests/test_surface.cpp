// Node-based free surfaces (lattice.surface, docs/decisions.md): the lattice read as bilinear
// cells with the sites at their corners. Checked against exact answers: the lumped mass is the
// hull's mass; a homogeneous stress gives interior forces zero and edge forces equal to the
// consistent nodal tractions (the patch test with free edges); a strip with free sides pulled
// uniaxially carries the calibrated E; an edge bond yields and breaks at the interior bond's
// strains with half its force.

#include "msdm/calibration.hpp"
#include "msdm/forces.hpp"

#include "support/test_materials.hpp"

#include <cmath>
#include <gtest/gtest.h>

namespace msdm {
namespace {

LatticeSpec spec_of(SurfaceRule rule, Stencil stencil = Stencil::moore) {
  LatticeSpec spec;
  spec.stencil = stencil;
  spec.plane = PlaneMode::stress;
  spec.l0_m = 1e-5;
  spec.t_m = 1e-5;
  spec.surface = rule;
  return spec;
}

Lattice block(const LatticeSpec& spec, int nx, int ny) {
  BodyLayout layout;
  layout.body = {"block", nx, ny, 0, 0.0, 0.0, false};
  layout.phase.assign(std::size_t(nx) * ny, 0);
  return build_lattice(spec, {testing::steel()}, {layout});
}

TEST(Surface, LumpedMassIsTheHullsMass) {
  for (SurfaceRule rule : {SurfaceRule::uniform, SurfaceRule::node_based}) {
    const LatticeSpec spec = spec_of(rule);
    const Lattice lat = block(spec, 9, 5);
    double total = 0.0;
    for (double m : lat.mass)
      total += m;
    const double cell = testing::steel().rho_kg_m3 * spec.l0_m * spec.l0_m * spec.t_m;
    // node_based: (nx - 1)(ny - 1) cells, the region the sites span; uniform: nx ny cells.
    const double cells = rule == SurfaceRule::node_based ? 8.0 * 4.0 : 9.0 * 5.0;
    EXPECT_NEAR(total, cells * cell, 1e-12 * cells * cell) << to_string(rule);
    if (rule == SurfaceRule::node_based) {
      const Body& b = lat.bodies[0];
      EXPECT_DOUBLE_EQ(lat.mass[b.site(0, 0)], 0.25 * cell);
      EXPECT_DOUBLE_EQ(lat.mass[b.site(4, 0)], 0.5 * cell);
      EXPECT_DOUBLE_EQ(lat.mass[b.site(0, 2)], 0.5 * cell);
      EXPECT_DOUBLE_EQ(lat.mass[b.site(4, 2)], cell);
    }
  }
}

// Net bond forces on every site under the affine map x = X + G X.
void affine_forces(Lattice& lat, double g11, double g12, double g21, double g22) {
  for (std::size_t s = 0; s < lat.size(); ++s) {
    lat.x[s] = lat.X[s] + g11 * lat.X[s] + g12 * lat.Y[s];
    lat.y[s] = lat.Y[s] + g21 * lat.X[s] + g22 * lat.Y[s];
  }
  ForceField ff(lat);
  ff.evaluate(lat, {});
}

// The patch test with free edges: under a homogeneous strain each boundary site carries exactly
// the traction sigma n over its share of the boundary (l0 on an edge, l0/2 on each of a corner's
// two edges), each interior site nothing. Small strains, so the central springs are linear to
// 1e-7; the tolerance is 1e-6 of a typical force.
TEST(Surface, PatchTestWithFreeEdgesGivesConsistentTractions) {
  for (Stencil stencil : {Stencil::moore, Stencil::von_neumann}) {
    const LatticeSpec spec = spec_of(SurfaceRule::node_based, stencil);
    Lattice lat = block(spec, 9, 7);
    const double g11 = 1e-7, g12 = 0.4e-7, g21 = -0.2e-7, g22 = -0.6e-7;
    affine_forces(lat, g11, g12, g21, g22);
    const ElasticConstants c = analytic_constants(spec, testing::steel());
    const double exx = g11, eyy = g22, exy = 0.5 * (g12 + g21);
    const double sxx = c.C11_Pa * exx + c.C12_Pa * eyy, syy = c.C12_Pa * exx + c.C11_Pa * eyy;
    const double sxy = 2.0 * c.C44_Pa * exy;
    const double scale = std::max(std::abs(sxx), std::abs(syy)) * spec.l0_m * spec.t_m;
    const Body& b = lat.bodies[0];
    for (int j = 0; j < b.ny; ++j)
      for (int i = 0; i < b.nx; ++i) {
        // The outward normal times the boundary length this site stands for.
        double nx = 0.0, ny = 0.0;
        const double half = 0.5 * spec.l0_m;
        const bool left = i == 0, right = i + 1 == b.nx, bottom = j == 0, top = j + 1 == b.ny;
        if (left || right) // the left or right edge, over the site's share of its length
          nx = (right ? 1.0 : -1.0) * ((bottom || top) ? half : spec.l0_m);
        if (bottom || top)
          ny = (top ? 1.0 : -1.0) * ((left || right) ? half : spec.l0_m);
        const double fx = -(sxx * nx + sxy * ny) * spec.t_m, fy = -(sxy * nx + syy * ny) * spec.t_m;
        const std::size_t s = b.site(i, j);
        EXPECT_NEAR(lat.fx[s], fx, 1e-6 * scale) << to_string(stencil) << " " << i << "," << j;
        EXPECT_NEAR(lat.fy[s], fy, 1e-6 * scale) << to_string(stencil) << " " << i << "," << j;
      }
  }
}

// Young's modulus of a strip with free top and bottom pulled along x, from the force on its
// right column (central differences in +-strain cancel the springs' geometric nonlinearity).
double strip_modulus(SurfaceRule rule, int ny) {
  const LatticeSpec spec = spec_of(rule);
  const ElasticConstants c = analytic_constants(spec, testing::steel());
  const double nu = c.C12_Pa / c.C11_Pa; // plane stress, uniaxial: eps_yy = -nu eps_xx
  double pull[2];
  for (int k = 0; k < 2; ++k) {
    const double e = k == 0 ? 1e-6 : -1e-6;
    Lattice lat = block(spec, 21, ny);
    affine_forces(lat, e, 0.0, 0.0, -nu * e);
    const Body& b = lat.bodies[0];
    double f = 0.0;
    for (int j = 0; j < ny; ++j)
      f -= lat.fx[b.site(b.nx - 1, j)]; // what the grips must apply
    pull[k] = f;
  }
  const double height = (ny - 1) * spec.l0_m; // the strip the sites span
  return (pull[0] - pull[1]) / (2e-6 * height * spec.t_m);
}

TEST(Surface, UniaxialStripWithFreeSidesCarriesTheCalibratedModulus) {
  const double E = analytic_constants(spec_of(SurfaceRule::node_based), testing::steel()).E_Pa;
  EXPECT_NEAR(E, testing::steel().E_Pa, 1e-9 * E); // the calibration itself
  for (int ny : {4, 6, 11}) {
    const double node = strip_modulus(SurfaceRule::node_based, ny);
    const double uniform = strip_modulus(SurfaceRule::uniform, ny);
    EXPECT_NEAR(node / E, 1.0, 1e-6) << "node_based, " << ny << " rows";
    // Full-stiffness edge bonds: each free edge adds half a row of nearest bonds.
    const double excess = uniform / E - 1.0;
    EXPECT_GT(excess, 0.1 / (ny - 1)) << "uniform, " << ny << " rows: " << excess;
    RecordProperty("uniform_excess_ny" + std::to_string(ny), std::to_string(excess));
  }
}

// An edge bond: half the force of an interior bond at every stretch, elastic, plastic, and at
// fracture, which comes at the same strain.
TEST(Surface, EdgeBondYieldsAndBreaksAtTheSameStrainsWithHalfTheForce) {
  const LatticeSpec spec = spec_of(SurfaceRule::node_based);
  const Lattice lat = block(spec, 5, 4);
  const Body& b = lat.bodies[0];
  const BondParams& edge = lat.bond_classes[lat.bond_class[lat.bond(b.site(1, 0), 0)]];
  const BondParams& inner = lat.bond_classes[lat.bond_class[lat.bond(b.site(1, 1), 0)]];
  ASSERT_EQ(edge.L_m, inner.L_m);
  EXPECT_DOUBLE_EQ(edge.k_e_N_m, 0.5 * inner.k_e_N_m);
  EXPECT_DOUBLE_EQ(edge.f_y0_N, 0.5 * inner.f_y0_N);
  EXPECT_EQ(edge.eps_f, inner.eps_f);
  const BondLawOptions law = spec.law;
  double rest_e = edge.L_m, alpha_e = 0.0, rest_i = inner.L_m, alpha_i = 0.0;
  std::uint8_t flags_e = kBondPresent, flags_i = kBondPresent;
  for (int k = 1; k <= 400; ++k) {
    const double l = inner.L_m * (1.0 + 0.3 * k / 400.0); // through yield to fracture
    const double fe = update_bond(edge, law, l, rest_e, alpha_e, flags_e);
    const double fi = update_bond(inner, law, l, rest_i, alpha_i, flags_i);
    EXPECT_NEAR(fe, 0.5 * fi, 1e-12 * std::abs(fi) + 1e-30) << k;
    EXPECT_EQ(flags_e, flags_i) << k;
    EXPECT_NEAR(rest_e, rest_i, 1e-15 * inner.L_m) << k;
  }
  EXPECT_TRUE(flags_i & kBondBroken) << "the path must reach fracture";
}

} // namespace
} // namespace msdm
