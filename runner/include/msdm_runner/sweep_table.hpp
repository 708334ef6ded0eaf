#pragma once
// sweep.csv: one row per run of a rubber-wheel sweep. Its columns are declared once, in
// sweep_table.cpp (name, unit, meaning, and how the writer fills the cell); the writer and the
// reader both use that list, so a renamed or misspelt column fails where it is named, not
// inside a long suite. Every sweep key (G65 sweep_keys()) has its own column, none twice.

#include "msdm/g65_case.hpp"
#include "msdm_runner/run_record.hpp"

#include <filesystem>
#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace msdm::runner {

// sweep.csv's column names, each spelled once: the declaration (sweep_table.cpp) and every
// reader in code name a column through these, so a dropped or renamed column is a compile
// error, not a failure inside a long suite. A column a suite file names is checked against the
// declaration when the file is read.
namespace col {
inline constexpr const char* run = "run";
inline constexpr const char* material = "material";
inline constexpr const char* hardness_HRC = "hardness_HRC";
inline constexpr const char* load_N = "load_N";
inline constexpr const char* relative_load = "relative_load";
inline constexpr const char* speed_m_s = "speed_m_s";
inline constexpr const char* seed = "seed";
inline constexpr const char* dt_factor = "dt_factor";
inline constexpr const char* dt_s = "dt_s";
inline constexpr const char* spacing_m = "spacing_m";
inline constexpr const char* worn_sites = "worn_sites";
inline constexpr const char* worn_isolated_sites = "worn_isolated_sites";
inline constexpr const char* above_surface_sites = "above_surface_sites";
inline constexpr const char* volume_loss = "volume_loss";
inline constexpr const char* relative_loss = "relative_loss";
inline constexpr const char* mean_sand_damage_pct = "mean_sand_damage_pct";
inline constexpr const char* steps = "steps";
inline constexpr const char* ke_ie_ratio = "ke_ie_ratio";
inline constexpr const char* speed_over_wave_speed = "speed_over_wave_speed";
inline constexpr const char* seconds = "seconds";
inline constexpr const char* reinforcement = "reinforcement";
inline constexpr const char* fraction_asked = "fraction_asked";
inline constexpr const char* fraction_achieved = "fraction_achieved";
inline constexpr const char* particle_sites = "particle_sites";
inline constexpr const char* interface_strength_Pa = "interface_strength_Pa";
inline constexpr const char* failed_matrix = "failed_matrix";
inline constexpr const char* failed_particle = "failed_particle";
inline constexpr const char* failed_interface = "failed_interface";
inline constexpr const char* wear_rate = "wear_rate";
inline constexpr const char* wear_rate_ci95_half = "wear_rate_ci95_half";
inline constexpr const char* wear_rate_u_stat = "wear_rate_u_stat";
inline constexpr const char* wear_rate_stationary = "wear_rate_stationary";
inline constexpr const char* wear_rate_u_run_in = "wear_rate_u_run_in";
inline constexpr const char* mass_scale = "mass_scale";
inline constexpr const char* boundary = "boundary";
inline constexpr const char* sides = "sides";
inline constexpr const char* refine = "refine";
inline constexpr const char* entry_spread_spacings = "entry_spread_spacings";
inline constexpr const char* status = "status";
} // namespace col

struct SweepColumn {
  std::string_view name;
  std::string_view unit; // "" for a count, a name or a ratio
  std::string_view meaning;
};

// In file order; "run" first, "status" last.
const std::vector<SweepColumn>& sweep_columns();
// The columns as a Markdown table (column, unit, meaning): docs/outputs.md holds it, generated
// by `msdm schema sweep.csv` and checked by a test.
std::string sweep_columns_markdown();
bool is_sweep_column(std::string_view name);
// The column a sweep key's value lands in (reinforcement_fraction -> fraction_asked, ...).
std::string_view sweep_column_of_key(std::string_view sweep_key);

// One row of a sweep's table: its declared cells, and the run's record when the row was made
// from the run's folder (run_sweep, read_sweep_rows, read_run_row).
class SweepRow {
public:
  SweepRow(std::string file, std::vector<std::string> cells,
           std::shared_ptr<const RunRecord> record = nullptr);
  // A row from named cells (the others empty), for tests and for tables built in memory.
  SweepRow(std::initializer_list<std::pair<std::string_view, std::string>> named);
  // A column that is not declared is a programming error (std::logic_error, naming it).
  const std::string& text(std::string_view column) const;
  // Throws std::runtime_error naming the file, the run and the column for an empty cell or one
  // that is not a number.
  double number(std::string_view column) const;
  bool finished() const { return text(col::status) == "done"; }
  // Archard's rows put the law's prediction in place of the model's volume loss.
  void set_number(std::string_view column, double value);
  void set_text(std::string_view column, std::string value);
  // The run's record, with its per-pass rows; none for a row read from a sweep.csv or a run
  // that has not finished.
  const RunRecord* record() const { return record_.get(); }

private:
  std::string file_;
  std::vector<std::string> cells_; // by declared column index
  std::shared_ptr<const RunRecord> record_;
};

// Throws std::runtime_error when the file cannot be read or its header is not the declared one
// (a sweep.csv of another version of the toolkit).
std::vector<SweepRow> read_sweep_table(const std::filesystem::path& file);

// How a suite (wear suite, figures, ladder) runs its sweeps.
struct SuiteRunOptions {
  bool quiet = false;
  bool resume = false; // reuse finished runs in the folder
  int jobs = 1;        // runs at once
};

// The rows of a sweep run into 'out', from its runs' folders: the cells write_sweep_table writes,
// each with its run's record.
std::vector<SweepRow> read_sweep_rows(const G65File& f, const std::filesystem::path& out);

// Runs the sweep of a g65 case into 'out' (run_g65) and returns its rows (read_sweep_rows). Throws
// std::runtime_error naming 'what' and the exit code when the sweep stops (130: interrupted).
std::vector<SweepRow> run_sweep(const G65File& f, const std::filesystem::path& out,
                                const SuiteRunOptions& o, const std::string& what);

// One run's row, from its own folder (the summary.json a run without a sweep writes at the top
// of --out): the declared columns, as write_sweep_table gives a sweep of this run alone. A run that
// has not finished has status "not run".
SweepRow read_run_row(const SweepRun& run, const std::filesystem::path& run_folder);

// Writes out/sweep.csv from the runs' own summaries (out/runs/<name>/summary.json), so a resumed
// or MPI-split sweep writes the same table as a straight one. Runs without a summary are rows
// with status "not run".
void write_sweep_table(const G65File& f, const std::filesystem::path& out);

} // namespace msdm::runner
