// Run under mpirun -np 2 (CTest does): every problem is solved once by all ranks together and
// once by each rank alone (MPI_COMM_SELF); the fields must agree to solver tolerance, and
// every rank must evaluate every point of the shared solution.
#include "msdm/case_spec.hpp"
#include "msdm_fem/case_setup.hpp"
#include "msdm_fem/contact_problem.hpp"

#include <deal.II/base/mpi.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace {

using namespace msdm::fem;

struct Fields {
  SolveReport rep;
  std::vector<double> tr_eps;
  std::vector<dealii::Tensor<1, 2>> u;
  std::vector<ContactNode> contact;
  std::vector<CellSample> cells;
  std::vector<CellSample> at_points; // samples_at(at): stress and plastic state at the points
};

Fields solve(ProblemSetup s, MPI_Comm comm, const std::vector<dealii::Point<2>>& at) {
  s.comm = comm;
  ContactProblem p(s);
  Fields f;
  f.rep = p.run();
  f.tr_eps = p.volumetric_strain_at(at);
  f.u = p.displacement_at(at);
  f.contact = p.contact_nodes();
  f.cells = p.cell_samples();
  f.at_points = p.samples_at(at);
  return f;
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v)
    m = std::max(m, std::abs(x));
  return m;
}

// Largest difference relative to the largest value, for tr eps, u, contact forces and cell
// stresses.
void expect_same_fields(const Fields& a, const Fields& b, double tol) {
  ASSERT_EQ(a.tr_eps.size(), b.tr_eps.size());
  ASSERT_EQ(a.cells.size(), b.cells.size());
  std::vector<double> d, ux, dux;
  for (std::size_t k = 0; k < a.tr_eps.size(); ++k) {
    d.push_back(a.tr_eps[k] - b.tr_eps[k]);
    ux.push_back(a.u[k].norm());
    dux.push_back((a.u[k] - b.u[k]).norm());
  }
  EXPECT_LT(max_abs(d), tol * max_abs(a.tr_eps));
  EXPECT_LT(max_abs(dux), tol * max_abs(ux));
  ASSERT_EQ(a.contact.size(), b.contact.size());
  std::vector<double> fa, df;
  for (std::size_t k = 0; k < a.contact.size(); ++k) {
    EXPECT_EQ(a.contact[k].active, b.contact[k].active);
    fa.push_back(a.contact[k].force_N);
    df.push_back(a.contact[k].force_N - b.contact[k].force_N);
  }
  EXPECT_LT(max_abs(df), tol * max_abs(fa));
  ASSERT_EQ(a.cells.size(), b.cells.size());
  std::vector<double> sa, ds;
  for (std::size_t k = 0; k < a.cells.size(); ++k) {
    sa.push_back(a.cells[k].stress.norm());
    ds.push_back((a.cells[k].stress - b.cells[k].stress).norm());
  }
  EXPECT_LT(max_abs(ds), tol * max_abs(sa));
  // Point sampling: each point's stress comes from the rank owning its cell.
  ASSERT_EQ(a.at_points.size(), b.at_points.size());
  std::vector<double> pa, dp, aa, da;
  for (std::size_t k = 0; k < a.at_points.size(); ++k) {
    EXPECT_EQ(a.at_points[k].centre, b.at_points[k].centre);
    pa.push_back(a.at_points[k].stress.norm());
    dp.push_back((a.at_points[k].stress - b.at_points[k].stress).norm());
    aa.push_back(a.at_points[k].alpha);
    da.push_back(a.at_points[k].alpha - b.at_points[k].alpha);
  }
  EXPECT_GT(max_abs(pa), 0.0);
  EXPECT_LT(max_abs(dp), tol * max_abs(pa));
  EXPECT_LE(max_abs(da), tol * max_abs(aa));
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::printf("ranks vs serial, largest relative differences: tr eps %.2e, u %.2e, contact "
                "force %.2e, cell stress %.2e, stress at the points %.2e\n",
                max_abs(d) / max_abs(a.tr_eps), max_abs(dux) / max_abs(ux),
                max_abs(df) / max_abs(fa), max_abs(ds) / max_abs(sa), max_abs(dp) / max_abs(pa));
}

// A plastic aluminium-like block pressed by an elastic grain to about 3x its yield stress.
ProblemSetup plastic_grain(LinearSolver solver) {
  const double h = 1e-4;
  ProblemSetup s;
  s.plane = Plane::strain;
  s.block = MeshedRect::uniform(-30 * h, 0, 60 * h, 30 * h, 60, 30);
  s.block_material = ElasticPlasticMaterial::j2(70e9, 0.33, 100e6, 3.5e9);
  s.loading = Loading::grain;
  s.grain = MeshedRect::uniform(-5 * h, 31 * h, 10 * h, 10 * h, 10, 10);
  s.grain_material = ElasticPlasticMaterial::elastic(400e9, 0.2);
  s.grain_gap_m = h;
  s.force_N = 3 * 100e6 * 10 * h;
  s.load_steps = 3;
  s.linear_solver = solver;
  return s;
}

