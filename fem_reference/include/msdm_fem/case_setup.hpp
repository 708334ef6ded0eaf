#pragma once
// The FEM problem a case file describes: the same block, grain and load as the MSDM run, with
// the mesh nodes on the lattice sites (refined by fem.refine), read from the same case file.

#include "msdm/case_spec.hpp"
#include "msdm_fem/contact_problem.hpp"

#include <vector>

namespace msdm::fem {

// Throws msdm::InputError for combinations the FEM cannot solve (e.g. lattice constants of
// the von Neumann stencil, which has no shear stiffness).
ProblemSetup setup_from_case(const PressedSandCase& c);

// The reference positions of the MSDM block sites, where the FEM fields are compared.
std::vector<dealii::Point<2>> block_site_positions(const PressedSandCase& c);

} // namespace msdm::fem
