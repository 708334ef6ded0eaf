#include "msdm_runner/sweep_table.hpp"

#include "msdm/wear_rate.hpp"
#include "msdm_reports/atomic_file.hpp"
#include "msdm_runner/run_g65.hpp"
#include "msdm_runner/run_record.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace msdm::runner {

namespace fs = std::filesystem;

namespace {

// What the writer knows about one row: the run's resolved case and, once the run finished,
// its record (none before).
struct RowSource {
  const SweepRun& run;
  const std::optional<RunRecord>& record;
  double reference_mm3; // the loss relative_loss divides by (0: none)
  // The row's rate, found once for the five rate columns (current_rate).
  mutable std::optional<std::optional<WearRate>> rate = std::nullopt;
};

using Cell = std::function<std::string(const RowSource&)>;

struct ColumnDef {
  SweepColumn column;
  Cell cell;
};

// A cell from the record is empty for a run that has not finished.
Cell from_record(std::function<std::string(const RunRecord&)> get) {
  return [get](const RowSource& r) { return r.record ? get(*r.record) : std::string(); };
}

// A diagnostic that a run kind does not compute (NaN in its record) is an empty cell.
std::string optional_number(double v) {
  return std::isnan(v) ? std::string() : fmt::format("{:.6g}", v);
}

// The rate a row shows: the record's when this build's estimator wrote it, else the estimator
// again on the record's passes, so a run folder from an earlier rule (MSER on the raw wear, or
// before the run-length check) gets the numbers a new run writes. None before the run finished
// or without a rate (the replica's).
std::optional<WearRate> find_rate(const RowSource& r) {
  if (!r.record || !r.record->wear_rate)
    return std::nullopt;
  const RateRecord& w = *r.record->wear_rate;
  if (w.method != kWearRateMethod && !r.record->passes.empty()) {
    const PassSeries s = pass_series(*r.record);
    return steady_wear_rate(s.loss, s.distance);
  }
  return w.rate;
}

const std::optional<WearRate>& current_rate(const RowSource& r) {
  if (!r.rate)
    r.rate = find_rate(r);
  return *r.rate;
}

// A cell from the row's rate, empty before the run finished or without a rate.
Cell from_rate(std::function<std::string(const WearRate&)> get) {
  return [get](const RowSource& r) {
    const std::optional<WearRate>& w = current_rate(r);
    return w ? get(*w) : std::string();
  };
}

// A rate's number, empty when it is infinite (too few passes for an interval) or unknown.
std::string finite_or_empty(double v) {
  return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string();
}

// The declaration: name, unit, meaning, cell. Order is file order.
const std::vector<ColumnDef>& column_defs() {
  static const std::vector<ColumnDef> defs = {
      {{col::run, "", "the run's folder under runs/: its swept key-value pairs"},
       [](const RowSource& r) { return r.run.name; }},
      {{col::material, "", "the specimen's material (materials.toml key)"},
       [](const RowSource& r) { return r.run.c.specimen.name; }},
      {{col::hardness_HRC, "HRC", "the specimen's hardness (Table 5-1; 0 when not given)"},
       [](const RowSource& r) { return fmt::format("{:g}", r.run.c.specimen.hardness_HRC); }},
      {{col::load_N, "N", "normal load of the wheel"},
       [](const RowSource& r) { return fmt::format("{:g}", r.run.c.load_N); }},
      {{col::relative_load, "", "the thesis preset's load L"},
       [](const RowSource& r) { return fmt::format("{:g}", r.run.c.relative_load); }},
      {{col::speed_m_s, "m/s", "sliding speed of the wheel rim"},
       [](const RowSource& r) { return fmt::format("{:g}", r.run.c.speed_m_s); }},
      {{col::seed, "", "the run's random seed"},
       [](const RowSource& r) { return std::to_string(r.run.c.seed); }},
      {{col::dt_factor, "", "factor on the chosen time step"},
       [](const RowSource& r) { return fmt::format("{:g}", r.run.c.dt_factor); }},
      {{col::dt_s, "s", "the time step used"},
       from_record([](const RunRecord& s) { return fmt::format("{:.9g}", s.time.dt_s); })},
      {{col::spacing_m, "m", "lattice spacing"},
       from_record([](const RunRecord& s) { return fmt::format("{:.9g}", s.lattice.spacing_m); })},
      {{col::worn_sites, "", "sites lost (cluster count; the replica's ed)"},
       from_record([](const RunRecord& s) { return std::to_string(s.wear.worn_sites); })},
      {{col::worn_isolated_sites, "", "the thesis's isolated-site count"},
       from_record([](const RunRecord& s) { return std::to_string(s.wear.worn_isolated_sites); })},
      {{col::above_surface_sites, "", "sites removed above the surface (the replica's kk)"},
       from_record([](const RunRecord& s) { return std::to_string(s.wear.above_surface_sites); })},
      {{col::volume_loss, "mm^3", "volume lost (sites in the thesis preset)"},
       from_record(
           [](const RunRecord& s) { return fmt::format("{:.9g}", s.wear.volume_loss_mm3); })},
      {{col::relative_loss, "",
        "volume loss over the sweep's largest (or sweep.relative_to's run)"},
       [](const RowSource& r) {
         if (!r.record)
           return std::string();
         const double w = r.record->wear.volume_loss_mm3;
         return fmt::format("{:.9g}", r.reference_mm3 > 0.0 ? w / r.reference_mm3 : 0.0);
       }},
      {{col::mean_sand_damage_pct, "%", "mean damage of the sand grains"},
       from_record(
           [](const RunRecord& s) { return fmt::format("{:.6g}", s.wear.mean_sand_damage_pct); })},
      {{col::steps, "", "time steps over all passes"},
       from_record([](const RunRecord& s) { return std::to_string(s.time.steps); })},
      {{col::ke_ie_ratio, "", "specimen kinetic over internal energy (empty: not computed)"},
       from_record([](const RunRecord& s) { return optional_number(s.diagnostics.ke_ie_ratio); })},
      {{col::speed_over_wave_speed, "", "sliding speed over the specimen's wave speed"},
       from_record([](const RunRecord& s) {
         return optional_number(s.diagnostics.speed_over_wave_speed);
       })},
      {{col::seconds, "s", "wall time of the run (a resumed run's invocations summed)"},
       from_record([](const RunRecord& s) { return fmt::format("{:.3f}", s.total_s); })},
      {{col::reinforcement, "", "the particles' material (empty: a plain specimen)"},
       from_record([](const RunRecord& s) { return s.microstructure.reinforcement; })},
      {{col::fraction_asked, "", "particle area fraction asked for"},
       from_record([](const RunRecord& s) {
         return fmt::format("{:g}", s.microstructure.fraction_asked);
       })},
      {{col::fraction_achieved, "", "particle area fraction placed"},
       from_record([](const RunRecord& s) {
         return fmt::format("{:.6g}", s.microstructure.fraction_achieved);
       })},
      {{col::particle_sites, "", "particle edge in sites"}, from_record([](const RunRecord& s) {
         return std::to_string(s.microstructure.particle_sites);
       })},
      {{col::interface_strength_Pa, "Pa", "matrix-particle interface strength (-1: none)"},
       from_record([](const RunRecord& s) {
         return fmt::format("{:g}", s.microstructure.interface_strength_Pa);
       })},
      {{col::failed_matrix, "", "failed matrix bonds in the specimen"},
       from_record([](const RunRecord& s) { return std::to_string(s.wear.failed_matrix); })},
      {{col::failed_particle, "", "failed particle bonds"},
       from_record([](const RunRecord& s) { return std::to_string(s.wear.failed_particle); })},
      {{col::failed_interface, "", "failed matrix-particle bonds"},
       from_record([](const RunRecord& s) { return std::to_string(s.wear.failed_interface); })},
      {{col::wear_rate, "mm^3/m",
        "steady-state wear rate (sites per length unit in the thesis preset)"},
       from_rate([](const WearRate& w) { return finite_or_empty(w.rate_mm3_per_m); })},
      {{col::wear_rate_ci95_half, "mm^3/m",
        "half-width of its 95 % interval (empty: too few passes)"},
       from_rate([](const WearRate& w) { return finite_or_empty(w.ci95_half_mm3_per_m); })},
      {{col::wear_rate_u_stat, "mm^3/m",
        "its standard uncertainty, the batch rates' standard error (empty: too few passes)"},
       from_rate([](const WearRate& w) { return finite_or_empty(w.u_stat_mm3_per_m); })},
      {{col::wear_rate_stationary, "",
        "1 when the rate is stationary after the run-in (no drift, run-in settled)"},
       from_rate([](const WearRate& w) {
         return std::string(w.stationary && w.run_in_settled ? "1" : "0");
       })},
      {{col::wear_rate_u_run_in, "mm^3/m",
        "numerical uncertainty of a run-in that has not settled (0: settled; docs/g65.md)"},
       from_rate([](const WearRate& w) { return finite_or_empty(w.u_run_in_mm3_per_m); })},
      {{col::mass_scale, "", "the global factor on every site mass"},
       [](const RowSource& r) { return fmt::format("{:g}", r.run.c.lattice.mass_scale); }},
      {{col::boundary, "", "the specimen's sides and bottom: fixed or absorbing"},
       [](const RowSource& r) { return std::string(to_string(r.run.c.boundary)); }},
      {{col::sides, "", "the specimen's left and right sides: fixed or periodic"},
       [](const RowSource& r) { return std::string(to_string(r.run.c.sides)); }},
      {{col::refine, "", "lattice refinement (spacing divided by it)"},
       [](const RowSource& r) { return std::to_string(r.run.c.refine); }},
      {{col::entry_spread_spacings, "spacings",
        "grains start at a seeded offset in [0, this) along the path (0: all at one place)"},
       [](const RowSource& r) { return fmt::format("{:g}", r.run.c.entry_spread_spacings); }},
      {{col::status, "", "done, or not run"},
       [](const RowSource& r) { return std::string(r.record ? "done" : "not run"); }},
  };
  return defs;
}

std::size_t column_index(std::string_view name) {
  const std::vector<ColumnDef>& defs = column_defs();
  for (std::size_t k = 0; k < defs.size(); ++k)
    if (defs[k].column.name == name)
      return k;
  throw std::logic_error(fmt::format("sweep.csv has no column '{}'", name));
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ','))
    out.push_back(cell);
  if (!line.empty() && line.back() == ',')
    out.emplace_back();
  return out;
}

