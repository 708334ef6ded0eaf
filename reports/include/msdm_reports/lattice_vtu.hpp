#pragma once
// The lattice as one VTK unstructured grid (.vtu) that ParaView opens:
// - points: sites at their reference positions, with point data displacement (apply "Warp By
//   Vector" to see the deformed shape), tr_eps, det_F_minus_1, phase, body, fixed, active (0 once
//   a site was removed as wear), site_id (the lattice index, as in the movie frames);
// - cells of kind 0: lattice squares (VTK_QUAD) with cell_volumetric_strain (area change; NaN
//   where an edge bond is not intact, since a square of broken bonds has no area strain);
// - cells of kind 1: bonds (VTK_LINE) with bond_failed (0/1: failed by the bond law), bond_cut
//   (0/1: cut when a worn piece was taken out; a bond is intact, failed or cut), bond_kind (the
//   phase of a bond inside one phase, -1 for a bond between two phases: the matrix-particle
//   interface; -2 on lattice squares), bond_plastic_strain and bond_force_N;
// - field data phase_names: phase index -> material.
// Arrays that do not apply to a cell kind hold NaN (or -1 for integers); threshold on 'kind'
// to see one of them.

#include "msdm/lattice.hpp"
#include "msdm/strain.hpp"

#include <filesystem>

namespace msdm::reports {

void write_lattice_vtu(const std::filesystem::path& path, const Lattice& lat,
                       const SiteStrain& site, const CellStrain& cells);

} // namespace msdm::reports
