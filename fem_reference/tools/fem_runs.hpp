#pragma once
// msdm-fem's runs (fem_runs.cc): what the tool's main dispatches to once its command line is
// parsed. Both return the tool's exit code: 0 every solve converged, 1 one did not; bad input
// throws msdm::InputError before anything is written.

#include "msdm/case_spec.hpp"

#include <filesystem>
#include <mpi.h>
#include <string>
#include <vector>

namespace msdm::fem {

// Command-line options that override the case's [fem] section (empty / 0 / -1: not given); the
// names are the case file's, checked by the command line and parsed by apply().
struct Overrides {
  std::string loading, constants, solver;
  int degree = 0, refine = 0, adaptive_cycles = -1;
  void apply(FemSpec& f) const;
};

// A pressed-sand case: DIR/{summary.json, sites.csv, contact.csv, fem.vtu}.
int run_pressed_sand(const std::string& case_file, const Overrides& o,
                     const std::filesystem::path& out, MPI_Comm comm);

// A rubber-wheel case: its grain pressed with the wheel's share of the load at each position
// (fractions x/a of the Hertz half-width), one sub-folder a position, and DIR/{summary.json,
// snapshots.csv}.
int run_snapshots(const std::string& case_file, const std::vector<double>& positions,
                  const Overrides& o, const std::filesystem::path& out, MPI_Comm comm);

} // namespace msdm::fem