std::string header_line() {
  std::string h;
  for (const ColumnDef& d : column_defs())
    h.append(h.empty() ? "" : ",").append(d.column.name);
  return h;
}

// One row's cells, a cell per declared column: what sweep.csv holds and read_run_row returns.
std::vector<std::string> row_cells(const RowSource& src) {
  std::vector<std::string> cells;
  for (const ColumnDef& d : column_defs())
    cells.push_back(d.cell(src));
  return cells;
}

// A sweep's runs' records (none for a run that has not finished) and the loss relative_loss
// divides by: the largest, or sweep.relative_to's run's.
struct SweepRecords {
  std::vector<std::optional<RunRecord>> records;
  double reference_mm3 = 0.0;
};

SweepRecords sweep_records(const G65File& f, const fs::path& out) {
  SweepRecords s;
  for (const SweepRun& r : f.runs) {
    s.records.push_back(read_run_record(out / "runs" / r.name));
    if (!s.records.back())
      continue;
    const double w = s.records.back()->wear.volume_loss_mm3;
    if (f.relative_to == "max")
      s.reference_mm3 = std::max(s.reference_mm3, w);
    else if (r.name == f.relative_to)
      s.reference_mm3 = w;
  }
  return s;
}

std::shared_ptr<const RunRecord> shared(std::optional<RunRecord>& r) {
  return r ? std::make_shared<const RunRecord>(std::move(*r)) : nullptr;
}

} // namespace

