#pragma once
// Volumetric strain fields (model.md section 2).
//
// Per site: a least-squares deformation gradient over the site's intact bonds,
// F = (sum x_b X_b^T)(sum X_b X_b^T)^-1, reported as the small-strain tr(sym(F) - I) and as
// det F - 1. A site whose intact bonds do not span the plane gets NaN (ParaView shows it as
// missing). Per lattice cell: the area change of the quadrilateral of its four sites, NaN when
// one of its four edge bonds is not intact.

#include "msdm/lattice.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace msdm {

struct SiteStrain {
  std::vector<double> tr_eps; // tr(sym(F) - I)
  std::vector<double> det_F_minus_1;
};
SiteStrain site_volumetric_strain(const Lattice& lat);

struct CellStrain {
  std::vector<std::array<std::size_t, 4>> corners; // counter-clockwise sites
  std::vector<double> area_change;                 // A / A0 - 1
};
CellStrain cell_volumetric_strain(const Lattice& lat);

} // namespace msdm
