#include "figures_report.hpp"

#include "msdm/g65_case.hpp"
#include "msdm/input_error.hpp"
#include "msdm/microstructure.hpp"
#include "msdm/toml_reader.hpp"
#include "msdm_reports/atomic_file.hpp"
#include "msdm_reports/charts.hpp"
#include "msdm_reports/csv_table.hpp"
#include "msdm_reports/field_report.hpp"
#include "msdm_reports/output_folder.hpp"
#include "msdm_reports/summary_header.hpp"
#include "msdm_runner/run_g65.hpp"
#include "msdm_runner/sweep_table.hpp"
#include "msdm_validation/strain_blocks.hpp"
#include "msdm_validation/strain_suite.hpp"
#include "msdm_validation/wear_suite.hpp"

#include <algorithm>
#include <chrono>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

namespace msdm::validation {

namespace fs = std::filesystem;
namespace col = runner::col;

namespace {
// What a series is, for the legend when the figure names no labels: a material's name, or the
// reinforcement fraction or particle size it was run with.
std::string default_label(const std::string& series, const std::string& value) {
  if (series == col::fraction_asked) {
    const double f = std::stod(value);
    return f == 0.0 ? "unreinforced" : fmt::format("{:g} % reinforcement", 100.0 * f);
  }
  if (series == col::particle_sites)
    return fmt::format("particles of {} sites", value);
  return value;
}
} // namespace

FigureSuiteSpec read_figure_suite(const std::string& path) {
  const toml::table root_table = parse_toml_file(path);
  TomlReader root(root_table, path, "", 1);
  root.allow({"claims", "sweep", "figure"});
  FigureSuiteSpec s;
  s.file = path;
  const fs::path dir = fs::path(path).parent_path();
  auto resolve = [&](const TomlReader& r, const char* key) {
    const std::string f = (dir / r.string(key)).lexically_normal().string();
    if (!fs::exists(f))
      r.fail(key, "\"" + f + "\"", "file not found");
    return f;
  };
  s.claims_file = resolve(root, "claims");
  auto tables = [&](const char* key) { return array_of_tables(root_table, root, key); };
  std::set<std::string> sweeps, ids;
  for (const toml::table* t : tables("sweep")) {
    TomlReader r(*t, path, "sweep", int(t->source().begin.line));
    r.allow({"name", "case", "seeds"});
    FigureSweep w;
    w.name = r.string("name");
    w.case_file = resolve(r, "case");
    if (r.has("seeds"))
      for (const TomlReader::ArrayItem& item : r.array_items("seeds"))
        w.seeds.push_back(r.item_reader(item).integer("seeds", 1, 1L << 40));
    if (!sweeps.insert(w.name).second)
      r.fail("name", "\"" + w.name + "\"", "each sweep needs its own name");
    s.sweeps.push_back(w);
  }
  const std::initializer_list<const char*> columns = {
      col::load_N,      col::speed_m_s,      col::relative_load,
      col::dt_factor,   col::fraction_asked, col::particle_sites,
      col::volume_loss, col::relative_loss,  col::mean_sand_damage_pct};
  for (const toml::table* t : tables("figure")) {
    TomlReader r(*t, path, "figure", int(t->source().begin.line));
    r.allow({"id", "kind", "sweep", "case", "x", "y", "series", "values", "labels", "title",
             "x_label", "y_label", "thesis", "claims", "log_x", "frames", "beside"});
    FigureSpec f;
    f.id = r.string("id");
    if (!ids.insert(f.id).second)
      r.fail("id", "\"" + f.id + "\"", "each figure needs its own id");
    f.kind = r.choice("kind", "curves", {"curves", "strain_maps", "microstructure", "pass_movie"});
    f.title = r.string("title");
    f.thesis = r.string("thesis");
    if (f.kind == "curves") {
      f.sweep = r.string("sweep");
      if (!sweeps.count(f.sweep))
        r.fail("sweep", "\"" + f.sweep + "\"", "not the name of a [[sweep]] above");
      f.x = r.choice("x", "", columns);
      f.y = r.choice("y", col::volume_loss, columns);
      f.series = r.choice("series", col::material,
                          {col::material, col::fraction_asked, col::particle_sites});
      for (const TomlReader::ArrayItem& item : r.array_items("values"))
        f.values.push_back(r.item_reader(item).string("values"));
      if (r.has("labels")) {
        for (const TomlReader::ArrayItem& item : r.array_items("labels"))
          f.labels.push_back(r.item_reader(item).string("labels"));
        if (f.labels.size() != f.values.size())
          r.fail("labels", fmt::format("{} entries", f.labels.size()),
                 fmt::format("one legend entry per value ({})", f.values.size()));
      } else
        for (const std::string& v : f.values)
          f.labels.push_back(default_label(f.series, v));
      f.x_label = r.string("x_label");
      f.y_label = r.string("y_label");
      f.log_x = r.boolean("log_x", false);
      if (r.has("beside"))
        for (const TomlReader::ArrayItem& item : r.array_items("beside"))
          f.beside.push_back(r.item_reader(item).string("beside"));
    } else {
      f.case_file = resolve(r, "case");
    }
    if (r.has("claims"))
      for (const TomlReader::ArrayItem& item : r.array_items("claims"))
        f.claims.push_back(r.item_reader(item).string("claims"));
    f.frames = int(r.integer("frames", 4, 2, 12, "frames in the PNG strip"));
    s.figures.push_back(f);
  }
  for (const FigureSpec& f : s.figures)
    for (const std::string& id : f.beside) {
      const auto it = std::find_if(s.figures.begin(), s.figures.end(),
                                   [&](const FigureSpec& g) { return g.id == id; });
      if (it == s.figures.end() || it->kind != "curves" || id == f.id)
        throw InputError({path, 0}, "figure.beside", "\"" + id + "\"",
                         "figure " + f.id + ": the id of another curves figure of this file");
    }
  return s;
}

namespace {

struct ClaimLine {
  std::string id, check;
  bool holds = false;
  Verdict verdict = Verdict::does_not_hold;
  std::string detail;
};

struct FigureResult {
  const FigureSpec* spec = nullptr;
  std::string png, csv, extra; // file names in the output folder ("" when not written)
  std::string got;             // what we got, one sentence
  std::vector<ClaimLine> claims;
  reports::ChartPanel
      panel;         // curves: what the PNG shows, for a figure that draws it beside its own
  double ink = -1.0; // share of non-background pixels of the PNG (-1: not drawn)
  std::string problem;
};

std::string csv_cell(std::string s) {
  for (char& ch : s)
    if (ch == ',' || ch == '\n')
      ch = ';';
  return s;
}

void say(const FigureOptions& opt, const std::string& text) {
  if (!opt.quiet)
    fmt::print("{}\n", text);
}

// The rows of a sweep and of its seed re-runs, concatenated (the checks average over seeds).
std::vector<SweepRow> run_sweep(const FigureSweep& sw, const FigureOptions& opt) {
  const G65File f = read_g65_case(sw.case_file);
  std::vector<long> seeds = sw.seeds;
  if (seeds.empty())
    seeds.push_back(0); // the case's own seed(s)
  std::vector<SweepRow> rows;
  for (long s : seeds) {
    say(opt, fmt::format("sweep {} (seed {}): {} runs", sw.name,
                         s > 0 ? std::to_string(s) : "of the case", f.runs.size()));
    for (SweepRow& r : runner::run_sweep(
             s > 0 ? sweep_variant(f, s, 1.0) : f,
             opt.out / "sweeps" / (s > 0 ? fmt::format("{}_seed{}", sw.name, s) : sw.name),
             {opt.quiet, opt.resume, opt.jobs}, "sweep " + sw.name))
      rows.push_back(std::move(r));
  }
  return rows;
}

void check_claims(const FigureSpec& f, const std::vector<WearClaimSpec>& claims,
                  const std::vector<SweepRow>& rows, FigureResult& res) {
  for (const std::string& id : f.claims) {
    const WearClaimSpec* found = nullptr;
    for (const WearClaimSpec& c : claims)
      if (c.id == id && c.across == f.x && c.series == f.series) {
        found = &c;
        break;
      }
    if (!found)
      throw std::runtime_error(fmt::format(
          "figure {}: no claim {} across {} by {} in the claims file", f.id, id, f.x, f.series));
    const ClaimOutcome o = check_claim(*found, rows, col::volume_loss);
    res.claims.push_back({id, found->check, o.holds, o.verdict, o.detail});
  }
}

// The figures' CSVs, declared once; the writers below make their headers and lines from these.
struct CurveRow {
  const std::string& value;
  double x, mean, sd;
  int runs;
};
struct StrainMapRow {
  double x_m, y_m, msdm, fem;
};
struct PhaseRow {
  int i, j, particle;
};
struct FrameRow {
  std::size_t frame;
  std::string file;
};

const std::vector<reports::CsvColumn<CurveRow>>& curve_columns() {
  using R = CurveRow;
  static const std::vector<reports::CsvColumn<R>> cols = {
      {"{series}", "", "the series' value (e.g. the material)", [](const R& r) { return r.value; }},
      {"{x}", "as the swept key", "the swept value",
       [](const R& r) { return fmt::format("{:.9g}", r.x); }},
      {"{y}_mean", "as the measure (e.g. mm^3)", "the measure's mean over the runs at that value",
       [](const R& r) { return fmt::format("{:.9g}", r.mean); }},
      {"{y}_sd", "as the measure", "its standard deviation over the runs (0 with one run)",
       [](const R& r) { return fmt::format("{:.6g}", r.sd); }},
      {"runs", "", "the runs averaged (the seeds)",
       [](const R& r) { return fmt::format("{}", r.runs); }},
  };
  return cols;
}

const std::vector<reports::CsvColumn<StrainMapRow>>& strain_map_columns() {
  using R = StrainMapRow;
  static const std::vector<reports::CsvColumn<R>> cols = {
      {"x_m", "m", "the site's reference x",
       [](const R& r) { return fmt::format("{:.9g}", r.x_m); }},
      {"y_m", "m", "its reference y", [](const R& r) { return fmt::format("{:.9g}", r.y_m); }},
      {"tr_eps_msdm", "", "MSDM's volumetric strain at the site",
       [](const R& r) { return fmt::format("{:.9g}", r.msdm); }},
      {"tr_eps_fem", "", "the FEM's (material constants) at the same point",
       [](const R& r) { return fmt::format("{:.9g}", r.fem); }},
  };
  return cols;
}

const std::vector<reports::CsvColumn<PhaseRow>>& phase_columns() {
  using R = PhaseRow;
  static const std::vector<reports::CsvColumn<R>> cols = {
      {"i", "", "the site's column", [](const R& r) { return fmt::format("{}", r.i); }},
      {"j", "", "its row", [](const R& r) { return fmt::format("{}", r.j); }},
      {"particle", "", "1 for a reinforcement site, 0 for matrix",
       [](const R& r) { return fmt::format("{}", r.particle); }},
  };
  return cols;
}

const std::vector<reports::CsvColumn<FrameRow>>& frame_columns() {
  using R = FrameRow;
  static const std::vector<reports::CsvColumn<R>> cols = {
      {"frame", "", "the frame's number in the pass, 1 first",
       [](const R& r) { return fmt::format("{}", r.frame); }},
      {"file", "", "its VTK file, relative to the output folder",
       [](const R& r) { return r.file; }},
  };
  return cols;
}

// A curves figure's header: the declared names with its own keys in place.
std::string curve_header(const FigureSpec& f) {
  std::string h = reports::csv_header(curve_columns());
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"{series}", f.series}, {"{x}", f.x}, {"{y}", f.y}})
    for (std::size_t at; (at = h.find(from)) != std::string::npos;)
      h.replace(at, from.size(), to);
  return h;
}