const std::vector<SweepColumn>& sweep_columns() {
  static const std::vector<SweepColumn> cols = [] {
    std::vector<SweepColumn> c;
    for (const ColumnDef& d : column_defs())
      c.push_back(d.column);
    return c;
  }();
  return cols;
}

std::string sweep_columns_markdown() {
  std::string md = "| column | unit | meaning |\n|---|---|---|\n";
  for (const SweepColumn& c : sweep_columns())
    md += fmt::format("| `{}` | {} | {} |\n", c.name, c.unit.empty() ? "-" : c.unit, c.meaning);
  return md;
}

bool is_sweep_column(std::string_view name) {
  const auto& c = sweep_columns();
  return std::any_of(c.begin(), c.end(), [&](const SweepColumn& s) { return s.name == name; });
}

std::string_view sweep_column_of_key(std::string_view key) {
  if (key == "reinforcement_fraction")
    return col::fraction_asked;
  if (key == "reinforcement_sites")
    return col::particle_sites;
  if (!is_sweep_column(key))
    throw std::logic_error(fmt::format("sweep key '{}' has no sweep.csv column", key));
  return key;
}

SweepRow::SweepRow(std::string file, std::vector<std::string> cells,
                   std::shared_ptr<const RunRecord> record)
    : file_(std::move(file)), cells_(std::move(cells)), record_(std::move(record)) {}