std::vector<dealii::Point<2>> grid_points(double x0, double x1, double y0, double y1, int n) {
  std::vector<dealii::Point<2>> at;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      at.emplace_back(x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * j / n);
  return at;
}

TEST(Parallel, RunsOnMoreThanOneRank) {
  EXPECT_GE(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 2u)
      << "run this test under mpirun -np 2";
}

TEST(Parallel, PressedSandCaseMatchesTheSerialSolve) {
  const msdm::PressedSandCase c =
      msdm::read_case(std::string(MSDM_SOURCE_DIR) + "/cases/pressed_sand.toml").pressed_sand;
  const ProblemSetup s = setup_from_case(c);
  const auto at = block_site_positions(c);
  const Fields all = solve(s, MPI_COMM_WORLD, at);
  const Fields one = solve(s, MPI_COMM_SELF, at);
  ASSERT_TRUE(all.rep.converged);
  EXPECT_EQ(all.rep.mpi_ranks, dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD));
  EXPECT_EQ(all.rep.n_dofs, one.rep.n_dofs);
  EXPECT_NEAR(all.rep.contact_force_N, c.force_N, 1e-9 * c.force_N);
  expect_same_fields(all, one, 1e-9);
}

TEST(Parallel, PlasticGrainWithAmgMatchesTheSerialSolve) {
  const ProblemSetup s = plastic_grain(LinearSolver::amg);
  const auto at = grid_points(-2e-3, 2e-3, 1e-3, 3e-3, 40);
  const Fields all = solve(s, MPI_COMM_WORLD, at);
  const Fields one = solve(s, MPI_COMM_SELF, at);
  ASSERT_TRUE(all.rep.converged);
  EXPECT_GT(all.rep.max_plastic_strain, 1e-3); // the test covers the return mapping
  EXPECT_GT(all.rep.linear_iterations, 0u);
  EXPECT_NEAR(all.rep.max_plastic_strain, one.rep.max_plastic_strain,
              1e-7 * one.rep.max_plastic_strain);
  expect_same_fields(all, one, 1e-7); // CG to 1e-13 of the residual, Newton to 1e-10
}

// samples_at at the cell centres gives back cell_samples() (stress and plastic state
// exactly), on every rank.
TEST(Parallel, SamplesAtCellCentresAreTheCellSamples) {
  ProblemSetup s = plastic_grain(LinearSolver::direct);
  s.comm = MPI_COMM_WORLD;
  ContactProblem p(s);
  ASSERT_TRUE(p.run().converged);
  const std::vector<CellSample> cells = p.cell_samples();
  std::vector<dealii::Point<2>> centres;
  for (std::size_t k = 0; k < cells.size(); k += 7)
    centres.push_back(cells[k].centre);
  const std::vector<CellSample> at = p.samples_at(centres);
  ASSERT_EQ(at.size(), centres.size());
  unsigned plastic = 0;
  for (std::size_t k = 0; k < at.size(); ++k) {
    const CellSample& c = cells[7 * k];
    EXPECT_EQ(at[k].centre, c.centre);
    EXPECT_EQ(at[k].material, c.material);
    EXPECT_EQ((at[k].stress - c.stress).norm(), 0.0);
    // The strain is recomputed from u at both call sites: equal up to the last bits (the
    // compiler may contract the two inlined loops differently).
    EXPECT_LE((at[k].strain - c.strain).norm(), 1e-14 * c.strain.norm());
    EXPECT_EQ(at[k].alpha, c.alpha);
    plastic += c.alpha > 0 ? 1 : 0;
  }
  EXPECT_GT(plastic, 0u);
}

TEST(Parallel, AdaptiveRefinementKeepsTheForcesBalancedAcrossRanks) {
  ProblemSetup s = plastic_grain(LinearSolver::direct);
  s.adaptive_cycles = 2;
  s.comm = MPI_COMM_WORLD;
  ContactProblem p(s);
  const SolveReport rep = p.run();
  ASSERT_TRUE(rep.converged);
  ASSERT_EQ(rep.cycles.size(), 3u);
  EXPECT_GT(rep.cycles[2].n_cells, rep.cycles[0].n_cells);
  const double F = s.force_N / s.thickness_m;
  EXPECT_NEAR(rep.contact_force_N, F, 1e-8 * F);
  EXPECT_NEAR(rep.reaction_N, F, 1e-8 * F);
}

} // namespace
