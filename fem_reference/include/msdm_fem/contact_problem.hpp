#pragma once
// The FEM reference problem (issue 3, model.md section 2): a 2D elastoplastic block, fixed on
// its left, right and bottom edges, loaded on its free top edge by one of
//  - a traction patch (uniform or elliptical) over a given width;
//  - a rigid punch (flat of a given half-width, or a cylinder of radius R) under force control;
//  - an elastic grain: a second meshed body whose bottom nodes face block-top nodes at the same
//    x, pushed by equal nodal forces on its top nodes (the grain's top may be guided
//    horizontally, as MSDM's loading plate does).
// Contact is frictionless and unilateral, solved by a primal-dual active set on node pairs;
// material nonlinearity by Newton with the consistent tangent. Problem class in the style of
// deal.II's step-42 (setup, assemble, solve, output), written for 2D.
//
// Parallel: the mesh is replicated on every rank (a parallel::shared triangulation: 2D meshes
// of a few million cells fit easily) and partitioned by METIS; matrices and vectors are
// Trilinos MPI objects with each rank assembling its own cells. The solution, the internal
// forces and the projected strain are then made available on every rank, so contact pairs
// whose nodes live on different ranks, point evaluation and output need no further
// communication, and every rank holds the same active set.

#include "msdm_fem/constitutive.hpp"
#include "msdm_fem/problem_setup.hpp"

#include <deal.II/base/mpi.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <memory>
#include <string>
#include <vector>

namespace msdm::fem {

// One solve of an adaptive sequence (the last one is the result).
struct CycleReport {
  std::size_t n_dofs = 0, n_cells = 0;
  unsigned newton_iterations = 0, linear_iterations = 0;
  double contact_force_N = 0.0;
  double seconds = 0.0;
};

// Wall time of this rank by phase, all cycles (the total also holds locating the MSDM sites
// and the contact bookkeeping).
struct PhaseSeconds {
  double setup = 0.0;        // mesh refinement, dofs, constraints, sparsity, matrix allocation
  double assembly = 0.0;     // tangent and residual (stress updates included)
  double linear_solve = 0.0; // MUMPS or CG + AMG, preconditioner set-up included
  double projection = 0.0;   // L2 projection of tr(eps)
};

struct SolveReport {
  bool converged = false;
  unsigned newton_iterations = 0;
  unsigned active_set_iterations = 0;
  unsigned linear_solves = 0;
  unsigned linear_iterations = 0; // CG iterations, all solves (0 for the direct solver)
  double relative_residual = 0.0;
  std::size_t n_dofs = 0, n_cells = 0;
  std::size_t active_contacts = 0, candidate_contacts = 0;
  double contact_force_N = 0.0; // sum of contact forces (times thickness)
  double reaction_N = 0.0;      // vertical reaction of the fixed boundary (times thickness)
  double max_plastic_strain = 0.0;
  double seconds = 0.0;
  PhaseSeconds phases;
  std::string linear_solver;
  unsigned mpi_ranks = 1;
  std::vector<CycleReport> cycles; // one per solve (1 + adaptive_cycles)
};

struct ContactNode {
  double x_m = 0.0;
  double force_N = 0.0; // compressive positive, times thickness
  double gap_m = 0.0;
  bool active = false;
  // Contact pressure, lumped: the force over the node's share of the contact line (half the
  // distance to each neighbouring candidate) and the thickness.
  double pressure_Pa = 0.0;
};

struct CellSample {
  dealii::Point<2> centre;
  dealii::SymmetricTensor<2, 2> stress; // average over the cell's quadrature points
  dealii::SymmetricTensor<2, 2> strain; // in-plane small strain, cell average
  double tr_eps = 0.0;                  // in-plane trace of the strain, cell average
  double alpha = 0.0;                   // equivalent plastic strain, cell average
  unsigned material = 0;                // 0 block, 1 grain
};

class ContactProblem {
public:
  explicit ContactProblem(const ProblemSetup& setup);
  ~ContactProblem();
  SolveReport run();

  // After run(): in-plane volumetric strain tr(eps) projected (L2) onto the continuous FE
  // space and evaluated at arbitrary points, and the displacement there. Every rank holds the
  // whole field, so any rank evaluates any point (no communication).
  std::vector<double> volumetric_strain_at(const std::vector<dealii::Point<2>>& points) const;
  std::vector<dealii::Tensor<1, 2>>
  displacement_at(const std::vector<dealii::Point<2>>& points) const;
  const std::vector<ContactNode>& contact_nodes() const;
  // Collective (every rank must call): each rank computes its own cells, all get all.
  std::vector<CellSample> cell_samples() const;
  // Collective: the cell fields (stress, strain, tr eps and equivalent plastic strain, cell
  // averages) of the active cell holding each point, centre = that cell's centre. Stress and
  // plastic state live on the owning rank only, so each rank fills its points and all get all.
  std::vector<CellSample> samples_at(const std::vector<dealii::Point<2>>& points) const;
  // Collective; the first rank writes the whole mesh into one file.
  void write_vtu(const std::string& path) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace msdm::fem
