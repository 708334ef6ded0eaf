// The pressed-sand problem end to end through the library: converged, in force balance,
// mirror-symmetric, compressive under the grain and tensile on the flanks, and bit-identical
// for 1 and 2 threads.

#include "msdm/case_spec.hpp"
#include "msdm/forces.hpp"
#include "msdm/parallel.hpp"
#include "msdm/pressed_sand.hpp"

#include <cmath>
#include <cstring>
#include <gtest/gtest.h>

namespace msdm {
namespace {

std::string case_path(const char* name) {
  return std::string(MSDM_SOURCE_DIR) + "/cases/" + name;
}

struct Solved {
  PressedSandCase c;
  PressedSandProblem prob;
  PressedSandResult res;
};

Solved solve(const char* name, int threads) {
  set_threads(threads);
  Solved s;
  s.c = read_case(case_path(name)).pressed_sand;
  s.prob = build_pressed_sand(s.c);
  s.res = solve_pressed_sand(s.prob, s.c);
  return s;
}

class PressedSand : public ::testing::TestWithParam<const char*> {};

TEST_P(PressedSand, ConvergedBalancedAndMirrorSymmetric) {
  const Solved s = solve(GetParam(), 2);
  const RelaxationResult& r = s.res.relaxation;
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.relative_residual, s.c.solver.tolerance);
  EXPECT_GT(r.contacts, 0u);
  // Support reactions balance the push (the residual bounds the imbalance).
  EXPECT_NEAR(s.res.reaction_N, s.c.force_N, 1e-4 * s.c.force_N);

  const Lattice& lat = s.prob.lattice;
  // The forces the bodies' sites hold sum to what acts on each body from outside it: the grain
  // pushes the block down with the whole load and straight down (the problem is mirror
  // symmetric); the grain, loaded and pushed back, is in balance (the residual bounds both).
  const NetForce on_block = body_net_force(lat, PressedSandProblem::kBlock);
  EXPECT_NEAR(on_block.fy_N, -s.c.force_N, 1e-4 * s.c.force_N);
  EXPECT_NEAR(on_block.fx_N, 0.0, 1e-9 * s.c.force_N);
  const NetForce on_grain = body_net_force(lat, PressedSandProblem::kGrain);
  EXPECT_NEAR(on_grain.fy_N, 0.0, 1e-4 * s.c.force_N);
  EXPECT_NEAR(on_grain.fx_N, 0.0, 1e-9 * s.c.force_N);
  const Body& b = lat.bodies[PressedSandProblem::kBlock];
  double worst = 0.0, scale = 0.0;
  for (int j = 0; j < b.ny; ++j)
    for (int i = 0; i < b.nx; ++i) {
      const std::size_t p = b.site(i, j), q = b.site(b.nx - 1 - i, j);
      scale = std::max(scale, std::abs(lat.y[p] - lat.Y[p]));
      worst = std::max({worst, std::abs((lat.x[p] - lat.X[p]) + (lat.x[q] - lat.X[q])),
                        std::abs((lat.y[p] - lat.Y[p]) - (lat.y[q] - lat.Y[q]))});
      const double ep = s.res.site_strain.tr_eps[p], eq = s.res.site_strain.tr_eps[q];
      EXPECT_NEAR(ep, eq, 1e-10 * std::abs(s.res.min_tr_eps)) << i << "," << j;
    }
  EXPECT_GT(scale, 0.0);
  // Exact, not approximate: coordinates centred on the axis, forces summed in mirror pairs
  // and no fused multiply-add make the mirrored problem the same arithmetic (stencil.hpp).
  EXPECT_EQ(worst, 0.0) << "relative asymmetry " << worst / scale;
}

INSTANTIATE_TEST_SUITE_P(Cases, PressedSand,
                         ::testing::Values("pressed_sand.toml", "pressed_sand_von_neumann.toml",
                                           "pressed_sand_plastic.toml"),
                         [](const auto& p) {
                           std::string n = p.param;
                           return n.substr(0, n.find('.'));
                         });

TEST(PressedSandPattern, CompressiveUnderGrainTensileOnFlanks) {
  const Solved s = solve("pressed_sand.toml", 2);
  const Lattice& lat = s.prob.lattice;
  const Body& b = lat.bodies[PressedSandProblem::kBlock];
  const auto& e = s.res.site_strain.tr_eps;
  const int half = s.c.grain_n / 2, mid = b.nx / 2;
  // Under the grain: every site of the top quarter within the grain's width compresses.
  for (int j = b.ny - b.ny / 4; j < b.ny; ++j)
    for (int i = mid - half; i < mid + half; ++i)
      EXPECT_LT(e[b.site(i, j)], 0.0) << i << "," << j;
  // Flanks: the free surface beside the grain is in tension, on both sides.
  for (int k = 2; k <= 6; ++k) {
    EXPECT_GT(e[b.site(mid + half + k, b.ny - 1)], 0.0) << k;
    EXPECT_GT(e[b.site(mid - half - 1 - k, b.ny - 1)], 0.0) << k;
  }
  // The most compressive point is right under the contact.
  EXPECT_GE(lat.Y[s.res.min_tr_eps_site], lat.Y[b.site(0, b.ny - 2)]);
  EXPECT_LE(std::abs(lat.X[s.res.min_tr_eps_site]), (half + 0.5) * lat.spec.l0_m);
}

TEST(PressedSandDeterminism, BitIdenticalForOneAndTwoThreads) {
  const Solved one = solve("pressed_sand.toml", 1);
  const Solved two = solve("pressed_sand.toml", 2);
  const Lattice& a = one.prob.lattice;
  const Lattice& b = two.prob.lattice;
  ASSERT_EQ(one.res.relaxation.iterations, two.res.relaxation.iterations);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.x.data(), b.x.data(), a.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.y.data(), b.y.data(), a.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.rest_m.data(), b.rest_m.data(), a.rest_m.size() * sizeof(double)), 0);
  EXPECT_EQ(one.res.relaxation.residual_N, two.res.relaxation.residual_N);
}

} // namespace
} // namespace msdm
