// The FEM reference against analytic contact mechanics on graded meshes of a block much larger
// than the load (Johnson, Contact Mechanics, ch. 2 and 5):
// - strip load: stresses and volumetric strain under a uniform traction patch against the
//   Flamant point-load solution integrated over the strip, with the error falling under
//   refinement (observed order printed and checked);
// - rigid flat punch: force balance and nodal forces against p(x) = F / (pi sqrt(a^2 - x^2));
// - rigid cylinder: contact half-width a = sqrt(4 F R / (pi E*)) within 2 %;
// - elastic grain: force balance, and a very stiff grain approaches the rigid punch.

#include "msdm/case_spec.hpp"
#include "msdm/input_error.hpp"
#include "msdm_fem/case_setup.hpp"
#include "msdm_fem/contact_problem.hpp"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

namespace msdm::fem {
namespace {

// Cell widths for [0, L]: 'fine' cells of width h up to 'fine_to', then growing by 'growth'.
std::vector<double> graded_half(double h, double fine_to, double L, double growth) {
  std::vector<double> w;
  double x = 0;
  while (x + h <= fine_to + 1e-12 * h) {
    w.push_back(h);
    x += h;
  }
  double c = h;
  while (x < L) {
    c *= growth;
    c = std::min(c, L - x);
    if (L - x - c < 0.5 * c) // do not leave a sliver
      c = L - x;
    w.push_back(c);
    x += c;
  }
  return w;
}

// Symmetric about x = 0: mirrored half.
std::vector<double> graded_symmetric(double h, double fine_to, double L, double growth) {
  std::vector<double> half = graded_half(h, fine_to, L, growth), all(half.rbegin(), half.rend());
  all.insert(all.end(), half.begin(), half.end());
  return all;
}

// Each cell split into 'k' equal cells: refinement of a graded mesh.
std::vector<double> split(const std::vector<double>& w, int k) {
  std::vector<double> out;
  for (double c : w)
    for (int i = 0; i < k; ++i)
      out.push_back(c / k);
  return out;
}

// A block [-L, L] x [-D, 0] with cells of width h under |x| <= fine_x and depth <= fine_y.
MeshedRect half_plane(double h, double fine_x, double fine_y, double L, double growth, int refine) {
  MeshedRect r;
  r.dx = split(graded_symmetric(h, fine_x, L, growth), refine);
  std::vector<double> depth = graded_half(h, fine_y, L, growth);
  r.dy = split(std::vector<double>(depth.rbegin(), depth.rend()), refine);
  r.x0 = -L;
  r.y0 = -L;
  return r;
}

const double kE = 200e9, kNu = 0.3;

// Flamant's line load P per unit length at x' on a half-plane (z down), integrated over the
// strip |x'| <= a with pressure p: returns (sxx, syy, sxy) in y-up axes.
std::array<double, 3> strip_stress(double p, double a, double x, double z) {
  double sxx = 0, szz = 0, sxz = 0;
  // Gauss-Legendre, 8 points on each of 64 panels.
  static const double g[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                              -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                              0.7966664774136267,  0.9602898564975363};
  static const double w[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                              0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                              0.2223810344533745, 0.1012285362903763};
  const int panels = 64;
  for (int k = 0; k < panels; ++k) {
    const double lo = -a + 2 * a * k / panels, hi = lo + 2 * a / panels;
    for (int q = 0; q < 8; ++q) {
      const double xs = 0.5 * (lo + hi) + 0.5 * (hi - lo) * g[q];
      const double P = p * 0.5 * (hi - lo) * w[q];
      const double dx = x - xs, r2 = dx * dx + z * z;
      const double c = -2 * P / (M_PI * r2 * r2);
      sxx += c * dx * dx * z;
      szz += c * z * z * z;
      sxz += c * dx * z * z;
    }
  }
  return {sxx, szz, -sxz};
}

struct StripErrors {
  double stress, tr_eps;
};

StripErrors strip_load_errors(int refine, unsigned degree = 1) {
  const double a = 1e-3;
  ProblemSetup s;
  s.degree = degree;
  s.plane = Plane::strain;
  s.block = half_plane(a / 4, 2 * a, 2 * a, 1000 * a, 1.3, refine);
  s.block_material = ElasticPlasticMaterial::elastic(kE, kNu);
  s.loading = Loading::patch;
  s.half_width_m = a;
  s.force_N = 2 * a * 100e6; // 100 MPa over the strip (t = 1 m)
  ContactProblem prob(s);
  const SolveReport rep = prob.run();
  EXPECT_TRUE(rep.converged);
  const double p = 100e6;
  // Window under the load, away from the strip edges' singularities.
  double num = 0, den = 0;
  for (const CellSample& c : prob.cell_samples()) {
    const double x = c.centre[0], z = -c.centre[1];
    if (std::abs(x) > 0.5 * a || z < 0.5 * a || z > 1.5 * a)
      continue;
    const auto ex = strip_stress(p, a, x, z);
    const double d0 = c.stress[0][0] - ex[0], d1 = c.stress[1][1] - ex[1],
                 d2 = c.stress[0][1] - ex[2];
    num += d0 * d0 + d1 * d1 + 2 * d2 * d2;
    den += ex[0] * ex[0] + ex[1] * ex[1] + 2 * ex[2] * ex[2];
  }
  // Volumetric strain at points of the window: plane strain tr eps = (1+nu)(1-2nu)/E tr sigma.
  std::vector<dealii::Point<2>> pts;
  for (int i = -4; i <= 4; ++i)
    for (int j = 0; j <= 8; ++j)
      pts.emplace_back(0.5 * a * i / 4, -(0.5 * a + a * j / 8));
  const std::vector<double> tr = prob.volumetric_strain_at(pts);
  double tn = 0, td = 0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const auto ex = strip_stress(p, a, pts[k][0], -pts[k][1]);
    const double e = (1 + kNu) * (1 - 2 * kNu) / kE * (ex[0] + ex[1]);
    tn += (tr[k] - e) * (tr[k] - e);
    td += e * e;
  }
  return {std::sqrt(num / den), std::sqrt(tn / td)};
}

TEST(StripLoad, MatchesIntegratedFlamantAndConvergesUnderRefinement) {
  std::vector<StripErrors> e;
  for (int r : {1, 2, 4})
    e.push_back(strip_load_errors(r));
  for (std::size_t k = 0; k < e.size(); ++k)
    std::printf("strip load, refinement %d: stress error %.4f, tr(eps) error %.4f\n", 1 << k,
                e[k].stress, e[k].tr_eps);
  const double order_s = std::log2(e[1].stress / e[2].stress);
  const double order_t = std::log2(e[1].tr_eps / e[2].tr_eps);
  std::printf("observed order: stress %.2f, tr(eps) %.2f\n", order_s, order_t);
  RecordProperty("stress_error_finest", std::to_string(e[2].stress));
  RecordProperty("observed_order_stress", std::to_string(order_s));
  RecordProperty("observed_order_tr_eps", std::to_string(order_t));
  EXPECT_LT(e[2].stress, 0.02);
  EXPECT_LT(e[2].tr_eps, 0.02);
  EXPECT_LT(e[1].stress, e[0].stress);
  EXPECT_LT(e[2].stress, e[1].stress);
  EXPECT_LT(e[2].tr_eps, e[1].tr_eps);
  EXPECT_GT(order_s, 0.9); // Q1 stresses: first order at least
  EXPECT_GT(order_t, 0.9);
}

// Q2 on the same meshes: second order, as long as the discretization error is above the
// reference's own floor. The block is finite (fixed edges at 1000 a instead of a half-plane),
// which costs about 7e-4 of the stress in the window: Q2 reaches that floor at refinement 2
// (measured: 2.9e-3, 7.2e-4, 7.4e-4 at refinements 1, 2, 4), so the order is taken from the
// first two.
TEST(StripLoad, QuadraticElementsConvergeAtSecondOrder) {
  const StripErrors q1 = strip_load_errors(2, 1);
  std::vector<StripErrors> e;
  for (int r : {1, 2})
    e.push_back(strip_load_errors(r, 2));
  const double order_s = std::log2(e[0].stress / e[1].stress);
  const double order_t = std::log2(e[0].tr_eps / e[1].tr_eps);
  std::printf("strip load, Q2: stress error %.5f, %.5f at refinements 1, 2 (Q1 at 2: %.5f); "
              "observed order: stress %.2f, tr(eps) %.2f\n",
              e[0].stress, e[1].stress, q1.stress, order_s, order_t);
  RecordProperty("observed_order_stress_q2", std::to_string(order_s));
  RecordProperty("observed_order_tr_eps_q2", std::to_string(order_t));
  EXPECT_GT(order_s, 1.7);
  EXPECT_GT(order_t, 1.2);                 // tr eps by L2 projection, sampled at points
  EXPECT_LT(e[1].stress, 0.5 * q1.stress); // Q2 beats Q1 on the same mesh
}

ProblemSetup punch_setup(double a, double radius, double h) {
  ProblemSetup s;
  s.plane = Plane::strain;
  s.block = half_plane(h, 2 * a, 1.5 * a, 1000 * a, 1.25, 1);
  s.block_material = ElasticPlasticMaterial::elastic(kE, kNu);
  s.loading = Loading::punch;
  s.half_width_m = radius > 0 ? 3 * a : a;
  s.radius_m = radius;
  s.force_N = 1e5;
  return s;
}

TEST(RigidFlatPunch, BalancesForceAndFollowsTheSingularPressure) {
  const double a = 1e-3, h = a / 20;
  ProblemSetup s = punch_setup(a, 0.0, h);
  ContactProblem prob(s);
  const SolveReport rep = prob.run();
  ASSERT_TRUE(rep.converged);
  EXPECT_NEAR(rep.contact_force_N, s.force_N, 1e-8 * s.force_N);
  EXPECT_NEAR(rep.reaction_N, s.force_N, 1e-6 * s.force_N);
  EXPECT_EQ(rep.active_contacts, rep.candidate_contacts); // a flat punch stays in contact
  double worst = 0;
  for (const ContactNode& n : prob.contact_nodes()) {
    if (std::abs(n.x_m) > 0.7 * a)
      continue;
    const double lo = std::max(-a, n.x_m - h / 2), hi = std::min(a, n.x_m + h / 2);
    const double exact = s.force_N / M_PI * (std::asin(hi / a) - std::asin(lo / a));
    worst = std::max(worst, std::abs(n.force_N - exact) / exact);
  }
  std::printf("flat punch: worst nodal force error for |x| <= 0.7a: %.4f\n", worst);
  EXPECT_LT(worst, 0.03);
  // The lumped pressure (force over the node's share of the line) against p(x) itself.
  double worst_p = 0;
  for (const ContactNode& n : prob.contact_nodes())
    if (std::abs(n.x_m) <= 0.7 * a) {
      const double exact = s.force_N / (M_PI * std::sqrt(a * a - n.x_m * n.x_m));
      worst_p = std::max(worst_p, std::abs(n.pressure_Pa - exact) / exact);
    }
  std::printf("flat punch: worst lumped pressure error for |x| <= 0.7a: %.4f\n", worst_p);
  EXPECT_LT(worst_p, 0.03);
}

TEST(RigidCylinder, ContactHalfWidthMatchesHertz) {
  const double R = 10e-3, F = 1e5; // N per metre of thickness
  const double E_star = kE / (1 - kNu * kNu);
  const double a = std::sqrt(4 * F * R / (M_PI * E_star));
  const double h = a / 100; // the contact edge is located to h/2 = 0.5 %
  ProblemSetup s = punch_setup(a, R, h);
  s.force_N = F;
  ContactProblem prob(s);
  const SolveReport rep = prob.run();
  ASSERT_TRUE(rep.converged);
  EXPECT_NEAR(rep.contact_force_N, F, 1e-8 * F);
  double last_in = 0, first_out = INFINITY;
  for (const ContactNode& n : prob.contact_nodes())
    if (n.x_m >= 0) {
      if (n.active)
        last_in = std::max(last_in, n.x_m);
      else
        first_out = std::min(first_out, n.x_m);
    }
  const double a_fem = 0.5 * (last_in + first_out);
  std::printf("cylinder: Hertz a = %.4g m, FEM a = %.4g m (%+.2f %%), %u active-set iterations\n",
              a, a_fem, 100 * (a_fem / a - 1), rep.active_set_iterations);
  EXPECT_NEAR(a_fem, a, 0.02 * a);
}

TEST(ElasticGrain, BalancesForcesAndAStiffGrainActsLikeARigidPunch) {
  const double a = 1e-3, h = a / 10;
  ProblemSetup punch = punch_setup(a, 0.0, h);
  ContactProblem rigid(punch);
  ASSERT_TRUE(rigid.run().converged);

  ProblemSetup s = punch;
  s.loading = Loading::grain;
  s.grain = MeshedRect::uniform(-a, h, 2 * a, 2 * a, 20, 20);
  s.grain_gap_m = h; // the grain's bottom starts one spacing above the block, like msdm
  s.grain_material = ElasticPlasticMaterial::elastic(1000 * kE, kNu);
  s.grain_guided = true;
  ContactProblem grain(s);
  const SolveReport rep = grain.run();
  ASSERT_TRUE(rep.converged);
  EXPECT_NEAR(rep.contact_force_N, s.force_N, 1e-8 * s.force_N);
  EXPECT_NEAR(rep.reaction_N, s.force_N, 1e-6 * s.force_N);
  const auto& g = grain.contact_nodes();
  const auto& r = rigid.contact_nodes();
  ASSERT_EQ(g.size(), r.size());
  double worst = 0;
  for (std::size_t k = 0; k < g.size(); ++k) {
    EXPECT_NEAR(g[k].x_m, r[k].x_m, 1e-12);
    if (std::abs(g[k].x_m) <= 0.7 * a)
      worst = std::max(worst, std::abs(g[k].force_N - r[k].force_N) / r[k].force_N);
  }
  std::printf("stiff grain vs rigid punch: worst nodal force difference %.4f\n", worst);
  EXPECT_LT(worst, 0.02);
}

TEST(CaseSetup, VonNeumannLatticeConstantsAreRefused) {
  msdm::CaseFile cf =
      msdm::read_case(std::string(MSDM_SOURCE_DIR) + "/cases/pressed_sand_von_neumann.toml");
  cf.pressed_sand.fem.constants = FemConstants::lattice;
  try {
    setup_from_case(cf.pressed_sand);
    FAIL() << "accepted";
  } catch (const msdm::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no shear stiffness"), std::string::npos) << e.what();
  }
}

TEST(CaseSetup, NodesSitOnTheLatticeSites) {
  const msdm::CaseFile cf =
      msdm::read_case(std::string(MSDM_SOURCE_DIR) + "/cases/pressed_sand.toml");
  const ProblemSetup s = setup_from_case(cf.pressed_sand);
  const auto sites = block_site_positions(cf.pressed_sand);
  EXPECT_DOUBLE_EQ(s.block.x0, sites.front()[0]);
  EXPECT_NEAR(s.block.x1(), sites.back()[0], 1e-15);
  EXPECT_NEAR(s.block.y1(), sites.back()[1], 1e-15);
  EXPECT_EQ(s.block.dx.size(), 99u);
  EXPECT_EQ(s.grain.dx.size(), 9u);
  EXPECT_NEAR(s.grain.y0 - s.block.y1(), cf.pressed_sand.lattice.l0_m, 1e-15);
}

} // namespace
} // namespace msdm::fem

