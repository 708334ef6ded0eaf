// msdm check --dump: the resolved case, printed as TOML, reads back to the same case.
#include "msdm/case_spec.hpp"
#include "msdm/g65_case.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>

namespace msdm {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> case_files() {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(MSDM_SOURCE_DIR) / "cases"))
    if (e.path().extension() == ".toml" && e.path().filename() != "materials.toml")
      out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

fs::path write_dump(const fs::path& original, const std::string& text, int k) {
  const fs::path p =
      fs::temp_directory_path() / fmt::format("msdm_dump_{}_{}.toml", original.stem().string(), k);
  std::ofstream(p) << text;
  return p;
}

// Every case of the repository: the dump reads back to the same runs (canonical text, which the
// checkpoint fingerprint hashes), and dumping the dump gives the same text (every value the
// reader uses is written).
TEST(CaseDump, EveryCaseReadsBackToTheSameResolvedCase) {
  int g65 = 0, pressed = 0;
  for (const fs::path& file : case_files()) {
    SCOPED_TRACE(file.string());
    if (read_problem_kind(file.string()) == "g65") {
      const std::string text = resolved_g65_case_toml(file.string());
      const fs::path dumped = write_dump(file, text, 1);
      const G65File a = read_g65_case(file.string());
      const G65File b = read_g65_case(dumped.string());
      ASSERT_EQ(a.runs.size(), b.runs.size());
      for (std::size_t r = 0; r < a.runs.size(); ++r) {
        EXPECT_EQ(a.runs[r].name, b.runs[r].name);
        EXPECT_EQ(canonical_case_text(a.runs[r].c), canonical_case_text(b.runs[r].c));
      }
      EXPECT_EQ(resolved_g65_case_toml(dumped.string()), text);
      ++g65;
    } else {
      const std::string text = resolved_case_toml(file.string());
      const fs::path dumped = write_dump(file, text, 1);
      EXPECT_EQ(resolved_case_toml(dumped.string()), text);
      const CaseFile a = read_case(file.string()), b = read_case(dumped.string());
      EXPECT_EQ(a.pressed_sand.nx, b.pressed_sand.nx);
      EXPECT_EQ(a.pressed_sand.force_N, b.pressed_sand.force_N);
      EXPECT_EQ(a.pressed_sand.lattice.l0_m, b.pressed_sand.lattice.l0_m);
      ++pressed;
    }
  }
  EXPECT_GE(g65, 20);
  EXPECT_GE(pressed, 3);
}

// Defaults are written out: a case that gives none of them shows them.
TEST(CaseDump, DefaultsAreFilledIn) {
  const std::string text =
      resolved_g65_case_toml(std::string(MSDM_SOURCE_DIR) + "/cases/g65/single_D2.toml");
  for (const char* line :
       {"load_sharing = ", "dt_safety = ", "depth_limit = ", "seed = ", "surface = ", "boundary = ",
        "mass_scale = ", "drive = 'friction_row'", "friction = 1", "entry_ramp_spacings = 20"})
    EXPECT_NE(text.find(line), std::string::npos) << line << " missing in\n" << text;
  EXPECT_EQ(text.find("[sweep]"), std::string::npos) << "no sweep in the case";
}

} // namespace
} // namespace msdm
