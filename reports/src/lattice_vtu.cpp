#include "msdm_reports/lattice_vtu.hpp"

#include "msdm_reports/atomic_file.hpp"
#include "msdm_reports/vtu_schema.hpp"
#include "write_grid.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

namespace msdm::reports {

namespace {
// An array as declared in vtu_schema.cpp (name and components), n tuples.
template <class A> vtkSmartPointer<A> named(const char* name, vtkIdType n) {
  auto a = vtkSmartPointer<A>::New();
  a->SetName(name);
  a->SetNumberOfComponents(declared_array(lattice_vtu_arrays(), name).components);
  a->SetNumberOfTuples(n);
  return a;
}
} // namespace

void write_lattice_vtu(const std::filesystem::path& path, const Lattice& lat,
                       const SiteStrain& site, const CellStrain& cells) {
  const vtkIdType n = vtkIdType(lat.size());
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  auto disp = named<vtkDoubleArray>("displacement", n);
  auto tr = named<vtkDoubleArray>("tr_eps", n);
  auto det = named<vtkDoubleArray>("det_F_minus_1", n);
  auto phase = named<vtkIntArray>("phase", n);
  auto body = named<vtkIntArray>("body", n);
  auto fixed = named<vtkIntArray>("fixed", n);
  auto active = named<vtkIntArray>("active", n);
  auto site_id = named<vtkIntArray>("site_id", n); // as in the movie frames
  for (vtkIdType s = 0; s < n; ++s) {
    site_id->SetValue(s, int(s));
    points->SetPoint(s, lat.X[s], lat.Y[s], 0.0);
    disp->SetTuple3(s, lat.x[s] - lat.X[s], lat.y[s] - lat.Y[s], 0.0);
    tr->SetValue(s, site.tr_eps[s]);
    det->SetValue(s, site.det_F_minus_1[s]);
    phase->SetValue(s, lat.phase[s]);
    body->SetValue(s, lat.body[s]);
    fixed->SetValue(s, lat.fix[s]);
    active->SetValue(s, lat.active[s]);
  }
  grid->SetPoints(points);
  for (auto a : {vtkDataArray::SafeDownCast(disp), vtkDataArray::SafeDownCast(tr),
                 vtkDataArray::SafeDownCast(det), vtkDataArray::SafeDownCast(phase),
                 vtkDataArray::SafeDownCast(body), vtkDataArray::SafeDownCast(fixed),
                 vtkDataArray::SafeDownCast(active), vtkDataArray::SafeDownCast(site_id)})
    grid->GetPointData()->AddArray(a);
  // Phase index -> material name, so that 'phase' and 'bond_kind' read as materials.
  auto names = vtkSmartPointer<vtkStringArray>::New();
  names->SetName(declared_array(lattice_vtu_arrays(), "phase_names").name.data());
  for (const Material& m : lat.phases)
    names->InsertNextValue(m.name);
  grid->GetFieldData()->AddArray(names);
  grid->GetPointData()->SetActiveScalars("tr_eps");
  grid->GetPointData()->SetActiveVectors("displacement");

  // Cells first (quads), then bonds (lines).
  const int nown = lat.nown();
  const int ndir = lat.ndir();
  std::vector<std::pair<vtkIdType, vtkIdType>> bonds;
  std::vector<std::size_t> bond_ids;
  for (std::size_t p = 0; p < lat.size(); ++p)
    for (int slot = 0; slot < nown; ++slot) {
      const std::size_t b = lat.bond(p, slot);
      // A periodic body's seam bonds would be lines across it: not drawn.
      if (!(lat.bond_flags[b] & kBondPresent) || (lat.bond_flags[b] & kBondSeam))
        continue;
      bonds.emplace_back(vtkIdType(p), lat.neighbour[p * ndir + kSlotDirection[slot]]);
      bond_ids.push_back(b);
    }
  const vtkIdType nq = vtkIdType(cells.corners.size());
  const vtkIdType nb = vtkIdType(bonds.size());
  grid->Allocate(nq + nb);
  for (const auto& c : cells.corners) {
    const vtkIdType ids[4] = {vtkIdType(c[0]), vtkIdType(c[1]), vtkIdType(c[2]), vtkIdType(c[3])};
    grid->InsertNextCell(VTK_QUAD, 4, ids);
  }
  for (const auto& [a, b] : bonds) {
    const vtkIdType ids[2] = {a, b};
    grid->InsertNextCell(VTK_LINE, 2, ids);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto kind = named<vtkUnsignedCharArray>("kind", nq + nb);
  auto cell_eps = named<vtkDoubleArray>("cell_volumetric_strain", nq + nb);
  auto cut = named<vtkIntArray>("bond_cut", nq + nb);
  auto plastic = named<vtkDoubleArray>("bond_plastic_strain", nq + nb);
  auto force = named<vtkDoubleArray>("bond_force_N", nq + nb);
  auto failed = named<vtkIntArray>("bond_failed", nq + nb);
  auto bkind = named<vtkIntArray>("bond_kind", nq + nb);
  for (vtkIdType c = 0; c < nq; ++c) {
    kind->SetValue(c, 0);
    cell_eps->SetValue(c, cells.area_change[c]);
    cut->SetValue(c, -1);
    plastic->SetValue(c, nan);
    force->SetValue(c, nan);
    failed->SetValue(c, -1);
    bkind->SetValue(c, -2);
  }
  for (vtkIdType k = 0; k < nb; ++k) {
    const std::size_t b = bond_ids[k];
    const BondParams& bp = lat.bond_classes[lat.bond_class[b]];
    const std::size_t p = std::size_t(bonds[k].first), q = std::size_t(bonds[k].second);
    const double l = std::hypot(lat.x[q] - lat.x[p], lat.y[q] - lat.y[p]);
    kind->SetValue(nq + k, 1);
    cell_eps->SetValue(nq + k, nan);
    // Each bond is intact, failed (by the bond law) or cut (taken out with a worn piece).
    cut->SetValue(nq + k, (lat.bond_flags[b] & kBondRemoved) ? 1 : 0);
    plastic->SetValue(nq + k, lat.alpha_m[b] / bp.L_m);
    force->SetValue(nq + k, lat.coef[b] * l);
    // Failed by the bond law, not cut when a worn piece was taken out.
    const std::uint8_t f = lat.bond_flags[b];
    failed->SetValue(nq + k, (f & kBondBroken) && !(f & kBondRemoved) ? 1 : 0);
    bkind->SetValue(nq + k, lat.phase[p] == lat.phase[q] ? int(lat.phase[p]) : -1);
  }
  for (auto a : {vtkDataArray::SafeDownCast(kind), vtkDataArray::SafeDownCast(cell_eps),
                 vtkDataArray::SafeDownCast(cut), vtkDataArray::SafeDownCast(plastic),
                 vtkDataArray::SafeDownCast(force), vtkDataArray::SafeDownCast(failed),
                 vtkDataArray::SafeDownCast(bkind)})
    grid->GetCellData()->AddArray(a);

  write_grid(path, grid);
}

} // namespace msdm::reports
