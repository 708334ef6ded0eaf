#pragma once
// A rubber-wheel run's own record of itself, beside its results:
// - history.csv: the time history (one row per wear check: energies, wear, sand damage), as
//   LAMMPS's thermo output, for a spreadsheet or a plot;
// - worn_sites.csv: every specimen site worn, with its pass, step, column and depth;
// - log.txt: what was run (version, case, run, threads, start), one line per finished pass,
//   the outcome and the timings.
// Both are rewritten whole (atomically) at every checkpoint and at the end, the log also after
// every pass (a sweep's workers print nothing until a run ends, so the log is what a user
// follows), so an interrupted run keeps them up to its checkpoint; a resumed run drops the two
// CSVs' rows past the checkpoint it continues from and notes the resume in the log.

#include "msdm/abrasion.hpp"

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <string>

namespace msdm::runner {

inline constexpr const char* kHistoryFile = "history.csv";
inline constexpr const char* kWornSitesFile = "worn_sites.csv";
inline constexpr const char* kLogFile = "log.txt";

// A per-run CSV whose rows carry the step they were taken at (history.csv, worn_sites.csv). A
// resumed run keeps the rows up to its checkpoint's step: it repeats everything after it.
class StepRowsFile {
public:
  // step_column: the 0-based column holding the step. resume false replaces an old file.
  StepRowsFile(std::filesystem::path file, std::string header, std::size_t step_column, bool resume,
               std::size_t resumed_step);
  void add(const std::string& line); // one line, its newline included
  void write() const;
  // Resumed where no such file was (the run began under an msdm that did not write it): the
  // file holds the steps after the resume only.
  bool starts_late() const { return starts_late_; }

private:
  std::filesystem::path file_;
  std::string header_, rows_;
  bool starts_late_ = false;
};

class RunLog {
public:
  // A resumed run (from 'resumed_step', with 'passes_before' passes finished) appends to the log
  // it finds.
  RunLog(std::filesystem::path file, const G65Case& c, const std::string& run_name, bool resume,
         std::size_t resumed_step, std::size_t passes_before);
  // Lines for the passes finished since the last call; whether there were any.
  bool passes_done(const AbrasionSim& sim);
  void line(const std::string& text);
  void write() const;

private:
  std::filesystem::path file_;
  std::string text_;
  std::size_t logged_passes_ = 0;
  std::chrono::steady_clock::time_point last_;
};

} // namespace msdm::runner
