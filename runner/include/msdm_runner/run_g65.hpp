#pragma once

#include "msdm/g65_case.hpp"

#include <filesystem>

namespace msdm::runner {

struct G65RunOptions {
  std::filesystem::path out;
  bool quiet = false;
  bool resume = false;     // continue from checkpoints and skip finished sweep runs
  bool overwrite = false;  // clear the folder first (msdm run --overwrite)
  int jobs = 1;            // sweep runs at once on this machine
  int rank = 0, ranks = 1; // MPI: this process's share of a sweep
};

// One case (no [sweep]): summary.json, passes.csv, final.vtu and the movie in opt.out.
// A sweep: runs/<name>/ per run and sweep.csv. Exit code 0, or 130 when interrupted (Ctrl-C,
// SIGTERM): finished runs stay, unfinished ones leave a checkpoint for --resume.
int run_g65(const G65File& f, const G65RunOptions& opt);

} // namespace msdm::runner
