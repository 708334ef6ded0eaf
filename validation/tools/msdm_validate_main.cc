// msdm-validate: MSDM against the FEM reference, with gates CI can trust.
//   msdm-validate suite   [--suite validation/suite.toml] [--gates validation/gates.toml] --out DIR
//   msdm-validate wear    [--suite validation/wear_suite.toml] [--gates validation/wear_gates.toml]
//   --out DIR msdm-validate compare CASE [--constants lattice|material|both] [--gates FILE] --out
//   DIR
// Exit codes: 0 all gates pass (goals may be unmet), 1 a regression gate failed or a metric
// named by a gate is missing, 2 bad input (nothing written).

#include "figures_report.hpp"
#include "gate_junit.hpp"
#include "msdm/data_dir.hpp"
#include "msdm/g65_case.hpp"
#include "msdm/input_error.hpp"
#include "msdm/version.hpp"
#include "msdm_reports/atomic_file.hpp"
#include "msdm_reports/field_report.hpp"
#include "msdm_reports/output_folder.hpp"
#include "msdm_validation/gates.hpp"
#include "msdm_validation/ladder.hpp"
#include "msdm_validation/strain_suite.hpp"
#include "msdm_validation/wear_suite.hpp"
#include "wear_report.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <deal.II/base/mpi.h>
#include <filesystem>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <thread>
#include <unistd.h>

