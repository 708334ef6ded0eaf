// The VTK files hold exactly the declared arrays (reports/src/vtu_schema.cpp): a rubber-wheel
// run's final.vtu and a movie frame, read back with VTK's reader, against the declarations in
// both directions, with their place (point, cell, field data), components and value type.

#include "msdm/abrasion.hpp"
#include "msdm/g65_case.hpp"
#include "msdm/strain.hpp"
#include "msdm_reports/frame_vtu.hpp"
#include "msdm_reports/lattice_vtu.hpp"
#include "msdm_reports/vtu_schema.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>
#include <set>
#include <vtkAbstractArray.h>
#include <vtkCellData.h>
#include <vtkFieldData.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

namespace msdm::reports {
namespace {

std::string vtk_type(int t) {
  switch (t) {
  case VTK_DOUBLE:
    return "float64";
  case VTK_INT:
    return "int32";
  case VTK_UNSIGNED_CHAR:
    return "uint8";
  case VTK_STRING:
    return "string";
  default:
    return fmt::format("VTK type {}", t);
  }
}

// "where name components type" for every array of the file, and for every declared one.
std::set<std::string> file_arrays(const std::filesystem::path& file) {
  auto reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
  reader->SetFileName(file.string().c_str());
  reader->Update();
  vtkUnstructuredGrid* g = reader->GetOutput();
  std::set<std::string> out;
  auto add = [&](vtkFieldData* data, std::string_view where) {
    for (int k = 0; k < data->GetNumberOfArrays(); ++k) {
      vtkAbstractArray* a = data->GetAbstractArray(k);
      out.insert(fmt::format("{} {} {} {}", where, a->GetName(), a->GetNumberOfComponents(),
                             vtk_type(a->GetDataType())));
    }
  };
  add(g->GetPointData(), to_string(VtuData::point));
  add(g->GetCellData(), to_string(VtuData::cell));
  add(g->GetFieldData(), to_string(VtuData::field));
  return out;
}

std::set<std::string> declared(const std::vector<VtuArray>& arrays) {
  std::set<std::string> out;
  for (const VtuArray& a : arrays)
    out.insert(fmt::format("{} {} {} {}", to_string(a.where), a.name, a.components, a.type));
  return out;
}

TEST(VtuSchema, FinalVtuAndMovieFrameHoldTheDeclaredArrays) {
  const auto dir = std::filesystem::temp_directory_path() / "msdm_vtu_schema_test";
  std::filesystem::create_directories(dir);
  const auto toml = dir / "case.toml";
  std::ofstream(toml) << "problem = \"g65\"\nmaterials = \"" MSDM_SOURCE_DIR
                         "/cases/materials.toml\"\n[lattice]\nspacing_m = 100e-6\n[specimen]\n"
                         "material = \"Al6061\"\nnx = 24\nny = 12\n[sand]\n"
                         "material = \"silica_sand\"\ngrains = 1\n[wheel]\nload_N = 100.0\n";
  const G65Case c = read_g65_case(toml.string()).runs.front().c;
  AbrasionSim sim(c);
  ASSERT_TRUE(sim.run({}));
  const Lattice& lat = sim.lattice();
  write_lattice_vtu(dir / "final.vtu", lat, site_volumetric_strain(lat),
                    cell_volumetric_strain(lat));
  write_frame_vtu(dir / "frame.vtu", lat);
  EXPECT_EQ(file_arrays(dir / "final.vtu"), declared(lattice_vtu_arrays()));
  EXPECT_EQ(file_arrays(dir / "frame.vtu"), declared(frame_vtu_arrays()));
}

TEST(VtuSchema, AnUndeclaredArrayIsAProgrammingError) {
  EXPECT_THROW(declared_array(lattice_vtu_arrays(), "velocity"), std::logic_error);
  EXPECT_EQ(declared_array(frame_vtu_arrays(), "velocity_m_s").components, 3);
}

} // namespace
} // namespace msdm::reports
