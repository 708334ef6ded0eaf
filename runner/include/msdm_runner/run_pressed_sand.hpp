#pragma once

#include "msdm/case_spec.hpp"

#include <filesystem>

namespace msdm::runner {

struct RunOptions {
  std::filesystem::path out;
  bool quiet = false;
  bool overwrite = false; // clear the folder first (msdm run --overwrite)
};

// Solves the case and writes summary.json, sites.csv and lattice.vtu into opt.out.
// Returns the process exit code (0, or 1 when the solver did not converge).
int run_pressed_sand(const PressedSandCase& c, const RunOptions& opt);

} // namespace msdm::runner
