#include "msdm_reports/frame_vtu.hpp"

#include "msdm_reports/atomic_file.hpp"
#include "msdm_reports/vtu_schema.hpp"
#include "write_grid.hpp"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

namespace msdm::reports {

void write_frame_vtu(const std::filesystem::path& path, const Lattice& lat) {
  std::vector<vtkIdType> id(lat.size(), -1);
  vtkIdType n = 0;
  for (std::size_t s = 0; s < lat.size(); ++s)
    if (lat.active[s])
      id[s] = n++;
  // Over a periodic specimen the grains move on past its seam: each is drawn at its image over
  // the specimen (a grain across the seam in two pieces).
  double period_left = 0.0;
  for (const Body& b : lat.bodies)
    if (b.periodic_x)
      period_left = (b.i0 - 0.5) * lat.spec.l0_m;
  const double P = lat.period_x_m;
  auto drawn_x = [&](std::size_t s) {
    if (!(P > 0.0) || lat.bodies[lat.body[s]].periodic_x)
      return lat.x[s];
    return lat.x[s] - P * std::floor((lat.x[s] - period_left) / P);
  };
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  // An array as declared in vtu_schema.cpp (name and components).
  auto make = [](auto arr, const char* name, vtkIdType count) {
    arr->SetName(name);
    arr->SetNumberOfComponents(declared_array(frame_vtu_arrays(), name).components);
    arr->SetNumberOfTuples(count);
    return arr;
  };
  // The site's index in the lattice, the same in every frame and in final.vtu: worn sites drop
  // out of later frames, so a point's position in a frame is not an identity (ParaView and OVITO
  // track particles by such an id).
  auto site_id = make(vtkSmartPointer<vtkIntArray>::New(), "site_id", n);
  auto body = make(vtkSmartPointer<vtkIntArray>::New(), "body", n);
  auto phase = make(vtkSmartPointer<vtkIntArray>::New(), "phase", n);
  auto vel = make(vtkSmartPointer<vtkDoubleArray>::New(), "velocity_m_s", n);
  auto speed = make(vtkSmartPointer<vtkDoubleArray>::New(), "speed_m_s", n);
  for (std::size_t s = 0; s < lat.size(); ++s) {
    if (id[s] < 0)
      continue;
    points->SetPoint(id[s], drawn_x(s), lat.y[s], 0.0);
    site_id->SetValue(id[s], int(s));
    body->SetValue(id[s], lat.body[s]);
    phase->SetValue(id[s], lat.phase[s]);
    vel->SetTuple3(id[s], lat.vx[s], lat.vy[s], 0.0);
    speed->SetValue(id[s], std::hypot(lat.vx[s], lat.vy[s]));
  }
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(points);
  grid->GetPointData()->AddArray(site_id);
  grid->GetPointData()->AddArray(body);
  grid->GetPointData()->AddArray(phase);
  grid->GetPointData()->AddArray(vel);
  grid->GetPointData()->AddArray(speed);
  grid->GetPointData()->SetActiveScalars("body");

  std::vector<int> failed, cut;
  std::vector<double> plastic;
  const int nown = lat.nown(), ndir = lat.ndir();
  for (std::size_t p = 0; p < lat.size(); ++p)
    for (int slot = 0; slot < nown; ++slot) {
      const std::size_t b = lat.bond(p, slot);
      // A seam bond, or a grain's bond drawn across the seam, would be a line over the window.
      if (!(lat.bond_flags[b] & kBondPresent) || (lat.bond_flags[b] & kBondSeam) || id[p] < 0)
        continue;
      const std::size_t q = std::size_t(lat.neighbour[p * ndir + kSlotDirection[slot]]);
      if (id[q] < 0 || (P > 0.0 && std::abs(drawn_x(q) - drawn_x(p)) > 0.5 * P))
        continue;
      const vtkIdType ids[2] = {id[p], id[q]};
      grid->InsertNextCell(VTK_LINE, 2, ids);
      const std::uint8_t f = lat.bond_flags[b];
      failed.push_back((f & kBondBroken) && !(f & kBondRemoved) ? 1 : 0);
      cut.push_back((f & kBondRemoved) ? 1 : 0);
      plastic.push_back(lat.alpha_m[b] / lat.bond_classes[lat.bond_class[b]].L_m);
    }
  const vtkIdType nb = vtkIdType(failed.size());
  auto fa = make(vtkSmartPointer<vtkIntArray>::New(), "bond_failed", nb);
  auto cu = make(vtkSmartPointer<vtkIntArray>::New(), "bond_cut", nb);
  auto pl = make(vtkSmartPointer<vtkDoubleArray>::New(), "bond_plastic_strain", nb);
  for (vtkIdType k = 0; k < nb; ++k) {
    fa->SetValue(k, failed[std::size_t(k)]);
    cu->SetValue(k, cut[std::size_t(k)]);
    pl->SetValue(k, plastic[std::size_t(k)]);
  }
  grid->GetCellData()->AddArray(fa);
  grid->GetCellData()->AddArray(cu);
  grid->GetCellData()->AddArray(pl);

  write_grid(path, grid);
}

void write_pvd(const std::filesystem::path& path,
               const std::vector<std::pair<double, std::string>>& frames) {
  std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n"
                    "  <Collection>\n";
  for (const auto& [t, file] : frames)
    xml += fmt::format("    <DataSet timestep=\"{:.9g}\" part=\"0\" file=\"{}\"/>\n", t, file);
  xml += "  </Collection>\n</VTKFile>\n";
  write_text_atomically(path, xml);
}

} // namespace msdm::reports
