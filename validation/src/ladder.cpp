#include "msdm_validation/ladder.hpp"

#include "msdm/input_error.hpp"
#include "msdm/toml_reader.hpp"
#include "msdm_reports/atomic_file.hpp"
#include "msdm_reports/charts.hpp"
#include "msdm_reports/field_report.hpp"
#include "msdm_reports/output_folder.hpp"
#include "msdm_reports/summary_header.hpp"
#include "msdm_runner/run_g65.hpp"
#include "msdm_validation/rank_stats.hpp"
#include "msdm_validation/wear_suite.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

namespace msdm::validation {

namespace fs = std::filesystem;
using json = nlohmann::json;
namespace col = runner::col;

namespace {

// A TOML value written back as TOML text (for a CaseOverride).
std::string toml_text(const toml::node& n) {
  if (const auto* s = n.as_string())
    return json(s->get()).dump(); // a JSON string is a TOML basic string
  if (const auto* d = n.as_floating_point())
    return fmt::format("{:.17g}", d->get()).find_first_of(".en") == std::string::npos
               ? fmt::format("{:.17g}.0", d->get())
               : fmt::format("{:.17g}", d->get());
  if (const auto* i = n.as_integer())
    return std::to_string(i->get());
  if (const auto* b = n.as_boolean())
    return b->get() ? "true" : "false";
  if (const auto* a = n.as_array()) {
    std::string s = "[";
    for (const toml::node& e : *a)
      s += (s.size() > 1 ? ", " : "") + toml_text(e);
    return s + "]";
  }
  throw std::invalid_argument("not a value");
}

std::vector<CaseOverride> read_overrides(const TomlReader& r, const toml::table* t) {
  std::vector<CaseOverride> out;
  if (!t)
    return out;
  for (const auto& [k, node] : *t) {
    try {
      out.push_back({std::string(k.str()), toml_text(node)});
    } catch (const std::invalid_argument&) {
      r.fail(std::string(k.str()).c_str(), "(a table)", "a value (string, number, array)");
    }
  }
  return out;
}

// Whether the dotted key's sections exist in the case file (a reduction applies only there).
bool case_has(const std::string& case_file, const std::string& dotted) {
  const toml::table t = parse_toml_file(case_file);
  return bool(t.at_path(dotted));
}

std::string slug(std::size_t k, const std::string& name) {
  std::string s = fmt::format("{:02d}_", k);
  for (char c : name)
    s += std::isalnum(static_cast<unsigned char>(c)) ? char(std::tolower(c)) : '_';
  return s;
}

} // namespace

namespace {
LadderSpec read_ladder_chain(const std::string& path, std::vector<std::string>& chain);
} // namespace

LadderSpec read_ladder(const std::string& path) {
  std::vector<std::string> chain;
  return read_ladder_chain(path, chain);
}

namespace {
LadderSpec read_ladder_chain(const std::string& path, std::vector<std::string>& chain) {
  chain.push_back(fs::weakly_canonical(path).string());
  const toml::table root_table = parse_toml_file(path);
  TomlReader root(root_table, path, "", 1);
  root.allow({"base", "materials", "rung", "reduce"});
  const fs::path dir = fs::path(path).parent_path();
  LadderSpec s;
  if (root.has("base")) {
    const std::string base = (dir / root.string("base")).lexically_normal().string();
    if (!fs::exists(base))
      root.fail("base", "\"" + base + "\"", "ladder file not found");
    // A file that is its own base (directly or through others) would recurse without end.
    if (std::find(chain.begin(), chain.end(), fs::weakly_canonical(base).string()) != chain.end())
      root.fail("base", "\"" + base + "\"",
                "a ladder file that is not this one nor one of its bases (a cycle)");
    s = read_ladder_chain(base, chain);
  }
  s.file = path;
  if (root.has("materials")) {
    s.materials.clear();
    for (const TomlReader::ArrayItem& item : root.array_items("materials"))
      s.materials.push_back(root.item_reader(item).string("materials"));
  }
  const std::vector<const toml::table*> rungs = array_of_tables(root_table, root, "rung");
  if (!rungs.empty())
    s.rungs.clear();
  std::vector<CaseOverride> acc;
  std::string case_file;
  for (const toml::table* t : rungs) {
    TomlReader r(*t, path, "rung", int(t->source().begin.line));
    r.allow({"name", "why", "case", "set"});
    LadderRung g;
    g.name = r.string("name");
    g.why = r.string("why", "");
    if (r.has("case")) {
      case_file = (dir / r.string("case")).lexically_normal().string();
      if (!fs::exists(case_file))
        r.fail("case", "\"" + case_file + "\"", "case file not found");
      acc.clear(); // a new case starts from its own values
    } else if (case_file.empty()) {
      r.fail("case", "(missing)", "the first rung names its case file");
    }
    const toml::node* set = t->get("set");
    if (set && !set->is_table())
      r.fail("set", "(not a table)", "a table of dotted keys, e.g. { \"thesis_code.Q1\" = ... }");
    for (CaseOverride& o : read_overrides(r, set ? set->as_table() : nullptr))
      acc.push_back(std::move(o));
    g.case_file = case_file;
    g.set = acc;
    s.rungs.push_back(g);
  }
  if (const toml::node* red = root_table.get("reduce")) {
    if (!red->is_table())
      root.fail("reduce", "(not a table)", "a table of dotted keys");
    s.reduce = read_overrides(root.table("reduce", false), red->as_table());
  }
  if (s.rungs.empty())
    root.fail("rung", "(missing)", "at least one [[rung]]");
  if (s.materials.size() < 2)
    root.fail("materials", "(fewer than 2)", "the claimed order, most wear first");
  // Every rung must read: fail before anything runs.
  for (const LadderRung& g : s.rungs) {
    std::vector<CaseOverride> o = g.set;
    for (const CaseOverride& red : s.reduce)
      if (case_has(g.case_file, red.key))
        o.push_back(red);
    read_g65_case(g.case_file, o);
  }
  return s;
}
} // namespace

std::vector<LadderClaim> ladder_claims(const std::vector<std::string>& claimed,
                                       const std::vector<double>& loads,
                                       const std::vector<std::vector<double>>& wear,
                                       std::size_t load_columns) {
  const std::size_t nm = claimed.size();
  std::vector<double> order(nm);
  for (std::size_t k = 0; k < nm; ++k)
    order[k] = double(nm - k);
  // A ranking of values: untestable when nothing wore, holds when strictly in the claimed order.
  auto rank = [&](const std::string& col, const std::vector<double>& w) {
    LadderClaim c;
    c.column = col;
    const bool any = std::any_of(w.begin(), w.end(), [](double v) { return v > 0.0; });
    bool strict = true;
    for (std::size_t k = 1; k < nm; ++k)
      strict = strict && w[k - 1] > w[k];
    c.verdict = !any ? Verdict::untestable : strict ? Verdict::holds : Verdict::does_not_hold;
    if (any) {
      c.value = spearman_rho(order, w);
      c.has_value = true;
    }
    return c;
  };
  std::vector<LadderClaim> out;
  std::vector<double> pooled(nm, 0.0);
  for (std::size_t i = 0; i < load_columns; ++i) {
    const std::string col = fmt::format("rank load {}", i + 1);
    if (i >= loads.size()) {
      out.push_back({col, Verdict::untestable, 0.0, false});
      continue;
    }
    std::vector<double> w(nm);
    for (std::size_t k = 0; k < nm; ++k) {
      w[k] = wear[k][i];
      pooled[k] += w[k] / double(loads.size());
    }
    out.push_back(rank(col, w));
  }
  out.push_back(rank("rank pooled", pooled));
  // Linear in load for every material: R^2 >= 0.9 with a rising line over >= 3 loads.
  LadderClaim lin;
  lin.column = "linear";
  bool any = false, all = true;
  double r2_min = 1.0;
  for (std::size_t k = 0; k < nm; ++k) {
    const LineFit f = fit_line(loads, wear[k]);
    any = any || std::any_of(wear[k].begin(), wear[k].end(), [](double v) { return v > 0.0; });
    all = all && f.slope > 0.0 && f.r2 >= 0.9;
    r2_min = std::min(r2_min, f.slope > 0.0 ? f.r2 : 0.0);
  }
  // Through two points any line fits: with fewer than three loads linearity is untestable.
  lin.verdict = !any || loads.size() < 3 ? Verdict::untestable
                : all                    ? Verdict::holds
                                         : Verdict::does_not_hold;
  lin.value = r2_min;
  lin.has_value = any;
  out.push_back(lin);
  return out;
}

std::vector<LadderRow> run_ladder(const LadderSpec& spec, const LadderOptions& opt) {
  std::vector<LadderRow> rows;
  std::size_t load_columns = 0;
  std::vector<G65File> files;
  for (const LadderRung& g : spec.rungs) {
    std::vector<CaseOverride> o = g.set;
    for (const CaseOverride& red : spec.reduce)
      if (case_has(g.case_file, red.key))
        o.push_back(red);
    files.push_back(read_g65_case(g.case_file, o));
    std::set<double> loads;
    for (const SweepRun& r : files.back().runs)
      loads.insert(r.c.preset == Preset::physical ? r.c.load_N : r.c.relative_load);
    load_columns = std::max(load_columns, loads.size());
  }
  for (std::size_t k = 0; k < spec.rungs.size(); ++k) {
    const LadderRung& g = spec.rungs[k];
    const G65File& f = files[k];
    const auto t0 = std::chrono::steady_clock::now();
    const fs::path dir = fs::path(opt.out) / "rungs" / slug(k, g.name);
    if (!opt.quiet)
      fmt::print("ladder rung {}/{}: {} ({} runs)\n", k + 1, spec.rungs.size(), g.name,
                 f.runs.size());
    const std::vector<SweepRow> sweep = runner::run_sweep(f, dir, {true, opt.resume, opt.jobs},
                                                          fmt::format("ladder rung {}", g.name));

    LadderRow row;
    row.rung = g.name;
    row.why = g.why;
    row.preset = to_string(f.base.preset);
    row.across = f.base.preset == Preset::physical ? col::load_N : col::relative_load;
    std::map<std::string, std::map<double, double>> w;
    for (const SweepRow& r : sweep) {
      if (!r.finished())
        throw std::runtime_error("ladder run " + r.text(col::run) + " did not finish");
      w[r.text(col::material)][r.number(row.across)] = r.number(col::volume_loss);
    }
    for (const std::string& m : spec.materials)
      if (w.count(m))
        row.materials.push_back(m);
    if (row.materials.size() < 2)
      throw std::runtime_error("ladder rung " + g.name + ": fewer than two claimed materials");
    for (const auto& [x, v] : w.at(row.materials.front()))
      row.loads.push_back(x);
    for (const std::string& m : row.materials) {
      std::vector<double> ys;
      for (double x : row.loads)
        ys.push_back(w.at(m).at(x));
      row.wear.push_back(ys);
    }
    row.claims = ladder_claims(row.materials, row.loads, row.wear, load_columns);
    row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rows.push_back(row);
  }
  return rows;
}

const std::vector<reports::CsvColumn<LadderCsvRow>>& ladder_csv_columns() {
  using R = LadderCsvRow;
  static const std::vector<reports::CsvColumn<R>> cols = {
      {"rung", "", "the rung's position, 0 first",
       [](const R& r) { return std::to_string(r.index); }},
      {"name", "", "the rung's name (quoted)",
       [](const R& r) { return fmt::format("\"{}\"", r.row.rung); }},
      {"preset", "", "the preset its sweep runs: thesis_code, thesis or physical",
       [](const R& r) { return r.row.preset; }},
      {"across", "", "the swept load key: relative_load or load_N",
       [](const R& r) { return r.row.across; }},
      {"claim", "", "rank load k (k-th load from the lowest), rank pooled, or linear",
       [](const R& r) { return r.claim.column; }},
      {"verdict", "", "holds, does not hold, unresolved or untestable",
       [](const R& r) { return verdict_name(r.claim.verdict); }},
      {"value", "", "Spearman rho (rankings) or the smallest R^2 (linear); empty: none",
       [](const R& r) {
         return r.claim.has_value ? fmt::format("{:.6g}", r.claim.value) : std::string();
       }},
  };
  return cols;
}

const std::vector<runner::JsonKey>& ladder_json_keys() {
  using namespace runner::json_types;
  static const std::vector<runner::JsonKey> keys = reports::with_summary_header({
      {"ladder", kString, "", "the ladder file"},
      {"seconds", kNumber, "s", "wall time of the ladder"},
      {"files", kStrings, "", "the report's files"},
      {"rungs", kObjects, "", "one entry per rung, in order"},
      {"rungs[].rung", kInteger, "", "its position, 0 first"},
      {"rungs[].name", kString, "", "its name"},
      {"rungs[].why", kString, "", "what it changes from the rung above, in words"},
      {"rungs[].preset", kString, "", "thesis_code, thesis or physical"},
      {"rungs[].across", kString, "", "the swept load key"},
      {"rungs[].loads", kNumbers, "as `across`", "the swept loads"},
      {"rungs[].materials", kStrings, "", "the materials, in the claimed order"},
      {"rungs[].wear", kNumberRows, "the sweep's volume_loss unit",
       "[material][load] wear: the program's ed, worn sites or mm^3 by preset"},
      {"rungs[].claims", kObjects, "", "one entry per claim, as ladder.csv"},
      {"rungs[].claims[].claim", kString, "", "rank load k, rank pooled or linear"},
      {"rungs[].claims[].verdict", kString, "", "holds, does not hold, unresolved or untestable"},
      {"rungs[].claims[].value", kNumberOrNull, "",
       "Spearman rho or the smallest R^2 (null: none)"},
      {"rungs[].seconds", kNumber, "s", "wall time of the rung's sweep"},
  });
  return keys;
}

int write_ladder_report(const LadderSpec& spec, const std::vector<LadderRow>& rows,
                        const std::string& out, double seconds) {
  const fs::path dir(out);
  std::string md = "# The ladder: from the thesis's program to the physical model\n\n";
  md += fmt::format("Ladder `{}`: {} rungs, each changing one thing from the rung above. Claims "
                    "(chapter 3, Table 3-1): the order {} at each load (loads numbered from the "
                    "lowest), pooled over loads, and wear linear in load (R^2 >= 0.9, rising, "
                    "every material). Cells: verdict, Spearman rho (rankings) or the smallest "
                    "R^2 (linear). Wear is the sweep's `volume_loss`: the program's `ed` for the "
                    "replica, worn sites for the thesis preset, mm^3 for the physical preset. "
                    "{:.0f} s.\n\n",
                    spec.file, rows.size(), fmt::join(spec.materials, " > "), seconds);
  const std::vector<LadderClaim>& first = rows.front().claims;
  md += "| rung | preset | ";
  for (const LadderClaim& c : first)
    md += c.column + " | ";
  md += "\n|---|---|";
  for (std::size_t i = 0; i < first.size(); ++i)
    md += "---|";
  md += "\n";
  std::string csv = reports::csv_header(ladder_csv_columns());
  json j = json::array();
  std::vector<std::string> row_labels, col_labels;
  std::vector<std::vector<int>> grid;
  std::vector<std::vector<std::string>> text;
  for (const LadderClaim& c : first)
    col_labels.push_back(c.column);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const LadderRow& r = rows[k];
    md += fmt::format("| {}. {} | {} | ", k, r.rung, r.preset);
    row_labels.push_back(fmt::format("{}. {}", k, r.rung));
    grid.emplace_back();
    text.emplace_back();
    json jc = json::array();
    for (const LadderClaim& c : r.claims) {
      const std::string v = c.has_value ? fmt::format("{:.2f}", c.value) : "-";
      md += fmt::format("{} ({}) | ", verdict_name(c.verdict), v);
      csv += reports::csv_line(ladder_csv_columns(), LadderCsvRow{k, r, c});
      grid.back().push_back(int(c.verdict));
      text.back().push_back(v);
      jc.push_back({{"claim", c.column},
                    {"verdict", verdict_name(c.verdict)},
                    {"value", c.has_value ? json(c.value) : json(nullptr)}});
    }
    md += "\n";
    j.push_back({{"rung", k},
                 {"name", r.rung},
                 {"why", r.why},
                 {"preset", r.preset},
                 {"across", r.across},
                 {"loads", r.loads},
                 {"materials", r.materials},
                 {"wear", r.wear},
                 {"claims", jc},
                 {"seconds", r.seconds}});
  }
  md += "\n## What each rung changes, and the verdicts it flips\n\n";
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const LadderRow& r = rows[k];
    std::string flips;
    if (k > 0)
      for (std::size_t c = 0; c < r.claims.size(); ++c)
        if (r.claims[c].verdict != rows[k - 1].claims[c].verdict)
          flips += fmt::format("{}{}: {} -> {}", flips.empty() ? "" : "; ", r.claims[c].column,
                               verdict_name(rows[k - 1].claims[c].verdict),
                               verdict_name(r.claims[c].verdict));
    md += fmt::format("{}. **{}**: {}{}\n", k, r.rung, r.why.empty() ? "" : r.why + " ",
                      k == 0          ? "(the start)"
                      : flips.empty() ? "Flips no verdict."
                                      : "Flips " + flips + ".");
  }
  md += "\n## Wear at each rung (rows: materials; columns: loads)\n\n";
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const LadderRow& r = rows[k];
    md += fmt::format("{}. {} ({}): ", k, r.rung, r.across);
    for (std::size_t m = 0; m < r.materials.size(); ++m) {
      std::string vals;
      for (double v : r.wear[m])
        vals += fmt::format("{}{:.4g}", vals.empty() ? "" : " ", v);
      md += fmt::format("{}{} [{}]", m ? "; " : "", r.materials[m], vals);
    }
    md += fmt::format(" at {} = [{}]\n", r.across, fmt::join(r.loads, " "));
  }
  std::string why;
  std::vector<std::string> files = {"ladder.md", "ladder.csv", "ladder.json"};
  const bool drew = reports::can_render(why);
  if (drew) {
    reports::render_verdict_grid(dir / "ladder.png",
                                 "Ladder: thesis program -> physical model (chapter 3 claims)",
                                 row_labels, col_labels, grid, text);
    md += "\n![ladder](ladder.png)\n";
    files.push_back("ladder.png");
  } else {
    md += "\n(No heat map: " + why + ")\n";
  }
  reports::write_text_atomically(dir / "ladder.md", md);
  reports::write_text_atomically(dir / "ladder.csv", csv);
  json summary = reports::summary_header("msdm-validate ladder");
  summary.update({{"ladder", spec.file}, {"seconds", seconds}, {"rungs", j}, {"files", files}});
  reports::write_text_atomically(dir / "ladder.json", summary.dump(2) + "\n");
  fmt::print("ladder: {} rungs in {:.0f} s; report {}/ladder.md\n", rows.size(), seconds, out);
  if (reports::display_is_broken(drew)) {
    fmt::print(stderr, "msdm-validate ladder: no heat map: {}\n", why);
    return 1;
  }
  return 0;
}

int run_ladder_command(const std::string& ladder_file, const LadderOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const LadderSpec spec = read_ladder(ladder_file);
  const reports::OutputFolder claim(options.out);
  const std::vector<LadderRow> rows = run_ladder(spec, options);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return write_ladder_report(spec, rows, options.out, secs);
}

} // namespace msdm::validation