void curves(const FigureSpec& f, const std::vector<SweepRow>& rows,
            const std::vector<WearClaimSpec>& claims, bool draw, FigureResult& res,
            const fs::path& out) {
  WearClaimSpec sel;
  sel.id = f.id;
  sel.across = f.x;
  sel.series = f.series;
  sel.materials = f.values;
  const std::map<std::string, MeanSeries> s = mean_series(sel, rows, f.y);
  std::vector<reports::ChartSeries> chart;
  std::string csv = curve_header(f);
  std::string got;
  for (std::size_t k = 0; k < f.values.size(); ++k) {
    const std::string& v = f.values[k];
    const MeanSeries& m = s.at(v);
    reports::ChartSeries c{f.labels.at(k), m.x, m.y, m.sd};
    chart.push_back(c);
    for (std::size_t i = 0; i < m.x.size(); ++i)
      csv += reports::csv_line(curve_columns(), CurveRow{v, m.x[i], m.y[i], m.sd[i], m.n[i]});
    got +=
        fmt::format("{}{} {:.3g} -> {:.3g}", got.empty() ? "" : "; ", v, m.y.front(), m.y.back());
  }
  const bool spread = !s.empty() && !s.begin()->second.n.empty() && s.begin()->second.n[0] > 1;
  res.got = fmt::format(
      "{} from {} {:g} to {:g}: {}{}", f.y, f.x, s.begin()->second.x.front(),
      s.begin()->second.x.back(), got,
      spread ? fmt::format(" (means of {} seeds, error bars +-1 sd)", s.begin()->second.n[0])
             : " (one seed)");
  res.csv = "fig" + f.id + ".csv";
  reports::write_text_atomically(out / res.csv, csv);
  check_claims(f, claims, rows, res);
  res.panel = {f.title, f.x_label, f.y_label, chart, f.log_x, false};
  if (draw) {
    res.png = "fig" + f.id + ".png";
    reports::render_line_chart(out / res.png, f.title, f.x_label, f.y_label, chart, f.log_x);
  }
}

