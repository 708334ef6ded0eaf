#include "msdm_runner/sweep_table.hpp"

#include "msdm/wear_rate.hpp"
#include "msdm_reports/atomic_file.hpp"
#include "msdm_runner/run_g65.hpp"
#include "read_text.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace msdm::runner {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// What the writer knows about one row: the run's resolved case and, once the run finished,
// its summary.json (null before).
struct RowSource {
  const SweepRun& run;
  const json& summary;
  double reference_mm3; // the loss relative_loss divides by (0: none)
  // The row's rate, found once for the five rate columns (current_rate).
  mutable std::optional<std::optional<WearRate>> rate = std::nullopt;
};

using Cell = std::function<std::string(const RowSource&)>;

struct ColumnDef {
  SweepColumn column;
  Cell cell;
};

// A cell from the summary is empty for a run that has not finished.
Cell from_summary(std::function<std::string(const json&)> get) {
  return [get](const RowSource& r) { return r.summary.is_null() ? std::string() : get(r.summary); };
}

// A diagnostic that a run kind does not compute (null in its summary) is an empty cell.
std::string optional_number(const json& v) {
  return v.is_number() ? fmt::format("{:.6g}", v.get<double>()) : std::string();
}

std::string count(const json& v) {
  return std::to_string(v.get<std::size_t>());
}

// Summaries written before the rate existed have none: empty cells.
const json& wear_rate_of(const json& s) {
  static const json none;
  return s.contains("wear_rate") ? s["wear_rate"] : none;
}

// The estimator again on a summary's passes, with the loss and distance run_g65 gives it. None
// for a summary without its passes.
std::optional<WearRate> rate_from_passes(const RowSource& r) {
  if (!r.summary.contains("passes") || !r.summary.contains("time"))
    return std::nullopt;
  const G65Case& c = r.run.c;
  const bool thesis_units = c.preset == Preset::thesis;
  const double site_volume =
      thesis_units ? 1.0 : c.lattice.l0_m * c.lattice.l0_m * c.lattice.t_m * 1e9; // mm^3
  const double dt_s = r.summary["time"]["dt_s"].get<double>();
  std::vector<double> loss, distance;
  for (const json& p : r.summary["passes"]) {
    loss.push_back(p["worn_sites"].get<double>() * site_volume);
    distance.push_back(p["steps"].get<double>() * dt_s * c.speed_m_s);
  }
  return steady_wear_rate(loss, distance);
}

// The rate as the summary stores it. Keys older summaries lack: u_stat from the half-width
// (t(0.975, B - 1) u_stat), the run-in settled, u_run_in unknown (NaN: an empty cell).
WearRate stored_rate(const json& w) {
  constexpr double none = std::numeric_limits<double>::infinity();
  const auto number_or_none = [&](const char* key) {
    return w.contains(key) && w[key].is_number() ? w[key].get<double>() : none;
  };
  WearRate out;
  out.rate_mm3_per_m = w["rate"].is_number() ? w["rate"].get<double>() : none;
  out.ci95_half_mm3_per_m = number_or_none("ci95_half");
  out.batches = w.value("batches", std::size_t(0));
  out.u_stat_mm3_per_m = number_or_none("u_stat");
  if (!w.contains("u_stat") && std::isfinite(out.ci95_half_mm3_per_m) && out.batches >= 2)
    out.u_stat_mm3_per_m = out.ci95_half_mm3_per_m / t_quantile_975(double(out.batches - 1));
  out.stationary = w["stationary"].get<bool>();
  out.run_in_settled = w.value("run_in_settled", true);
  out.u_run_in_mm3_per_m = w.value("u_run_in", std::numeric_limits<double>::quiet_NaN());
  return out;
}

