// Patch test (model.md section 1): an affine displacement gives zero net force on interior
// sites and the exact volumetric strain at every site and cell, for both stencils.

#include "msdm/forces.hpp"
#include "msdm/strain.hpp"

#include "support/test_materials.hpp"

#include <gtest/gtest.h>

namespace msdm {
namespace {

class PatchTest : public ::testing::TestWithParam<Stencil> {};

TEST_P(PatchTest, AffineDisplacementIsExact) {
  const Material m = testing::steel();
  LatticeSpec spec;
  spec.stencil = GetParam();
  spec.l0_m = 1e-5;
  spec.t_m = 1e-5;
  BodyLayout layout;
  layout.body = {"patch", 9, 7, 0, -4.0, 0.0, false};
  layout.phase.assign(63, 0);
  Lattice lat = build_lattice(spec, {m}, {layout});
  // Elastic, with every component of the gradient nonzero.
  const double g11 = 4e-4, g12 = 1.5e-4, g21 = -2.5e-4, g22 = -1e-4;
  for (std::size_t s = 0; s < lat.size(); ++s) {
    lat.x[s] = lat.X[s] + g11 * lat.X[s] + g12 * lat.Y[s];
    lat.y[s] = lat.Y[s] + g21 * lat.X[s] + g22 * lat.Y[s];
  }
  ForceField ff(lat);
  ff.evaluate(lat, {});
  const Body& b = lat.bodies[0];
  // A typical bond force, to judge "zero".
  const double f_bond = m.E_Pa * spec.t_m * spec.l0_m * 4e-4;
  double edge_force = 0.0;
  for (int j = 0; j < b.ny; ++j)
    for (int i = 0; i < b.nx; ++i) {
      const std::size_t s = b.site(i, j);
      const bool interior = i > 0 && j > 0 && i + 1 < b.nx && j + 1 < b.ny;
      if (interior) {
        EXPECT_NEAR(lat.fx[s], 0.0, 1e-10 * f_bond) << i << "," << j;
        EXPECT_NEAR(lat.fy[s], 0.0, 1e-10 * f_bond) << i << "," << j;
      } else {
        edge_force = std::max(edge_force, std::hypot(lat.fx[s], lat.fy[s]));
      }
    }
  EXPECT_GT(edge_force, 0.1 * f_bond); // the test can see a force where there is one

  const SiteStrain st = site_volumetric_strain(lat);
  const double det_exact = (1 + g11) * (1 + g22) - g12 * g21 - 1.0;
  for (std::size_t s = 0; s < lat.size(); ++s) {
    EXPECT_NEAR(st.tr_eps[s], g11 + g22, 1e-12) << s;
    EXPECT_NEAR(st.det_F_minus_1[s], det_exact, 1e-12) << s;
  }
  const CellStrain cs = cell_volumetric_strain(lat);
  ASSERT_EQ(cs.area_change.size(), std::size_t(8 * 6));
  for (double a : cs.area_change)
    EXPECT_NEAR(a, det_exact, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(BothStencils, PatchTest,
                         ::testing::Values(Stencil::moore, Stencil::von_neumann),
                         [](const auto& p) { return std::string(to_string(p.param)); });

} // namespace
} // namespace msdm
