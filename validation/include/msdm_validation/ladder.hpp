#pragma once
// The ladder from the thesis's own program to the physical model (issue 13): a list of rungs,
// each a g65 sweep that changes one thing from the rung before (a switch of the thesis-code
// replica, then the project's thesis preset, then the engine's options, then physical units).
// At every rung the chapter-3 claims are checked on the Table 3-1 sweep: the ranking at each
// load, the pooled ranking, linearity in load. The report shows which rung flips which verdict.

#include "msdm/g65_case.hpp"
#include "msdm_reports/csv_table.hpp"
#include "msdm_runner/summary_schema.hpp"
#include "msdm_validation/verdict.hpp"

#include <string>
#include <vector>

namespace msdm::validation {

struct LadderRung {
  std::string name, why, case_file;
  std::vector<CaseOverride> set; // cumulative: this rung's and the earlier rungs' on this case
};

struct LadderSpec {
  std::string file;
  std::vector<std::string> materials; // the claimed order, most wear first
  std::vector<LadderRung> rungs;
  // Reduced ladders (CI): values set on every rung's case where the case has the key.
  std::vector<CaseOverride> reduce;
};

// Reads a ladder file; 'base = "other.toml"' takes the rungs (and materials) of another file.
LadderSpec read_ladder(const std::string& path); // throws msdm::InputError

struct LadderClaim {
  std::string column; // "rank load 1", ..., "rank pooled", "linear"
  Verdict verdict = Verdict::untestable;
  double value = 0.0; // Spearman rho (rankings) or the smallest R^2 (linear)
  bool has_value = false;
};

struct LadderRow {
  std::string rung, why, preset, across;
  std::vector<double> loads;
  std::vector<std::string> materials;
  std::vector<std::vector<double>> wear; // [material][load], the sweep's volume_loss
  std::vector<LadderClaim> claims;
  double seconds = 0.0;
};

struct LadderOptions {
  std::string out;
  int jobs = 1;
  bool resume = false, quiet = false;
};

std::vector<LadderRow> run_ladder(const LadderSpec& spec, const LadderOptions& opt);
// The claims of one rung from its sweep rows (exposed for tests).
std::vector<LadderClaim> ladder_claims(const std::vector<std::string>& claimed,
                                       const std::vector<double>& loads,
                                       const std::vector<std::vector<double>>& wear,
                                       std::size_t load_columns);

// ladder.csv's columns (one line per rung and claim) and ladder.json's keys, declared once: the
// writer uses them, `msdm-validate schema` prints them for docs/outputs.md.
struct LadderCsvRow {
  std::size_t index; // the rung's position in the ladder
  const LadderRow& row;
  const LadderClaim& claim;
};
const std::vector<reports::CsvColumn<LadderCsvRow>>& ladder_csv_columns();
const std::vector<runner::JsonKey>& ladder_json_keys();

// ladder.md (table, counts, a sentence per verdict flip), ladder.csv, ladder.json and, with a
// display, ladder.png (the rung x claim heat map). Returns the process exit code (0).
int write_ladder_report(const LadderSpec& spec, const std::vector<LadderRow>& rows,
                        const std::string& out, double seconds);

// msdm-validate ladder: the ladder read and the report folder claimed before any run, then the
// rungs and the report. Returns the exit code.
int run_ladder_command(const std::string& ladder_file, const LadderOptions& options);

} // namespace msdm::validation