void strain_maps(const FigureSpec& f, bool draw, FigureResult& res, const fs::path& out,
                 const FigureOptions& opt) {
  const Progress show = [](const std::string& w) { fmt::print("  {}\n", w); };
  const Comparison c =
      run_comparison("fig" + f.id, f.case_file, FemConstants::material, opt.quiet ? nullptr : show);
  const reports::FieldBlock b = strain_block("fig" + f.id, c.msdm, c.fem, c.whole, c.window);
  std::string csv = reports::csv_header(strain_map_columns());
  for (std::size_t k = 0; k < c.msdm.at.size(); ++k)
    csv += reports::csv_line(strain_map_columns(), StrainMapRow{c.msdm.at[k].x, c.msdm.at[k].y,
                                                                c.msdm.tr_eps[k], c.fem[k]});
  res.csv = "fig" + f.id + ".csv";
  reports::write_text_atomically(out / res.csv, csv);
  // The thesis compared patterns by eye; the suite's goal gate on the contact window is
  // sign agreement >= 95 % (validation/gates.toml).
  const FieldMetrics& w = c.window;
  res.got = fmt::format("contact window: sign agreement {:.1f} %, Pearson r {:.3f}, rel. L2 "
                        "{:.1f} %; whole specimen: sign agreement {:.1f} %",
                        100 * w.sign_agreement, w.pearson_r, 100 * w.rel_l2,
                        100 * c.whole.sign_agreement);
  const bool agree = w.sign_agreement >= 0.95;
  res.claims.push_back({"ch3_strain", "sign agreement >= 95 % in the window", agree,
                        agree ? Verdict::holds : Verdict::does_not_hold, res.got});
  if (draw) {
    res.png = "fig" + f.id + ".png";
    reports::render_strain_comparison(out / res.png, f.title, b);
  }
}