namespace msdm::fem {
namespace {

// Contact half-width from the active set: midway between the last node in contact and the
// first one out, on the x >= 0 side.
double active_half_width(const std::vector<ContactNode>& nodes) {
  double last_in = 0, first_out = INFINITY;
  for (const ContactNode& n : nodes)
    if (n.x_m >= 0) {
      if (n.active)
        last_in = std::max(last_in, n.x_m);
      else if (n.x_m > last_in)
        first_out = std::min(first_out, n.x_m);
    }
  return 0.5 * (last_in + first_out);
}

// Kelly's indicator refines where the contact ends; each cycle halves the spacing there, and
// with it the error of the half-width found from the active set (at most half a spacing).
TEST(Adaptive, RefinementNearTheContactEdgeLocatesTheHertzHalfWidth) {
  const double R = 10e-3, F = 1e5;
  const double E_star = kE / (1 - kNu * kNu);
  const double a = std::sqrt(4 * F * R / (M_PI * E_star));
  auto solve = [&](unsigned cycles) {
    ProblemSetup s = punch_setup(a, R, a / 8);
    s.force_N = F;
    s.adaptive_cycles = cycles;
    ContactProblem prob(s);
    const SolveReport rep = prob.run();
    EXPECT_TRUE(rep.converged);
    EXPECT_NEAR(rep.contact_force_N, F, 1e-8 * F);
    return std::make_pair(active_half_width(prob.contact_nodes()) / a - 1, rep.n_dofs);
  };
  const auto [coarse, coarse_dofs] = solve(0);
  const auto [adapted, adapted_dofs] = solve(3);
  // The uniform mesh with the adapted mesh's finest spacing (a / 64), counted, not solved.
  const MeshedRect fine = punch_setup(a, R, a / 64).block;
  const std::size_t uniform_dofs = 2 * (fine.dx.size() + 1) * (fine.dy.size() + 1);
  std::printf("Hertz half-width error: %+.3f %% on the a/8 mesh (%zu dofs), %+.3f %% after 3 "
              "adaptive cycles (%zu dofs; uniform a/64: %zu dofs)\n",
              100 * coarse, coarse_dofs, 100 * adapted, adapted_dofs, uniform_dofs);
  EXPECT_LT(std::abs(adapted), 0.01);
  EXPECT_LT(std::abs(adapted), 0.25 * std::abs(coarse));
  EXPECT_LT(adapted_dofs, uniform_dofs / 2);
}

} // namespace
} // namespace msdm::fem
