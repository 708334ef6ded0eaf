#pragma once
// The pressed-sand problem (model.md section 2, thesis figure 3-4): a metal block, fixed on
// its left, right and bottom edges, and a square sand grain centred on its top edge, pushed
// down by a force spread evenly over the grain's top row, touching the block only by
// contact. Frictionless contact leaves the grain free to slide sideways (an unstable mode
// under compression), so by default the loading plate guides the top row horizontally; the
// FEM reference applies the same constraint.

#include "msdm/case_spec.hpp"
#include "msdm/integrator.hpp"
#include "msdm/relaxation.hpp"
#include "msdm/strain.hpp"

#include <vector>

namespace msdm {

struct PressedSandProblem {
  Lattice lattice;
  std::vector<PointLoad> loads;
  StableStep limit;
  static constexpr std::size_t kBlock = 0, kGrain = 1;
};

// Builds the lattice and loads; throws InputError when solver.dt_s exceeds the stable step.
PressedSandProblem build_pressed_sand(const PressedSandCase& c);

struct PressedSandResult {
  RelaxationResult relaxation;
  SiteStrain site_strain;
  CellStrain cell_strain;
  double reaction_N = 0.0; // vertical reaction of the block's fixed sites
  double min_tr_eps = 0.0; // most compressive site strain in the block
  std::size_t min_tr_eps_site = 0;
  double max_tr_eps = 0.0;
  std::size_t yielded_bonds = 0; // bonds with plastic stretch
};

PressedSandResult solve_pressed_sand(PressedSandProblem& prob, const PressedSandCase& c,
                                     const RelaxationProgress& progress = {});

} // namespace msdm
