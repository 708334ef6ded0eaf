#pragma once
// The wear suite's report: summary.md (calibration, one row per claim with the MSDM verdict,
// its robustness and Archard's), claims.csv, summary.json, junit.xml. Returns the exit code.

#include "msdm_reports/csv_table.hpp"
#include "msdm_runner/summary_schema.hpp"
#include "msdm_validation/wear_suite.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace msdm::validation {

// claims.csv, declared once: one row per claim and variant, then Archard's rows (variant
// "Archard"), every row with every column. `msdm-validate schema claims.csv` prints it.
struct ClaimCsvRow {
  const ClaimOutcome& o;
  bool archard = false;
  // The rows judged with uncertainty: the base and the entry variant.
  bool judged() const { return !archard && o.judged_u; }
};
const std::vector<reports::CsvColumn<ClaimCsvRow>>& claims_columns();

// summary.json of a wear report, declared once (`msdm-validate schema wear/summary.json`; a
// written file is checked against it with `msdm-validate schema wear/summary.json --check FILE`).
const std::vector<runner::JsonKey>& wear_summary_keys();

int write_wear_report(const WearSuiteSpec& spec, const WearSuiteResult& res,
                      const std::filesystem::path& out, const std::string& gates_file,
                      double seconds);

// msdm-validate wear: every input read (the gates, the suite and each sweep's case) and the
// report folder claimed before any run, then the sweeps and the report. Returns the exit code.
int run_wear_command(const std::string& suite_file, const std::string& gates_file,
                     const WearSuiteOptions& options);

// The verdict table of a written wear report (its summary.json): one Markdown row per claim on
// its base sweep, with the verdict on the point values, the one with uncertainty and P(claim).
// The README's results table is this output (tested). Throws msdm::InputError when the file is
// missing or not a wear report.
std::string wear_verdict_table(const std::filesystem::path& report_folder);

} // namespace msdm::validation
