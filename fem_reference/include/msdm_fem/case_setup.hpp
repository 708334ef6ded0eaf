#pragma once
// The FEM problem a case file describes: the same block, grain and load as the MSDM run, with
// the mesh nodes on the lattice sites (refined by fem.refine), read from the same case file.

#include "msdm/case_spec.hpp"
#include "msdm/g65_case.hpp"
#include "msdm_fem/contact_problem.hpp"

#include <vector>

namespace msdm::fem {

// fem.constants = "lattice" on a lattice with no shear stiffness (the von Neumann stencil): no
// continuum has its constants. A suite skips that comparison (with a note) on this type.
class NoContinuumForLattice : public InputError {
public:
  using InputError::InputError;
};

// Throws msdm::InputError for combinations the FEM cannot solve (NoContinuumForLattice for the
// lattice constants of a lattice without shear stiffness).
ProblemSetup setup_from_case(const PressedSandCase& c);

// The static counterpart of a rubber-wheel (g65, physical preset) case: its specimen as the
// block and one of its sand grains, centred and guided, pressed by force_N (the wheel's load
// on a grain at some position in the contact). Throws msdm::InputError for the thesis preset
// and for a specimen width in which a grain cannot sit centred on the sites.
PressedSandCase static_counterpart(const G65Case& g, double force_N);

// The reference positions of the MSDM block sites, where the FEM fields are compared.
std::vector<dealii::Point<2>> block_site_positions(const PressedSandCase& c);

} // namespace msdm::fem