SweepRow::SweepRow(std::initializer_list<std::pair<std::string_view, std::string>> named)
    : file_("(a table in memory)"), cells_(column_defs().size()) {
  for (const auto& [name, value] : named)
    cells_[column_index(name)] = value;
}

const std::string& SweepRow::text(std::string_view column) const {
  return cells_.at(column_index(column));
}

double SweepRow::number(std::string_view column) const {
  const std::string& t = text(column);
  std::size_t used = 0;
  double v = std::numeric_limits<double>::quiet_NaN();
  try {
    v = std::stod(t, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (t.empty() || used != t.size())
    throw std::runtime_error(fmt::format("{}: run {}: column {} holds '{}', not a number", file_,
                                         text(col::run), column, t));
  return v;
}

void SweepRow::set_number(std::string_view column, double value) {
  cells_.at(column_index(column)) = fmt::format("{:.17g}", value);
}

void SweepRow::set_text(std::string_view column, std::string value) {
  cells_.at(column_index(column)) = std::move(value);
}

std::vector<SweepRow> read_sweep_table(const fs::path& file) {
  std::ifstream in(file);
  if (!in)
    throw std::runtime_error("cannot read " + file.string());
  std::string line;
  std::getline(in, line);
  if (line != header_line())
    throw std::runtime_error(fmt::format("{}: the header is not this version's sweep.csv "
                                         "(expected '{}')",
                                         file.string(), header_line()));
  const std::size_t n = column_defs().size();
  std::vector<SweepRow> rows;
  for (std::size_t row = 2; std::getline(in, line); ++row) {
    std::vector<std::string> cells = split_csv_line(line);
    if (cells.size() != n)
      throw std::runtime_error(
          fmt::format("{}:{}: {} cells, the header has {}", file.string(), row, cells.size(), n));
    rows.emplace_back(file.string(), std::move(cells));
  }
  return rows;
}

std::vector<SweepRow> run_sweep(const G65File& f, const fs::path& out, const SuiteRunOptions& o,
                                const std::string& what) {
  G65RunOptions ro;
  ro.out = out;
  ro.quiet = o.quiet;
  ro.resume = o.resume;
  ro.jobs = o.jobs;
  if (const int rc = run_g65(f, ro); rc != 0)
    throw std::runtime_error(fmt::format("{} stopped with exit code {}", what, rc));
  return read_sweep_rows(f, out);
}

SweepRow read_run_row(const SweepRun& run, const fs::path& run_folder) {
  std::optional<RunRecord> record = read_run_record(run_folder);
  // A run on its own is its sweep's largest loss, as write_sweep_table has it for one run.
  const double own = record ? record->wear.volume_loss_mm3 : 0.0;
  std::vector<std::string> cells = row_cells({run, record, own});
  return SweepRow((run_folder / "summary.json").string(), std::move(cells), shared(record));
}

std::vector<SweepRow> read_sweep_rows(const G65File& f, const fs::path& out) {
  SweepRecords s = sweep_records(f, out);
  std::vector<SweepRow> rows;
  for (std::size_t i = 0; i < f.runs.size(); ++i) {
    std::vector<std::string> cells = row_cells({f.runs[i], s.records[i], s.reference_mm3});
    rows.emplace_back((out / "sweep.csv").string(), std::move(cells), shared(s.records[i]));
  }
  return rows;
}

void write_sweep_table(const G65File& f, const fs::path& out) {
  const SweepRecords s = sweep_records(f, out);
  std::string csv = header_line() + "\n";
  for (std::size_t i = 0; i < f.runs.size(); ++i) {
    const std::vector<std::string> cells = row_cells({f.runs[i], s.records[i], s.reference_mm3});
    for (std::size_t k = 0; k < cells.size(); ++k)
      csv.append(k == 0 ? "" : ",").append(cells[k]);
    csv += "\n";
  }
  reports::write_text_atomically(out / "sweep.csv", csv);
}

} // namespace msdm::runner