void microstructure(const FigureSpec& f, bool draw, FigureResult& res, const fs::path& out) {
  // The run of the case's own [specimen] fraction (a sweep may start at fraction 0).
  const G65File file = read_g65_case(f.case_file);
  const SweepRun* pick = nullptr;
  for (const SweepRun& r : file.runs)
    if (!pick && r.c.reinforcement_fraction == file.base.reinforcement_fraction)
      pick = &r;
  for (const SweepRun& r : file.runs)
    if (!pick && r.c.reinforcement_fraction > 0.0)
      pick = &r;
  if (!pick)
    throw std::runtime_error("figure " + f.id + ": the case has no reinforcement");
  const G65Case& c = pick->c;
  const ParticleLayout l = place_particles(c.nx, c.ny, c.reinforcement_sites,
                                           c.reinforcement_fraction, microstructure_seed(c));
  reports::FieldBlock b;
  b.name = "fig" + f.id;
  b.nx = c.nx;
  b.ny = c.ny;
  std::vector<double> phase;
  std::string csv = reports::csv_header(phase_columns());
  for (int j = 0; j < c.ny; ++j)
    for (int i = 0; i < c.nx; ++i) {
      b.X.push_back(i * c.lattice.l0_m);
      b.Y.push_back(j * c.lattice.l0_m);
      const int p = l.is_particle[std::size_t(j) * c.nx + i];
      phase.push_back(p);
      csv += reports::csv_line(phase_columns(), PhaseRow{i, j, p});
    }
  b.arrays = {{"particle", phase}};
  res.csv = "fig" + f.id + ".csv";
  reports::write_text_atomically(out / res.csv, csv);
  res.got =
      fmt::format("{} particles of {} x {} sites ({:g} um), {:.1f} % asked, {:.2f} % "
                  "placed, seed {}",
                  l.particles, c.reinforcement_sites, c.reinforcement_sites,
                  c.reinforcement_sites * c.lattice.l0_m * 1e6, 100 * c.reinforcement_fraction,
                  100 * l.achieved_fraction, microstructure_seed(c));
  if (draw) {
    res.png = "fig" + f.id + ".png";
    reports::MapScale phases;
    phases.kind = reports::MapScale::Kind::categorical;
    phases.title = "phase";
    phases.categories = {c.specimen.name, c.reinforcement.name};
    reports::render_maps(out / res.png, f.title, b, {"particle"},
                         {fmt::format("{} in {}", c.reinforcement.name, c.specimen.name)}, {0},
                         {phases});
  }
}

