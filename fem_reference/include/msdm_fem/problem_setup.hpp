#pragma once
// What the FEM reference solves (ContactProblem, contact_problem.hpp): the block, its material,
// the loading kind with its parameters, and the solver's settings. Plain data, so the loading
// kinds (fem_reference/src/top_loading.hpp) and the driver both depend on it and on nothing of
// each other's.

#include "msdm_fem/constitutive.hpp"

#include <deal.II/base/mpi.h>

#include <vector>

namespace msdm::fem {

// An axis-aligned rectangle meshed with the given cell widths (graded meshes allowed).
struct MeshedRect {
  double x0 = 0, y0 = 0;
  std::vector<double> dx, dy; // cell widths, left to right and bottom to top (m)
  double x1() const;
  double y1() const;
  static MeshedRect uniform(double x0, double y0, double width, double height, unsigned nx,
                            unsigned ny);
};

enum class Loading { patch, punch, grain };
enum class LinearSolver { automatic, direct, amg }; // automatic: AMG above 200 000 dofs

struct ProblemSetup {
  Plane plane = Plane::stress;
  unsigned degree = 1;
  double thickness_m = 1.0; // loads are divided by it: the 2D problem is per unit thickness
  MeshedRect block;
  ElasticPlasticMaterial block_material;
  Loading loading = Loading::patch;
  double force_N = 0.0; // total downward force
  double centre_x_m = 0.0;
  // Patch: traction over |x - centre| <= half_width.
  double half_width_m = 0.0;
  bool elliptical = false;
  // Punch: flat of half_width_m when radius_m == 0, else a cylinder (profile x^2 / 2R) that
  // may touch the top within half_width_m of the centre (everywhere when 0).
  double radius_m = 0.0;
  // Grain.
  MeshedRect grain;
  ElasticPlasticMaterial grain_material;
  double grain_gap_m = 0.0; // initial distance at which grain and block touch (MSDM: l0)
  bool grain_guided = true;
  // Solver.
  unsigned load_steps = 1;
  double newton_tolerance = 1e-10;
  unsigned max_newton_iterations = 50;
  unsigned max_active_set_iterations = 50;
  LinearSolver linear_solver = LinearSolver::automatic;
  // Adaptive refinement: after each solve, the given fraction of cells with the largest Kelly
  // indicator (jumps of the displacement gradient, largest at the contact) is refined, the
  // cells facing them across the grain-block interface with them so the interface nodes still
  // match, and the problem is solved again from the unloaded state.
  unsigned adaptive_cycles = 0;
  double adaptive_fraction = 0.2;
  // Ranks that share this problem (MPI_COMM_SELF: this process alone).
  MPI_Comm comm = MPI_COMM_SELF;
};

} // namespace msdm::fem
