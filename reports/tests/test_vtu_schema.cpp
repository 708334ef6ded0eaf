// The VTK files hold exactly the declared arrays (reports/src/vtu_schema.cpp): a rubber-wheel
// run's final.vtu and a movie frame, read back with VTK's reader (reports/src/vtu_check.cpp),
// against the declarations in both directions, with their place (point, cell, field data),
// components and value type; and a multiblock's blocks and name patterns.

#include "msdm/abrasion.hpp"
#include "msdm/g65_case.hpp"
#include "msdm/strain.hpp"
#include "msdm_reports/field_report.hpp"
#include "msdm_reports/frame_vtu.hpp"
#include "msdm_reports/lattice_vtu.hpp"
#include "msdm_reports/vtu_check.hpp"
#include "msdm_reports/vtu_schema.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>

namespace msdm::reports {
namespace {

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
  EXPECT_EQ(check_vtu_arrays(dir / "final.vtu", lattice_vtu_arrays()), std::vector<std::string>{});
  EXPECT_EQ(check_vtu_arrays(dir / "frame.vtu", frame_vtu_arrays()), std::vector<std::string>{});

  // The check can fail: the frame against the lattice's declaration, each way.
  const std::vector<std::string> wrong = check_vtu_arrays(dir / "frame.vtu", lattice_vtu_arrays());
  auto has = [&](const std::string& line) {
    return std::find(wrong.begin(), wrong.end(), line) != wrong.end();
  };
  EXPECT_TRUE(has("point data 'velocity_m_s': not declared"));
  EXPECT_TRUE(has("point data 'tr_eps': declared but not written"));
}

TEST(VtuSchema, AMultiblockIsCheckedBlockByBlockWithNamePatterns) {
  const auto dir = std::filesystem::temp_directory_path() / "msdm_vtm_schema_test";
  std::filesystem::create_directories(dir);
  FieldBlock b{"one", 2, 1, {0.0, 1.0}, {0.0, 0.0}, {{"f", {1.0, 2.0}}}, {{"m.rel_l2", 0.5}}};
  write_multiblock(dir / "r.vtm", {b}, {{"a.rel_l2", 1.0}}, {{"gate.x", "pass"}});
  const std::vector<VtuArray> root = {{"{metric}", VtuData::field, 1, "float64", "-", "metric"},
                                      {"gate.{name}", VtuData::field, 1, "string", "-", "gate"}};
  const std::vector<VtuArray> block = {{"f", VtuData::point, 1, "float64", "-", "a field"},
                                       {"m.{metric}", VtuData::field, 1, "float64", "-", "m"}};
  EXPECT_EQ(check_vtm_arrays(dir / "r.vtm", root, block), std::vector<std::string>{});
  const std::vector<VtuArray> other = {{"g", VtuData::point, 1, "float64", "-", "another"},
                                       {"m.{metric}", VtuData::field, 1, "float64", "-", "m"}};
  EXPECT_EQ(check_vtm_arrays(dir / "r.vtm", root, other),
            (std::vector<std::string>{"block 'one': point data 'f': not declared",
                                      "block 'one': point data 'g': declared but not written"}));
  // An optional array need not be written, but is checked where it is.
  const std::vector<VtuArray> optional = {
      {"f", VtuData::point, 1, "float64", "-", "a field"},
      {"g", VtuData::point, 1, "float64", "-", "some blocks only", true},
      {"m.{metric}", VtuData::field, 1, "float64", "-", "m"}};
  EXPECT_EQ(check_vtm_arrays(dir / "r.vtm", root, optional), std::vector<std::string>{});
  const std::vector<VtuArray> optional_f = {
      {"f", VtuData::point, 2, "float64", "-", "a field", true},
      {"m.{metric}", VtuData::field, 1, "float64", "-", "m"}};
  EXPECT_EQ(check_vtm_arrays(dir / "r.vtm", root, optional_f).size(), 1u);
  // A pattern matches only names with text in its braces' place.
  const std::vector<VtuArray> strict = {{"gate.{name}", VtuData::field, 1, "string", "-", "g"}};
  EXPECT_EQ(check_vtm_arrays(dir / "r.vtm", strict, block),
            std::vector<std::string>{"field data 'a.rel_l2': not declared"});
}

TEST(VtuSchema, AnUndeclaredArrayIsAProgrammingError) {
  EXPECT_THROW(declared_array(lattice_vtu_arrays(), "velocity"), std::logic_error);
  EXPECT_EQ(declared_array(frame_vtu_arrays(), "velocity_m_s").components, 3);
}

} // namespace
} // namespace msdm::reports