void pass_movie(const FigureSpec& f, bool draw, FigureResult& res, const fs::path& out,
                const FigureOptions& opt) {
  G65File file = read_g65_case(f.case_file);
  const G65Case& c = file.runs.front().c;
  if (c.movie_pass <= 0)
    throw std::runtime_error("figure " + f.id + ": the case writes no movie (output.movie_pass)");
  const std::string folder = "movie_fig" + f.id;
  runner::G65RunOptions ro;
  ro.out = out / folder;
  ro.quiet = opt.quiet;
  ro.resume = opt.resume;
  ro.jobs = opt.jobs;
  if (!(opt.resume && fs::exists(ro.out / "summary.json"))) {
    const int rc = runner::run_g65(file, ro);
    if (rc != 0)
      throw std::runtime_error(fmt::format("figure {}: run stopped with exit code {}", f.id, rc));
  }
  std::vector<fs::path> frames;
  for (const auto& e : fs::directory_iterator(ro.out / "movie"))
    if (e.path().extension() == ".vtu")
      frames.push_back(e.path());
  std::sort(frames.begin(), frames.end());
  if (frames.size() < std::size_t(f.frames))
    throw std::runtime_error(
        fmt::format("figure {}: {} frames written, {} wanted", f.id, frames.size(), f.frames));
  std::vector<fs::path> pick;
  std::vector<std::string> captions;
  std::string csv = reports::csv_header(frame_columns());
  for (int k = 0; k < f.frames; ++k) {
    const std::size_t i = std::size_t(k) * (frames.size() - 1) / std::size_t(f.frames - 1);
    pick.push_back(frames[i]);
    captions.push_back(fmt::format("frame {} of {}", i + 1, frames.size()));
    csv +=
        reports::csv_line(frame_columns(), FrameRow{i + 1, fs::relative(frames[i], out).string()});
  }
  res.csv = "fig" + f.id + ".csv";
  reports::write_text_atomically(out / res.csv, csv);
  res.extra = fmt::format("{}/pass{}.pvd", folder, c.movie_pass);
  const runner::SweepRow row = runner::read_run_row(file.runs.front(), ro.out);
  res.got = fmt::format("pass {} of {} on {} at {:g} N: {} frames in {} (ParaView: open it, colour "
                        "by body, press play); whole run: {} sites worn, sand damage {:.1f} %",
                        c.movie_pass, c.grains, c.specimen.name, c.load_N, frames.size(), res.extra,
                        row.number(col::worn_sites), row.number(col::mean_sand_damage_pct));
  if (draw) {
    res.png = "fig" + f.id + ".png";
    reports::render_frame_strip(out / res.png, f.title, pick, captions);
  }
}