// The rate a row shows: the summary's when this build's estimator wrote it, else the estimator
// again on the summary's passes, so a run folder from an earlier rule (MSER on the raw wear,
// or before the run-length check) gets the numbers a new run writes. None before the run
// finished or without a rate.
std::optional<WearRate> find_rate(const RowSource& r) {
  if (r.summary.is_null() || wear_rate_of(r.summary).is_null())
    return std::nullopt;
  const json& w = wear_rate_of(r.summary);
  if (w.value("method", std::string()) != kWearRateMethod)
    if (std::optional<WearRate> again = rate_from_passes(r))
      return again;
  return stored_rate(w);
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
      {{col::dt_s, "s", "the time step used"}, from_summary([](const json& s) {
         return fmt::format("{:.9g}", s["time"]["dt_s"].get<double>());
       })},
      {{col::spacing_m, "m", "lattice spacing"}, from_summary([](const json& s) {
         return fmt::format("{:.9g}", s["lattice"]["spacing_m"].get<double>());
       })},
      {{col::worn_sites, "", "sites lost (cluster count; the replica's ed)"},
       from_summary([](const json& s) { return count(s["wear"]["worn_sites"]); })},
      {{col::worn_isolated_sites, "", "the thesis's isolated-site count"},
       from_summary([](const json& s) { return count(s["wear"]["worn_isolated_sites"]); })},
      {{col::above_surface_sites, "", "sites removed above the surface (the replica's kk)"},
       from_summary([](const json& s) { return count(s["wear"]["above_surface_sites"]); })},
      {{col::volume_loss, "mm^3", "volume lost (sites in the thesis preset)"},
       from_summary([](const json& s) {
         return fmt::format("{:.9g}", s["wear"]["volume_loss_mm3"].get<double>());
       })},
      {{col::relative_loss, "",
        "volume loss over the sweep's largest (or sweep.relative_to's run)"},
       [](const RowSource& r) {
         if (r.summary.is_null())
           return std::string();
         const double w = r.summary["wear"]["volume_loss_mm3"].get<double>();
         return fmt::format("{:.9g}", r.reference_mm3 > 0.0 ? w / r.reference_mm3 : 0.0);
       }},
      {{col::mean_sand_damage_pct, "%", "mean damage of the sand grains"},
       from_summary([](const json& s) {
         return fmt::format("{:.6g}", s["wear"]["mean_sand_damage_pct"].get<double>());
       })},
      {{col::steps, "", "time steps over all passes"},
       from_summary([](const json& s) { return count(s["time"]["steps"]); })},
      {{col::ke_ie_ratio, "", "specimen kinetic over internal energy (empty: not computed)"},
       from_summary(
           [](const json& s) { return optional_number(s["diagnostics"]["ke_ie_ratio"]); })},
      {{col::speed_over_wave_speed, "", "sliding speed over the specimen's wave speed"},
       from_summary([](const json& s) {
         return optional_number(s["diagnostics"]["speed_over_wave_speed"]);
       })},
      {{col::seconds, "s", "wall time of the run"}, from_summary([](const json& s) {
         return fmt::format("{:.3f}", s["timings_s"]["total"].get<double>());
       })},
      {{col::reinforcement, "", "the particles' material (empty: a plain specimen)"},
       from_summary(
           [](const json& s) { return s["microstructure"]["reinforcement"].get<std::string>(); })},
      {{col::fraction_asked, "", "particle area fraction asked for"},
       from_summary([](const json& s) {
         return fmt::format("{:g}", s["microstructure"]["fraction_asked"].get<double>());
       })},
      {{col::fraction_achieved, "", "particle area fraction placed"},
       from_summary([](const json& s) {
         return fmt::format("{:.6g}", s["microstructure"]["fraction_achieved"].get<double>());
       })},
      {{col::particle_sites, "", "particle edge in sites"}, from_summary([](const json& s) {
         return std::to_string(s["microstructure"]["particle_sites"].get<int>());
       })},
      {{col::interface_strength_Pa, "Pa", "matrix-particle interface strength (-1: none)"},
       from_summary([](const json& s) {
         return fmt::format("{:g}", s["microstructure"]["interface_strength_Pa"].get<double>());
       })},
      {{col::failed_matrix, "", "failed matrix bonds in the specimen"},
       from_summary([](const json& s) { return count(s["wear"]["failed_bonds"]["matrix"]); })},
      {{col::failed_particle, "", "failed particle bonds"},
       from_summary([](const json& s) { return count(s["wear"]["failed_bonds"]["particle"]); })},
      {{col::failed_interface, "", "failed matrix-particle bonds"},
       from_summary([](const json& s) { return count(s["wear"]["failed_bonds"]["interface"]); })},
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
      {{col::refine, "", "lattice refinement (spacing divided by it)"},
       [](const RowSource& r) { return std::to_string(r.run.c.refine); }},
      {{col::status, "", "done, or not run"},
       [](const RowSource& r) { return std::string(r.summary.is_null() ? "not run" : "done"); }},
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

// A run's summary.json, null when the run has not finished.
json read_summary(const fs::path& p) {
  return fs::exists(p) ? json::parse(read_text(p)) : json();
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

SweepRow::SweepRow(std::string file, std::vector<std::string> cells)
    : file_(std::move(file)), cells_(std::move(cells)) {}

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
  return read_sweep_table(out / "sweep.csv");
}

SweepRow read_run_row(const SweepRun& run, const fs::path& run_folder) {
  const fs::path p = run_folder / "summary.json";
  const json summary = read_summary(p);
  // A run on its own is its sweep's largest loss, as write_sweep_table has it for one run.
  const double own = summary.is_null() ? 0.0 : summary["wear"]["volume_loss_mm3"].get<double>();
  return SweepRow(p.string(), row_cells({run, summary, own}));
}

void write_sweep_table(const G65File& f, const fs::path& out) {
  std::vector<json> summaries;
  double reference = 0.0;
  for (const SweepRun& r : f.runs) {
    const fs::path p = out / "runs" / r.name / "summary.json";
    summaries.push_back(read_summary(p));
    if (summaries.back().is_null())
      continue;
    const double w = summaries.back()["wear"]["volume_loss_mm3"].get<double>();
    if (f.relative_to == "max")
      reference = std::max(reference, w);
    else if (r.name == f.relative_to)
      reference = w;
  }
  std::string csv = header_line() + "\n";
  for (std::size_t i = 0; i < f.runs.size(); ++i) {
    const std::vector<std::string> cells = row_cells({f.runs[i], summaries[i], reference});
    for (std::size_t k = 0; k < cells.size(); ++k)
      csv.append(k == 0 ? "" : ",").append(cells[k]);
    csv += "\n";
  }
  reports::write_text_atomically(out / "sweep.csv", csv);
}

} // namespace msdm::runner
