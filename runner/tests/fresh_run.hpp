#pragma once
// The runner tests' way to make a run folder: a rubber-wheel case text run in a fresh temporary
// folder, as `msdm run` would.

#include "msdm/g65_case.hpp"
#include "msdm_runner/run_g65.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>
#include <string>

namespace msdm::runner::test {

// A small reinforced physical-preset case, two grains: seconds to run.
inline constexpr const char* kSmallPhysicalCase = R"(problem = "g65"
materials = "{materials}"
[lattice]
spacing_m = 100e-6
[specimen]
material = "Al6061"
nx = 31
ny = 15
reinforcement = "SiC"
reinforcement_fraction = 0.1
reinforcement_sites = 2
[sand]
material = "silica_sand"
grain_sites = 3
grains = 2
[wheel]
load_N = 80.0
)";

// Writes 'case_text' ({materials}: the repository's materials table) to a fresh folder named
// after 'name', runs it quietly and returns the run's output folder.
inline std::filesystem::path run_case_text(const std::string& name, const std::string& case_text) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / fmt::format("msdm_runner_test_{}", name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "case.toml") << fmt::format(
      fmt::runtime(case_text), fmt::arg("materials", MSDM_SOURCE_DIR "/cases/materials.toml"));
  G65RunOptions opt;
  opt.out = dir / "run";
  opt.quiet = true;
  EXPECT_EQ(run_g65(read_g65_case((dir / "case.toml").string()), opt), 0);
  return opt.out;
}

} // namespace msdm::runner::test
