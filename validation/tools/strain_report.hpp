#pragma once
// The strain suite's report (msdm-validate suite and compare): summary.md (tables, gates,
// figures), summary.json (every metric), report.vtm (ParaView: the fields of every comparison),
// junit.xml and the PNG maps. Returns the exit code: 1 when a regression gate failed (or the
// display is broken), 0 otherwise.

#include "msdm_reports/json_schema.hpp"
#include "msdm_validation/strain_suite.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace msdm::validation {

struct StrainReport {
  std::vector<Comparison> comparisons;
  std::vector<ConvergenceStudy> convergence;
  std::vector<std::string> notes; // comparisons that could not be made, and why
};

// summary.json of a strain report (suite or compare), declared once (`msdm-validate schema
// strain/summary.json [--check FILE]`); `metrics` holds every metric by name (keys vary).
const std::vector<reports::JsonKey>& strain_summary_keys();

int write_strain_report(const StrainReport& rep, const std::filesystem::path& out,
                        const std::string& gates_file, bool figures, double seconds);

// msdm-validate suite and compare: every input read and the output folder claimed before any
// solver runs, the comparisons made (a lattice without a continuum counterpart becomes a note,
// not a failure), the report written; the exit code as write_strain_report's.
int run_strain_suite(const std::string& suite_file, const std::string& gates_file,
                     const std::filesystem::path& out, bool figures, Progress progress);
// One case; constants: lattice, material or both.
int run_strain_compare(const std::string& case_file, const std::string& constants,
                       const std::string& gates_file, const std::filesystem::path& out,
                       bool figures, Progress progress);

} // namespace msdm::validation
