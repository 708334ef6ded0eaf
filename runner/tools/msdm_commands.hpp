#pragma once
// The msdm tool's commands, each a function of its parsed options (the main only parses).

#include <filesystem>
#include <string>

namespace msdm::runner {

// msdm calibrate: the lattice's effective elastic constants, measured against analytic.
int calibrate_command(const std::string& material, const std::string& stencil,
                      const std::string& plane, const std::string& materials_file);

// msdm run / msdm check on one case file (a g65 sweep runs all its runs).
struct CaseCommand {
  std::string case_file;
  bool run = false, check = false, dump = false; // dump: check --dump
  std::filesystem::path out;
  bool quiet = false, resume = false, overwrite = false;
  int jobs = 1;
  std::string max_memory;  // "" : the memory this machine has available
  int rank = 0, ranks = 1; // MPI
};
int case_command(const CaseCommand& c);

// MPI only when launched by mpirun/srun (a plain start must not need an MPI runtime).
struct MpiSession {
  bool on = false;
  int rank = 0, size = 1;
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

} // namespace msdm::runner
