// A composite specimen after abrasion, written as the run's final.vtu and read back with VTK's
// reader: the phases and the failed bonds by kind (matrix, particle, interface) in the file are
// the ones the run counted, failed and cut bonds are told apart, strains are NaN exactly where
// bonds cannot carry one, and site ids follow the sites into a movie frame.

#include "msdm/abrasion.hpp"
#include "msdm/g65_case.hpp"
#include "msdm/strain.hpp"
#include "msdm_reports/frame_vtu.hpp"
#include "msdm_reports/lattice_vtu.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <vtkCell.h>
#include <vtkCellData.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

namespace msdm {
namespace {

vtkSmartPointer<vtkUnstructuredGrid> read_vtu(const std::filesystem::path& file) {
  auto reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
  reader->SetFileName(file.string().c_str());
  reader->Update();
  return reader->GetOutput();
}

TEST(FinalVtu, CompositePhasesAndFailedBondsByKind) {
  const auto dir = std::filesystem::temp_directory_path() / "msdm_frame_vtu_test";
  std::filesystem::create_directories(dir);
  const auto toml = dir / "composite.toml";
  std::ofstream(toml) << "problem = \"g65\"\nmaterials = \"" MSDM_SOURCE_DIR
                         "/cases/materials.toml\"\n[lattice]\nstencil = \"moore\"\n"
                         "plane = \"strain\"\nspacing_m = 100e-6\n[specimen]\n"
                         "material = \"Al_matrix\"\nnx = 30\nny = 14\nreinforcement = \"SiC\"\n"
                         "reinforcement_fraction = 0.2\nreinforcement_sites = 2\n"
                         "interface_strength_Pa = 100e6\n[sand]\nmaterial = \"SiC\"\n"
                         "grains = 2\n[wheel]\nload_N = 130.0\n";
  const G65Case c = read_g65_case(toml.string()).runs.front().c;
  AbrasionSim sim(c);
  ASSERT_TRUE(sim.run({}));
  const AbrasionTotals t = sim.totals();
  ASSERT_GT(t.failed_interface_bonds, 0u) << "a weak interface should fail somewhere";

  const auto vtu = dir / "final.vtu";
  const Lattice& lat = sim.lattice();
  reports::write_lattice_vtu(vtu, lat, site_volumetric_strain(lat), cell_volumetric_strain(lat));
  vtkSmartPointer<vtkUnstructuredGrid> g = read_vtu(vtu);
  auto* names = vtkStringArray::SafeDownCast(g->GetFieldData()->GetAbstractArray("phase_names"));
  ASSERT_NE(names, nullptr);
  ASSERT_EQ(names->GetNumberOfValues(), vtkIdType(sim.lattice().phases.size()));
  EXPECT_EQ(names->GetValue(0), "Al_matrix");
  EXPECT_EQ(names->GetValue(2), "SiC");
  ASSERT_NE(g->GetPointData()->GetArray("phase"), nullptr);
  ASSERT_NE(g->GetPointData()->GetArray("active"), nullptr);

  auto* broken = vtkIntArray::SafeDownCast(g->GetCellData()->GetArray("bond_failed"));
  auto* kind = vtkIntArray::SafeDownCast(g->GetCellData()->GetArray("bond_kind"));
  ASSERT_NE(broken, nullptr);
  ASSERT_NE(kind, nullptr);
  // Phases: 0 matrix, 1 sand (its own body), 2 particles; -1 marks an interface bond.
  std::size_t matrix = 0, particle = 0, interface = 0, sand = 0;
  for (vtkIdType k = 0; k < broken->GetNumberOfValues(); ++k) {
    if (broken->GetValue(k) != 1) // 0 intact or cut, -1 a lattice square
      continue;
    const int kd = kind->GetValue(k);
    (kd == -1 ? interface : kd == 0 ? matrix : kd == 2 ? particle : sand) += 1;
  }
  EXPECT_EQ(interface, t.failed_interface_bonds);
  EXPECT_EQ(matrix, t.failed_matrix_bonds);
  EXPECT_EQ(particle, t.failed_particle_bonds);
  EXPECT_GT(sand, 0u) << "the grains' own failures (sand damage) are in the file too";

  // A bond is intact, failed or cut, never two of them; the cut ones are those taken out with
  // the worn pieces.
  auto* cut = vtkIntArray::SafeDownCast(g->GetCellData()->GetArray("bond_cut"));
  ASSERT_NE(cut, nullptr);
  std::size_t cut_in_file = 0, cut_in_lattice = 0;
  for (vtkIdType k = 0; k < cut->GetNumberOfValues(); ++k) {
    EXPECT_FALSE(cut->GetValue(k) == 1 && broken->GetValue(k) == 1) << "bond cell " << k;
    cut_in_file += cut->GetValue(k) == 1;
  }
  for (std::size_t b = 0; b < lat.bond_flags.size(); ++b)
    cut_in_lattice += (lat.bond_flags[b] & kBondPresent) && (lat.bond_flags[b] & kBondRemoved);
  EXPECT_GT(cut_in_file, 0u) << "the run wore pieces away";
  EXPECT_EQ(cut_in_file, cut_in_lattice);

  // Strains only where the bonds can carry one: NaN at worn sites and on squares with a broken
  // edge, finite (and small) elsewhere.
  auto* active = vtkDataArray::SafeDownCast(g->GetPointData()->GetArray("active"));
  auto* tr = vtkDataArray::SafeDownCast(g->GetPointData()->GetArray("tr_eps"));
  auto* cell = vtkDataArray::SafeDownCast(g->GetCellData()->GetArray("cell_volumetric_strain"));
  auto* kinds = vtkDataArray::SafeDownCast(g->GetCellData()->GetArray("kind"));
  ASSERT_NE(tr, nullptr);
  ASSERT_NE(cell, nullptr);
  std::size_t worn = 0, finite_sites = 0;
  for (vtkIdType p = 0; p < tr->GetNumberOfTuples(); ++p) {
    if (active->GetTuple1(p) == 0) {
      EXPECT_TRUE(std::isnan(tr->GetTuple1(p))) << "worn site " << p;
      ++worn;
    } else
      finite_sites += std::isfinite(tr->GetTuple1(p));
  }
  EXPECT_GT(worn, 0u);
  EXPECT_GT(finite_sites, lat.size() / 2);
  // Each square NaN exactly when one of its four edges (bond lines in the file) failed or was
  // cut.
  std::map<std::pair<vtkIdType, vtkIdType>, vtkIdType> line_of;
  for (vtkIdType k = 0; k < g->GetNumberOfCells(); ++k)
    if (kinds->GetTuple1(k) == 1) {
      const vtkIdType a = g->GetCell(k)->GetPointId(0), b = g->GetCell(k)->GetPointId(1);
      line_of[{std::min(a, b), std::max(a, b)}] = k;
    }
  std::size_t nan_cells = 0, braced_cells = 0;
  double max_abs = 0.0;
  for (vtkIdType q = 0; q < cell->GetNumberOfTuples(); ++q) {
    if (kinds->GetTuple1(q) != 0)
      continue;
    bool intact = true;
    for (int e = 0; e < 4; ++e) {
      const vtkIdType a = g->GetCell(q)->GetPointId(e), b = g->GetCell(q)->GetPointId((e + 1) % 4);
      const vtkIdType line = line_of.at({std::min(a, b), std::max(a, b)});
      intact = intact && broken->GetValue(line) == 0 && cut->GetValue(line) == 0;
    }
    // A square whose diagonals failed is a mechanism: its edges can fold it flat (a hard grain
    // held by the rubber's friction does so at this load: area strain -1.84 with all four
    // edges whole), and its area strain is then true but not small.
    bool braced = intact;
    for (int e = 0; e < 2; ++e) {
      const vtkIdType a = g->GetCell(q)->GetPointId(e), b = g->GetCell(q)->GetPointId(e + 2);
      const auto line = line_of.find({std::min(a, b), std::max(a, b)});
      braced = braced && line != line_of.end() && broken->GetValue(line->second) == 0 &&
               cut->GetValue(line->second) == 0;
    }
    const double v = cell->GetTuple1(q);
    EXPECT_EQ(std::isnan(v), !intact) << "square " << q;
    if (std::isnan(v))
      ++nan_cells;
    else if (braced) {
      ++braced_cells;
      max_abs = std::max(max_abs, std::abs(v));
    }
  }
  EXPECT_GT(nan_cells, 0u);
  EXPECT_GT(braced_cells, 0u);
  EXPECT_LT(max_abs, 0.5) << "a square with every bond whole keeps a small area strain";

  // Site ids: final.vtu's are the lattice indices; a movie frame holds the active sites only,
  // each with its lattice index and at that site's current position.
  auto* ids = vtkDataArray::SafeDownCast(g->GetPointData()->GetArray("site_id"));
  ASSERT_NE(ids, nullptr);
  for (vtkIdType p = 0; p < ids->GetNumberOfTuples(); ++p)
    ASSERT_EQ(ids->GetTuple1(p), double(p));
  const auto frame = dir / "frame.vtu";
  reports::write_frame_vtu(frame, lat);
  vtkSmartPointer<vtkUnstructuredGrid> fg = read_vtu(frame);
  auto* fids = vtkDataArray::SafeDownCast(fg->GetPointData()->GetArray("site_id"));
  ASSERT_NE(fids, nullptr);
  std::vector<std::size_t> active_sites;
  for (std::size_t s = 0; s < lat.size(); ++s)
    if (lat.active[s])
      active_sites.push_back(s);
  ASSERT_EQ(std::size_t(fids->GetNumberOfTuples()), active_sites.size());
  ASSERT_LT(active_sites.size(), lat.size()) << "some sites were worn away";
  for (vtkIdType p = 0; p < fids->GetNumberOfTuples(); ++p) {
    const std::size_t s = std::size_t(fids->GetTuple1(p));
    ASSERT_EQ(s, active_sites[std::size_t(p)]);
    double xyz[3];
    fg->GetPoint(p, xyz);
    ASSERT_EQ(xyz[0], lat.x[s]);
    ASSERT_EQ(xyz[1], lat.y[s]);
  }
}

// Over a periodic specimen a movie frame draws the grain at its image over the specimen, even
// after it has travelled periods away, and draws no line across the window: no seam bond, and
// no grain bond split by the seam.
TEST(FrameVtu, PeriodicSpecimenDrawsTheGrainOverIt) {
  const auto dir = std::filesystem::temp_directory_path() / "msdm_frame_vtu_periodic";
  std::filesystem::create_directories(dir);
  const auto toml = dir / "periodic.toml";
  std::ofstream(toml) << "problem = \"g65\"\nmaterials = \"" MSDM_SOURCE_DIR
                         "/cases/materials.toml\"\n[lattice]\nstencil = \"moore\"\n"
                         "plane = \"strain\"\nspacing_m = 100e-6\n[specimen]\n"
                         "material = \"Al6061\"\nnx = 24\nny = 12\nsides = \"periodic\"\n"
                         "[sand]\ngrains = 1\n[wheel]\nload_N = 20.0\n";
  const G65Case c = read_g65_case(toml.string()).runs.front().c;
  AbrasionSim sim(c);
  auto& lat = const_cast<Lattice&>(sim.lattice()); // the test's way in
  const Body& sp = lat.bodies[AbrasionSim::kSpecimen];
  const Body& g = lat.bodies[AbrasionSim::kGrain];
  const double l0 = c.lattice.l0_m, P = lat.period_x_m;
  const double left = (sp.i0 - 0.5) * l0;
  // The grain, active, three periods and a bit to the right: its middle column over the seam.
  for (std::size_t s = g.first_site; s < g.first_site + g.size(); ++s) {
    lat.active[s] = 1;
    lat.x[s] = lat.X[s] + 3.0 * P + (left + P - lat.X[g.site(1, 0)]);
  }
  const auto frame = dir / "frame.vtu";
  reports::write_frame_vtu(frame, lat);
  const auto f = read_vtu(frame);
  auto* body = vtkDataArray::SafeDownCast(f->GetPointData()->GetArray("body"));
  ASSERT_NE(body, nullptr);
  int grain_points = 0;
  for (vtkIdType p = 0; p < f->GetNumberOfPoints(); ++p) {
    double xyz[3];
    f->GetPoint(p, xyz);
    EXPECT_GE(xyz[0], left - 0.5 * l0) << "point " << p;
    EXPECT_LT(xyz[0], left + P + 0.5 * l0) << "point " << p;
    grain_points += body->GetTuple1(p) == 1.0;
  }
  EXPECT_EQ(grain_points, int(g.size()));
  for (vtkIdType k = 0; k < f->GetNumberOfCells(); ++k) {
    double a[3], b[3];
    f->GetPoint(f->GetCell(k)->GetPointId(0), a);
    f->GetPoint(f->GetCell(k)->GetPointId(1), b);
    ASSERT_LT(std::abs(a[0] - b[0]), 2.0 * l0) << "line " << k << " crosses the window";
  }
  std::filesystem::remove_all(dir);
}

} // namespace
} // namespace msdm