namespace {

using namespace msdm;
using namespace msdm::validation;
namespace fs = std::filesystem;
using json = nlohmann::json;

bool g_quiet = false;
const auto g_start = std::chrono::steady_clock::now();
void progress(const std::string& what) {
  if (!g_quiet)
    fmt::print(stderr, "[msdm-validate {:6.1f} s] {}\n",
               std::chrono::duration<double>(std::chrono::steady_clock::now() - g_start).count(),
               what);
}

json metrics_json(const FieldMetrics& m) {
  return {{"points", m.points},
          {"rel_l2", m.rel_l2},
          {"pearson_r", m.pearson_r},
          {"max_abs_error", m.max_abs_error},
          {"max_error_at_m", {m.max_error_at.x, m.max_error_at.y}},
          {"sign_agreement", m.sign_agreement},
          {"min_msdm", m.min_a},
          {"min_fem", m.min_b},
          {"min_msdm_at_m", {m.min_a_at.x, m.min_a_at.y}},
          {"min_fem_at_m", {m.min_b_at.x, m.min_b_at.y}},
          {"min_distance_m", m.min_distance_m}};
}

reports::FieldBlock block_of(const std::string& name, const SiteField& f,
                             const std::vector<double>& fem, const FieldMetrics& whole,
                             const FieldMetrics& window) {
  reports::FieldBlock b;
  b.name = name;
  b.nx = f.nx;
  b.ny = f.ny;
  std::vector<double> diff(f.tr_eps.size()), win(f.tr_eps.size());
  for (std::size_t k = 0; k < f.at.size(); ++k) {
    b.X.push_back(f.at[k].x);
    b.Y.push_back(f.at[k].y);
    diff[k] = f.tr_eps[k] - fem[k];
    win[k] = f.window[k] ? 1.0 : 0.0;
  }
  b.arrays = {
      {"tr_eps_msdm", f.tr_eps}, {"tr_eps_fem", fem}, {"difference", diff}, {"in_window", win}};
  for (const auto& [where, m] : {std::pair{"whole", &whole}, std::pair{"window", &window}}) {
    const std::string p = std::string(where) + ".";
    b.numbers.push_back({p + "rel_l2", m->rel_l2});
    b.numbers.push_back({p + "pearson_r", m->pearson_r});
    b.numbers.push_back({p + "max_abs_error", m->max_abs_error});
    b.numbers.push_back({p + "sign_agreement", m->sign_agreement});
    b.numbers.push_back({p + "min_distance_m", m->min_distance_m});
  }
  return b;
}

void render_block(const fs::path& png, const std::string& title, const reports::FieldBlock& b) {
  reports::render_strain_comparison(png, title, b);
}

struct Report {
  std::vector<Comparison> comparisons;
  bool has_convergence = false;
  ConvergenceStudy convergence;
  std::vector<std::string> notes; // comparisons that could not be made, and why
};

int write_report(const Report& rep, const fs::path& out, const std::string& gates_file,
                 bool figures, double seconds) {
  std::map<std::string, double> metrics;
  for (const Comparison& c : rep.comparisons)
    add_metrics(metrics, c);
  if (rep.has_convergence)
    add_metrics(metrics, rep.convergence);
  const std::vector<Gate> gates = gates_file.empty() ? std::vector<Gate>{} : read_gates(gates_file);
  const std::vector<GateResult> results = evaluate_gates(gates, metrics);

  fs::create_directories(out);
  // VTK multiblock: one block per comparison (and per convergence level).
  std::vector<reports::FieldBlock> blocks;
  for (const Comparison& c : rep.comparisons)
    blocks.push_back(block_of(c.name + "_" + role(c.constants), c.msdm, c.fem, c.whole, c.window));
  if (rep.has_convergence)
    for (std::size_t k = 0; k < rep.convergence.refine.size(); ++k)
      blocks.push_back(block_of(
          fmt::format("convergence_{}_r{}", rep.convergence.name, rep.convergence.refine[k]),
          rep.convergence.fields[k], rep.convergence.fem[k], rep.convergence.whole[k],
          rep.convergence.window[k]));
  std::vector<std::pair<std::string, double>> numbers(metrics.begin(), metrics.end());
  std::vector<std::pair<std::string, std::string>> texts;
  for (const GateResult& g : results)
    texts.push_back({"gate." + g.gate.name, to_string(g.status) + ": " + g.message});
  reports::write_multiblock(out / "report.vtm", blocks, numbers, texts);

  std::vector<std::string> pictures;
  std::string why;
  if (figures && reports::can_render(why)) {
    for (std::size_t k = 0; k < rep.comparisons.size(); ++k) {
      const Comparison& c = rep.comparisons[k];
      const std::string f = fmt::format("map_{}_{}.png", c.name, role(c.constants));
      render_block(out / f,
                   fmt::format("{} ({}, FEM with {} constants): window rel. L2 {:.1f} %", c.name,
                               role(c.constants), c.constants, 100 * c.window.rel_l2),
                   blocks[k]);
      pictures.push_back(f);
    }
    if (rep.has_convergence) {
      const ConvergenceStudy& s = rep.convergence;
      reports::Series w{"contact window", {}, {}}, a{"whole block", {}, {}};
      for (std::size_t k = 0; k < s.refine.size(); ++k) {
        w.x.push_back(s.h_m[k] * 1e6);
        w.y.push_back(s.window[k].rel_l2);
        a.x.push_back(s.h_m[k] * 1e6);
        a.y.push_back(s.whole[k].rel_l2);
      }
      reports::render_loglog(out / "convergence.png",
                             fmt::format("MSDM vs fine FEM ({}): observed order {:.2f} (window)",
                                         s.name, s.order_window),
                             "lattice spacing [um]", "relative L2 error of tr(eps)", {w, a});
      pictures.push_back("convergence.png");
    }
  } else if (figures) {
    fmt::print(stderr, "msdm-validate: figures skipped: {}\n", why);
  }

  // summary.json
  json j;
  j["tool"] = "msdm-validate";
  j["version"] = MSDM_VERSION;
  j["seconds"] = seconds;
  j["metrics"] = metrics;
  j["comparisons"] = json::array();
  for (const Comparison& c : rep.comparisons)
    j["comparisons"].push_back({{"name", c.name},
                                {"role", role(c.constants)},
                                {"fem_constants", c.constants},
                                {"case_file", c.case_file},
                                {"whole", metrics_json(c.whole)},
                                {"window", metrics_json(c.window)},
                                {"msdm_iterations", c.msdm_iterations},
                                {"msdm_seconds", c.msdm_seconds},
                                {"fem_seconds", c.fem_seconds},
                                {"fem_dofs", c.fem_dofs}});
  if (rep.has_convergence) {
    const ConvergenceStudy& s = rep.convergence;
    json levels = json::array();
    for (std::size_t k = 0; k < s.refine.size(); ++k)
      levels.push_back({{"refine", s.refine[k]},
                        {"spacing_m", s.h_m[k]},
                        {"window", metrics_json(s.window[k])},
                        {"whole", metrics_json(s.whole[k])}});
    j["convergence"] = {{"name", s.name},
                        {"case_file", s.case_file},
                        {"fem_constants", s.constants},
                        {"fem_refine", s.fem_refine},
                        {"fem_dofs", s.fem_dofs},
                        {"levels", levels},
                        {"order_window", s.order_window},
                        {"order_whole", s.order_whole},
                        {"gci_mean_tr_eps", s.gci_mean_tr_eps.valid
                                                ? json(s.gci_mean_tr_eps.gci_fine)
                                                : json(nullptr)}};
  }
  j["notes"] = rep.notes;
  j["gates"] = json::array();
  for (const GateResult& g : results)
    j["gates"].push_back({{"name", g.gate.name},
                          {"kind", g.gate.kind},
                          {"metric", g.gate.metric},
                          {"status", to_string(g.status)},
                          {"value", g.value},
                          {"message", g.message},
                          {"why", g.gate.why}});
  j["figures"] = pictures;
  reports::write_text_atomically(out / "summary.json", j.dump(2) + "\n");

  // summary.md
  std::string md = "# MSDM strain fields against the FEM reference\n\n";
  md += "Volumetric strain tr(eps) at the MSDM block sites. *verification*: FEM given the "
        "lattice's own elastic constants (discretisation error); *validation*: FEM given the "
        "material's E and real Poisson ratio (model-form error). Window: |x| <= 1.5 w and within "
        "1.5 w of the top surface, w the grain width. Metric definitions: docs/validation.md.\n\n";
  md += "| comparison | role | region | rel. L2 | Pearson r | sign agreement | max abs error (at, "
        "um) "
        "| most compressive points apart (um) |\n|---|---|---|---|---|---|---|---|\n";
  for (const Comparison& c : rep.comparisons) {
    std::vector<std::pair<const char*, const FieldMetrics*>> parts = {
        {"whole", &c.whole},
        {"window (old metric, corners in)", &c.window},
        {"window without the corner disks", &c.window_no_corners},
        {"corner disks alone (not a goal)", &c.corners}};
    if (!c.fem_lattice_estimator.empty()) {
      parts.push_back({"window, like with like", &c.like_window});
      parts.push_back({"window without corners, like with like", &c.like_window_no_corners});
    }
    for (const auto& [where, m] : parts)
      md += fmt::format("| {} | {} | {} | {:.2f} % | {:.4f} | {:.1f} % | {:.3g} ({:.0f}, {:.0f}) | "
                        "{:.1f} |\n",
                        c.name, role(c.constants), where, 100 * m->rel_l2, m->pearson_r,
                        100 * m->sign_agreement, m->max_abs_error, m->max_error_at.x * 1e6,
                        m->max_error_at.y * 1e6, m->min_distance_m * 1e6);
  }
  md += "\nCorner disks: two thesis spacings around each grain corner, where tr(eps) is "
        "singular. Like with like: MSDM's own site estimator applied to the FEM's displacements "
        "at the sites, against MSDM (the same-node comparison without the estimator mismatch "
        "at the surface).\n";
  for (const std::string& n : rep.notes)
    md += "\n- " + n;
  if (rep.has_convergence) {
    const ConvergenceStudy& s = rep.convergence;
    md += fmt::format("\n\n## Convergence: {} ({}), against one FEM solution at {} elements per "
                      "spacing ({} dofs), continuum-limit geometry\n\n",
                      s.name, role(s.constants), s.fem_refine, s.fem_dofs);
    md +=
        "| refine | spacing (um) | window rel. L2 (old, corners in) | window without corners | "
        "cell averages | corner disks alone | whole rel. L2 | window sign agreement | min "
        "tr(eps) in window | mean tr(eps) in window |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < s.refine.size(); ++k)
      md += fmt::format("| {} | {:.3g} | {:.2f} % | {:.2f} % | {:.2f} % | {:.2f} % | {:.2f} % | "
                        "{:.1f} % | {:.4e} | {:.4e} |\n",
                        s.refine[k], s.h_m[k] * 1e6, 100 * s.window[k].rel_l2,
                        100 * s.window_no_corners[k].rel_l2, 100 * s.cells[k].rel_l2,
                        100 * s.corners[k].rel_l2, 100 * s.whole[k].rel_l2,
                        100 * s.window[k].sign_agreement, s.min_tr_eps[k], s.mean_tr_eps[k]);
    md += fmt::format("\nObserved order (least squares over the levels): window {:.2f} (old), "
                      "window without corners {:.2f}, cell averages {:.2f}, whole {:.2f}. "
                      "Refinements nest ((nx - 1) r + 1 sites); the continuum is the region the "
                      "sites span. ",
                      s.order_window, s.order_window_no_corners, s.order_cells, s.order_whole);
    if (s.gci_mean_tr_eps.valid)
      md += fmt::format("GCI (Roache/Celik, Fs = 1.25) of the mean tr(eps) in the window on the "
                        "finest lattice: {:.2f} % (apparent order {:.2f}, extrapolated {:.4e}). "
                        "The most compressive strain sits at the grain corner's singularity and "
                        "grows with refinement, so it has no GCI.\n",
                        100 * s.gci_mean_tr_eps.gci_fine, s.gci_mean_tr_eps.order,
                        s.gci_mean_tr_eps.extrapolated);
    else
      md += "GCI not defined: the three values do not converge monotonically.\n";
  }
  if (!results.empty()) {
    md += "\n## Gates (" + gates_file +
          ")\n\n| gate | kind | status | measured |\n|---|---|---|---|\n";
    for (const GateResult& g : results)
      md += fmt::format("| {} | {} | {} | {} |\n", g.gate.name, g.gate.kind, to_string(g.status),
                        g.message);
  }
  if (!pictures.empty()) {
    md += "\n## Figures\n\n";
    for (const std::string& p : pictures)
      md += fmt::format("![{}]({})\n\n", p, p);
  }
  reports::write_text_atomically(out / "summary.md", md);

  const int failed = write_gate_junit(results, out / "junit.xml", "msdm-validate");

  fmt::print("msdm-validate: report in {} (summary.md, summary.json, report.vtm, junit.xml{})\n",
             out.string(), pictures.empty() ? "" : ", PNG figures");
  for (const GateResult& g : results)
    fmt::print("  [{}] {}: {}\n", to_string(g.status), g.gate.name, g.message);
  int unmet = 0;
  for (const GateResult& g : results)
    unmet += g.status == GateStatus::goal_not_met;
  fmt::print("{} passed, {} failed, {} goals not met ({:.0f} s)\n",
             int(results.size()) - failed - unmet, failed, unmet, seconds);
  if (figures && reports::display_is_broken()) { // everything else is written
    fmt::print(stderr, "msdm-validate: no PNG figures: {}\n", why);
    return 1;
  }
  return failed ? 1 : 0;
}

} // namespace

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  CLI::App app{"msdm-validate: MSDM strain fields against the deal.II reference, with gates"};
  app.set_version_flag("--version", std::string("msdm-validate ") + MSDM_VERSION);
  app.require_subcommand(1);
  fs::path out;
  std::string suite_file = "validation/suite.toml", gates_file = "validation/gates.toml", case_file,
              constants = "both";
  bool no_figures = false;
  auto* suite = app.add_subcommand("suite", "run the validation suite and apply the gates");
  suite->add_option("--suite", suite_file, "suite definition (TOML)");
  auto* compare = app.add_subcommand("compare", "compare MSDM and FEM on one case file");
  compare->add_option("case", case_file, "case file (TOML)")->required();
  compare
      ->add_option("--constants", constants,
                   "FEM constants: lattice (verification), "
                   "material (validation) or both")
      ->check(CLI::IsMember({"lattice", "material", "both"}));
  std::string wear_file = "validation/wear_suite.toml", wear_gates = "validation/wear_gates.toml";
  int jobs = int(std::max(1u, std::thread::hardware_concurrency()));
  bool resume = false;
  auto* wear = app.add_subcommand(
      "wear", "run the rubber-wheel sweeps and check the thesis's wear findings (rankings, "
              "trends, robustness, Archard)");
  wear->add_option("--suite", wear_file, "wear suite definition (TOML)");
  wear->add_option("--out", out, "report folder (created if missing)")->required();
  wear->add_option("--gates", wear_gates, "gates file (TOML); empty for none");
  wear->add_option("--jobs", jobs, "runs at once (default: cores)")->check(CLI::Range(1, 1024));
  wear->add_flag("--resume", resume, "reuse finished runs in the report folder");
  wear->add_flag("--quiet", g_quiet, "no progress messages");
  std::string ladder_file = "validation/ladder.toml";
  auto* ladder = app.add_subcommand(
      "ladder", "step from the thesis's program (the thesis-code replica) to the physical model, "
                "one change per rung, checking the chapter-3 claims at every rung");
  ladder->add_option("--ladder", ladder_file, "ladder definition (TOML)");
  ladder->add_option("--out", out, "report folder (created if missing)")->required();
  ladder->add_option("--jobs", jobs, "runs at once (default: cores)")->check(CLI::Range(1, 1024));
  ladder->add_flag("--resume", resume, "reuse finished runs in the report folder");
  ladder->add_flag("--quiet", g_quiet, "no progress messages");
  std::string figures_file = "validation/figures.toml";
  fs::path gallery;
  std::vector<std::string> figure_ids;
  auto* figures = app.add_subcommand(
      "figures", "reproduce the thesis's figures: PNG + CSV each, figures.md with the verdicts");
  figures->add_option("ids", figure_ids, "figure ids to make (default: all), e.g. 3-5 5-2");
  figures->add_option("--suite", figures_file, "figure definitions (TOML)");
  figures->add_option("--out", out, "output folder (created if missing)")->required();
  figures->add_option("--gallery", gallery,
                      "also write gallery.md and gallery/*.png into this folder (e.g. docs)");
  figures->add_option("--jobs", jobs, "runs at once (default: cores)")->check(CLI::Range(1, 1024));
  figures->add_flag("--resume", resume, "reuse finished runs in the output folder");
  figures->add_flag("--quiet", g_quiet, "no progress messages");
  fs::path report_folder;
  auto* summary = app.add_subcommand(
      "summary", "print the verdict table of a written wear report as Markdown (the README's "
                 "results table is this)");
  summary->add_option("report", report_folder, "wear report folder (msdm-validate wear --out)")
      ->required();
  for (auto* sc : {suite, compare}) {
    sc->add_option("--out", out, "report folder (created if missing)")->required();
    sc->add_option("--gates", gates_file,
                   sc == suite ? "gates file (TOML); empty for none"
                               : "gates file (TOML) to apply (default: none for one case)");
    sc->add_flag("--no-figures", no_figures, "do not render PNG figures");
    sc->add_flag("--quiet", g_quiet, "no progress messages");
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  // One case is not the suite: `compare` applies gates only when a gates file is named (the
  // suite's gates refer to metrics of comparisons that one case does not compute).
  if (*compare && compare->count("--gates") == 0)
    gates_file.clear();
  // The shipped inputs are found from any folder (msdm/data_dir.hpp).
  for (std::string* f :
       {&suite_file, &gates_file, &case_file, &wear_file, &wear_gates, &ladder_file, &figures_file})
    *f = shipped_file(*f);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    if (*summary) {
      fmt::print("{}", wear_verdict_table(report_folder));
      return 0;
    }
    if (*figures) {
      const FigureSuiteSpec spec = read_figure_suite(figures_file);
      FigureOptions fo;
      fo.out = out;
      fo.gallery = gallery;
      fo.only = figure_ids;
      fo.jobs = jobs;
      fo.resume = resume;
      fo.quiet = g_quiet;
      return run_figures(spec, fo);
    }
    if (*ladder) {
      const LadderSpec spec = read_ladder(ladder_file);
      const reports::OutputFolder claim(out);
      const std::vector<LadderRow> rows = run_ladder(spec, {out.string(), jobs, resume, g_quiet});
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return write_ladder_report(spec, rows, out.string(), secs);
    }
    if (*wear) {
      if (!wear_gates.empty())
        read_gates(wear_gates);
      const WearSuiteSpec spec = read_wear_suite(wear_file);
      for (const WearSweepSpec& sw : spec.sweeps)
        read_g65_case(sw.case_file);
      const reports::OutputFolder claim(out);
      WearSuiteOptions wo{out.string(), jobs, resume, g_quiet};
      const WearSuiteResult res = run_wear_suite(spec, wo);
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return write_wear_report(spec, res, out, wear_gates, secs);
    }
    // Everything that reads input is validated before any solver runs, the output folder too.
    if (!gates_file.empty())
      read_gates(gates_file);
    if (*suite)
      for (const auto& item : read_suite(suite_file).comparisons)
        read_case(item.case_file);
    else
      read_case(case_file);
    const reports::OutputFolder claim(out);
    Report rep;
    auto add = [&](const std::string& name, const std::string& file, const std::string& c) {
      try {
        rep.comparisons.push_back(run_comparison(name, file, c, progress));
      } catch (const InputError& e) {
        if (std::string(e.what()).find("no shear stiffness") == std::string::npos)
          throw;
        rep.notes.push_back(fmt::format("{}: no {} comparison: {}", name, role(c), e.what()));
      }
    };
    if (*suite) {
      const SuiteSpec spec = read_suite(suite_file);
      for (const auto& item : spec.comparisons)
        read_case(item.case_file);
      for (const auto& item : spec.comparisons)
        for (const std::string& c : item.constants)
          add(item.name, item.case_file, c);
      for (const auto& item : spec.dynamic) {
        for (const std::string& c : item.constants)
          rep.comparisons.push_back(run_dynamic_snapshot(item.name, item.case_file, c, progress));
        rep.notes.push_back(fmt::format(
            "{}: MSDM during a rubber-wheel pass ({}), the grain at the contact centre, "
            "against the FEM of the same grain pressed statically with the wheel's load there",
            item.name, item.case_file));
      }
      if (spec.has_convergence) {
        rep.convergence = run_convergence(spec, progress);
        rep.has_convergence = true;
      }
    } else {
      read_case(case_file);
      const std::string name = fs::path(case_file).stem().string();
      for (const std::string c : {"lattice", "material"})
        if (constants == "both" || constants == c)
          add(name, case_file, c);
    }
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return write_report(rep, out, gates_file, !no_figures, secs);
  } catch (const InputError& e) {
    fmt::print(stderr, "msdm-validate: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "msdm-validate: failed: {}\n", e.what());
    return 1;
  }
}
