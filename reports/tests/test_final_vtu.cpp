// A composite specimen after abrasion, written as the run's final.vtu and read back with VTK's
// reader: the phases and the failed bonds by kind (matrix, particle, interface) in the file are
// the ones the run counted.

#include "msdm/abrasion.hpp"
#include "msdm/g65_case.hpp"
#include "msdm/strain.hpp"
#include "msdm_reports/lattice_vtu.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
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
  SiteStrain no_strain;
  no_strain.tr_eps.assign(lat.size(), 0.0);
  no_strain.det_F_minus_1.assign(lat.size(), 0.0);
  reports::write_lattice_vtu(vtu, lat, no_strain, cell_volumetric_strain(lat));
  auto reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
  reader->SetFileName(vtu.string().c_str());
  reader->Update();
  vtkUnstructuredGrid* g = reader->GetOutput();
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
}

} // namespace
} // namespace msdm