std::string verdicts(const FigureResult& r) {
  if (r.claims.empty())
    return "(not checked: no claim of the suite)";
  std::string s;
  for (const ClaimLine& c : r.claims)
    s += fmt::format("{}{} ({}): **{}**", s.empty() ? "" : "; ", c.id, c.check,
                     verdict_name(c.verdict));
  return s;
}

} // namespace

int run_figures(const FigureSuiteSpec& spec, const FigureOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<const FigureSpec*> chosen;
  for (const std::string& id : opt.only)
    if (std::none_of(spec.figures.begin(), spec.figures.end(),
                     [&](const FigureSpec& f) { return f.id == id; })) {
      std::string known;
      for (const FigureSpec& f : spec.figures)
        known += (known.empty() ? "" : ", ") + f.id;
      throw InputError({spec.file, 0}, "figure", id, "one of the figures' ids: " + known);
    }
  auto wanted = [&](const FigureSpec& f) {
    if (opt.only.empty() || std::find(opt.only.begin(), opt.only.end(), f.id) != opt.only.end())
      return true;
    for (const FigureSpec& g : spec.figures) // drawn beside a chosen figure
      if (std::find(opt.only.begin(), opt.only.end(), g.id) != opt.only.end() &&
          std::find(g.beside.begin(), g.beside.end(), f.id) != g.beside.end())
        return true;
    return false;
  };
  for (const FigureSpec& f : spec.figures)
    if (wanted(f))
      chosen.push_back(&f);
  const WearSuiteSpec claims = read_wear_suite(spec.claims_file);
  for (const FigureSweep& sw : spec.sweeps)
    read_g65_case(sw.case_file);              // every input validated before anything runs
  const reports::OutputFolder claim(opt.out); // then the folder: refused, or locked while we write

  std::string why;
  const bool draw = reports::can_render(why);
  if (!draw)
    say(opt, "msdm-validate figures: " + why + "; writing the CSV files only");

  std::map<std::string, std::vector<SweepRow>> rows;
  std::vector<FigureResult> results;
  int failures = 0;
  for (const FigureSpec* f : chosen) {
    FigureResult r;
    r.spec = f;
    say(opt, fmt::format("figure {}: {}", f->id, f->title));
    if (f->kind == "curves") {
      if (!rows.count(f->sweep))
        for (const FigureSweep& sw : spec.sweeps)
          if (sw.name == f->sweep)
            rows[f->sweep] = run_sweep(sw, opt);
      curves(*f, rows.at(f->sweep), claims.claims, draw, r, opt.out);
    } else if (f->kind == "strain_maps") {
      strain_maps(*f, draw, r, opt.out, opt);
    } else if (f->kind == "microstructure") {
      microstructure(*f, draw, r, opt.out);
    } else {
      pass_movie(*f, draw, r, opt.out, opt);
    }
    if (!r.png.empty()) {
      r.ink = reports::png_ink_fraction(opt.out / r.png);
      if (r.ink < 0.005) {
        r.problem = fmt::format("the PNG is blank ({:.4f} of its pixels differ from the "
                                "background)",
                                r.ink);
        ++failures;
      }
    } else {
      r.problem = "no PNG: " + why;
      ++failures;
    }
    results.push_back(r);
  }
  // Figures with curves of other models beside their own: one PNG with a panel each, and every
  // panel's verdicts, labelled by its figure.
  for (FigureResult& r : results) {
    if (r.spec->beside.empty())
      continue;
    std::vector<reports::ChartPanel> panels{r.panel};
    for (const std::string& id : r.spec->beside)
      for (const FigureResult& o : results)
        if (o.spec->id == id) {
          panels.push_back(o.panel);
          for (ClaimLine c : o.claims) {
            c.id = fmt::format("{} [{}]", c.id, o.spec->title);
            r.claims.push_back(c);
          }
          r.got += fmt::format(". Beside it ({}): {}", o.spec->title, o.got);
        }
    if (draw) {
      reports::render_chart_panels(opt.out / r.png, r.spec->title, panels);
      r.ink = reports::png_ink_fraction(opt.out / r.png);
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // figures.md: one line per figure; figures.json for CI.
  std::string md = "# Thesis figures reproduced by MSDM\n\n";
  md += fmt::format("Written by `msdm-validate figures` from {} ({:.0f} s). Each figure: its PNG, "
                    "the CSV behind it, what the thesis showed, what we got and whether the "
                    "claim holds (the wear suite's checks, {}, on the figure's own runs).\n\n",
                    spec.file, secs, spec.claims_file);
  md += "| thesis figure | files | the thesis showed | we got | claim |\n|---|---|---|---|---|\n";
  nlohmann::json js = reports::summary_header("msdm-validate figures");
  js.update({{"suite", spec.file}, {"seconds", secs}});
  js["figures"] = nlohmann::json::array();
  for (const FigureResult& r : results) {
    const FigureSpec& f = *r.spec;
    std::string files = r.png.empty() ? "(no PNG)" : fmt::format("[PNG]({})", r.png);
    files += fmt::format(", [CSV]({})", r.csv);
    if (!r.extra.empty())
      files += fmt::format(", [ParaView]({})", r.extra);
    md += fmt::format("| {} {} | {} | {} | {} | {} |\n", f.id, f.title, files, f.thesis,
                      csv_cell(r.got), verdicts(r));
    nlohmann::json cj = nlohmann::json::array();
    for (const ClaimLine& c : r.claims)
      cj.push_back({{"id", c.id},
                    {"check", c.check},
                    {"holds", c.holds},
                    {"verdict", verdict_name(c.verdict)},
                    {"detail", c.detail}});
    js["figures"].push_back({{"id", f.id},
                             {"title", f.title},
                             {"png", r.png},
                             {"csv", r.csv},
                             {"csv_schema", "figure_" + f.kind + ".csv"},
                             {"extra", r.extra},
                             {"ink_fraction", r.ink},
                             {"problem", r.problem},
                             {"got", r.got},
                             {"claims", cj}});
  }
  md += "\nClaim details:\n\n";
  for (const FigureResult& r : results)
    for (const ClaimLine& c : r.claims)
      md += fmt::format("- figure {}, {} ({}): {} -- {}\n", r.spec->id, c.id, c.check,
                        verdict_name(c.verdict), c.detail);
  reports::write_text_atomically(opt.out / "figures.md", md);
  reports::write_text_atomically(opt.out / "figures.json", js.dump(2) + "\n");

  if (!opt.gallery.empty()) {
    // The gallery: the PNGs copied beside it and a sentence each.
    const fs::path img = opt.gallery / "gallery";
    fs::create_directories(img);
    std::string g = "# Gallery: the thesis's figures, reproduced\n\n";
    g += "Generated by `msdm-validate figures --gallery` (validation/figures.toml; see "
         "[validation.md](validation.md) and [g65.md](g65.md)); every number is measured on "
         "the runs behind the figure, whose CSV files the command writes beside each PNG. One "
         "global calibration for all figures (docs/g65.md).\n\n";
    for (const FigureResult& r : results) {
      const FigureSpec& f = *r.spec;
      g += fmt::format("## Figure {}: {}\n\n", f.id, f.title);
      if (!r.png.empty()) {
        fs::copy_file(opt.out / r.png, img / r.png, fs::copy_options::overwrite_existing);
        g += fmt::format("![figure {}](gallery/{})\n\n", f.id, r.png);
      }
      g += fmt::format("The thesis showed: {}. We got: {}. Claim: {}.\n\n", f.thesis, r.got,
                       verdicts(r));
    }
    reports::write_text_atomically(opt.gallery / "gallery.md", g);
  }
  for (const FigureResult& r : results)
    if (!r.problem.empty())
      fmt::print(stderr, "msdm-validate figures: figure {}: {}\n", r.spec->id, r.problem);
  say(opt, fmt::format("wrote {}/figures.md ({} figures, {:.0f} s)", opt.out.string(),
                       results.size(), secs));
  if (reports::display_is_broken(draw)) { // everything else is written; the pictures are not
    fmt::print(stderr, "msdm-validate figures: no PNG figures: {}\n", why);
    return 1;
  }
  return failures ? 1 : 0;
}

const std::vector<std::string>& figure_csv_names() {
  static const std::vector<std::string> names = {"figure_curves.csv", "figure_strain_maps.csv",
                                                 "figure_microstructure.csv",
                                                 "figure_pass_movie.csv"};
  return names;
}

std::string figure_csv_markdown(const std::string& name) {
  if (name == "figure_curves.csv")
    return reports::csv_markdown(curve_columns());
  if (name == "figure_strain_maps.csv")
    return reports::csv_markdown(strain_map_columns());
  if (name == "figure_microstructure.csv")
    return reports::csv_markdown(phase_columns());
  if (name == "figure_pass_movie.csv")
    return reports::csv_markdown(frame_columns());
  throw std::logic_error("no declared columns for " + name);
}

const std::vector<reports::JsonKey>& figures_json_keys() {
  using namespace reports::json_types;
  static const std::vector<reports::JsonKey> keys = reports::with_summary_header({
      {"suite", kString, "", "the figure definitions file"},
      {"seconds", kNumber, "s", "wall time"},
      {"figures", kObjects, "", "one entry per figure made, in the file's order"},
      {"figures[].id", kString, "", "the thesis figure number"},
      {"figures[].title", kString, "", "its title"},
      {"figures[].png", kString, "", "its PNG (empty: not drawn, see problem)"},
      {"figures[].csv", kString, "", "the CSV behind it"},
      {"figures[].csv_schema", kString, "", "the CSV's declaration: figure_KIND.csv"},
      {"figures[].extra", kString, "", "a ParaView file for it (a pass's .pvd), or empty"},
      {"figures[].ink_fraction", kNumber, "", "share of the PNG's pixels that are not background"},
      {"figures[].problem", kString, "", "why it could not be drawn, or empty"},
      {"figures[].got", kString, "", "what the toolkit got, in words"},
      {"figures[].claims", kObjects, "", "the claims checked on the figure's runs"},
      {"figures[].claims[].id", kString, "", "the claim"},
      {"figures[].claims[].check", kString, "", "its check (ranking, rises, ...)"},
      {"figures[].claims[].holds", kBoolean, "", "the point verdict as a flag"},
      {"figures[].claims[].verdict", kString, "", "holds, does not hold, unresolved or untestable"},
      {"figures[].claims[].detail", kString, "", "the numbers behind it"},
  });
  return keys;
}

} // namespace msdm::validation
