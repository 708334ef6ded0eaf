#include "strain_report.hpp"

#include "gate_junit.hpp"
#include "msdm/case_spec.hpp"
#include "msdm_fem/case_setup.hpp"
#include "msdm_reports/atomic_file.hpp"
#include "msdm_reports/field_report.hpp"
#include "msdm_reports/output_folder.hpp"
#include "msdm_reports/summary_header.hpp"
#include "msdm_validation/gates.hpp"
#include "msdm_validation/strain_blocks.hpp"

#include <algorithm>
#include <chrono>
#include <fmt/format.h>
#include <map>
#include <nlohmann/json.hpp>

namespace msdm::validation {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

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

void render_block(const fs::path& png, const std::string& title, const reports::FieldBlock& b) {
  reports::render_strain_comparison(png, title, b);
}

} // namespace

namespace {
using namespace reports::json_types;
using reports::JsonKey;
using reports::KeyScope;

// metrics_json()'s keys under 'prefix'.
void add_field_metrics(std::vector<JsonKey>& keys, const std::string& prefix) {
  auto key = [&](const char* name, std::string_view type, std::string_view unit,
                 std::string_view meaning) {
    keys.push_back({prefix + "." + name, type, unit, meaning});
  };
  key("points", kInteger, "", "sites compared");
  key("rel_l2", kNumber, "", "relative L2 error of MSDM's tr(eps) against the FEM's");
  key("pearson_r", kNumber, "", "Pearson correlation of the two fields");
  key("max_abs_error", kNumber, "", "largest absolute difference of tr(eps)");
  key("max_error_at_m", kNumbers, "m", "where: x, y");
  key("sign_agreement", kNumber, "", "fraction of sites where the signs agree");
  key("min_msdm", kNumber, "", "MSDM's smallest tr(eps) (largest compression)");
  key("min_fem", kNumber, "", "the FEM's smallest tr(eps)");
  key("min_msdm_at_m", kNumbers, "m", "where MSDM's is: x, y");
  key("min_fem_at_m", kNumbers, "m", "where the FEM's is: x, y");
  key("min_distance_m", kNumber, "m", "distance between the two minima");
}

std::vector<JsonKey> declare_strain_summary() {
  std::vector<JsonKey> k = reports::with_summary_header({
      {"seconds", kNumber, "s", "wall time of the report"},
      {"metrics", kObject, "", "every metric by name, as the gates name them", KeyScope::open},
      {"comparisons", kObjects, "", "one entry per comparison and FEM constants"},
      {"comparisons[].name", kString, "", "the comparison's name"},
      {"comparisons[].role", kString, "", "verification (lattice constants) or validation"},
      {"comparisons[].fem_constants", kString, "", "lattice or material"},
      {"comparisons[].case_file", kString, "", "the case compared"},
      {"comparisons[].whole", kObject, "", "metrics over the whole block"},
  });
  add_field_metrics(k, "comparisons[].whole");
  k.push_back({"comparisons[].window", kObject, "", "metrics in the contact window"});
  add_field_metrics(k, "comparisons[].window");
  const std::vector<JsonKey> more = {
      {"comparisons[].msdm_iterations", kInteger, "", "MSDM's solver iterations (or steps)"},
      {"comparisons[].msdm_seconds", kNumber, "s", "MSDM's wall time"},
      {"comparisons[].fem_seconds", kNumber, "s", "the FEM's wall time"},
      {"comparisons[].fem_dofs", kInteger, "", "the FEM's degrees of freedom"},
      {"convergence", kObjects, "", "the suite's lattice-refinement studies (none: empty)"},
      {"convergence[].name", kString, "", "its comparison"},
      {"convergence[].case_file", kString, "", "its case"},
      {"convergence[].load_factor", kNumber, "", "the case's grain force times this"},
      {"convergence[].force_N", kNumber, "N", "the grain force it ran with"},
      {"convergence[].fem_constants", kString, "", "lattice or material"},
      {"convergence[].fem_refine", kInteger, "", "the fine FEM's elements per coarsest spacing"},
      {"convergence[].fem_dofs", kInteger, "", "the fine FEM's degrees of freedom"},
      {"convergence[].levels", kObjects, "", "one entry per lattice refinement"},
      {"convergence[].levels[].refine", kInteger, "", "lattice refinement"},
      {"convergence[].levels[].spacing_m", kNumber, "m", "lattice spacing"},
      {"convergence[].levels[].window", kObject, "", "metrics in the contact window"},
  };
  k.insert(k.end(), more.begin(), more.end());
  add_field_metrics(k, "convergence[].levels[].window");
  k.push_back({"convergence[].levels[].whole", kObject, "", "metrics over the whole block"});
  add_field_metrics(k, "convergence[].levels[].whole");
  const std::vector<JsonKey> rest = {
      {"convergence[].order_window", kNumber, "", "observed order of the window's rel_l2"},
      {"convergence[].order_whole", kNumber, "", "observed order of the whole block's rel_l2"},
      {"convergence[].order_window_no_corners", kNumber, "",
       "observed order of the window's rel_l2 without the corner disks"},
      {"convergence[].order_cells", kNumber, "", "observed order of the cell averages' rel_l2"},
      {"convergence[].order_cells_no_corners", kNumber, "",
       "the same without the cells that touch a corner disk"},
      {"convergence[].gci_mean_tr_eps", kNumberOrNull, "",
       "grid convergence index of the mean tr(eps), finest level (null: not monotone)"},
      {"notes", kStrings, "", "comparisons that could not be made, and why; other remarks"},
      {"gates", kObjects, "", "one entry per gate of the gates file"},
      {"gates[].name", kString, "", "the gate"},
      {"gates[].kind", kString, "", "regression (fails the run) or goal"},
      {"gates[].metric", kString, "", "the metric it reads"},
      {"gates[].status", kString, "", "pass, FAIL, goal not met or missing"},
      {"gates[].value", kNumberOrNull, "", "the metric's value (null: missing)"},
      {"gates[].message", kString, "", "the verdict in words"},
      {"gates[].why", kString, "", "why the gate exists"},
      {"figures", kStrings, "", "the PNG files drawn"},
  };
  k.insert(k.end(), rest.begin(), rest.end());
  return k;
}
} // namespace

const std::vector<JsonKey>& strain_summary_keys() {
  static const std::vector<JsonKey> keys = declare_strain_summary();
  return keys;
}

int write_strain_report(const StrainReport& rep, const fs::path& out, const std::string& gates_file,
                        bool figures, double seconds) {
  std::map<std::string, double> metrics;
  for (const Comparison& c : rep.comparisons)
    add_metrics(metrics, c);
  for (const ConvergenceStudy& s : rep.convergence)
    add_metrics(metrics, s);
  const std::vector<Gate> gates = gates_file.empty() ? std::vector<Gate>{} : read_gates(gates_file);
  const std::vector<GateResult> results = evaluate_gates(gates, metrics);

  fs::create_directories(out);
  // VTK multiblock: one block per comparison (and per convergence level).
  std::vector<reports::FieldBlock> blocks;
  for (const Comparison& c : rep.comparisons)
    blocks.push_back(strain_block(c.name + "_" + role(c.constants), c.msdm, c.fem, c.whole,
                                  c.window, c.msdm_grain_frame, c.msdm_time_window,
                                  c.msdm_at_rest));
  for (const ConvergenceStudy& s : rep.convergence)
    for (std::size_t k = 0; k < s.refine.size(); ++k)
      blocks.push_back(strain_block(fmt::format("convergence_{}_r{}", s.name, s.refine[k]),
                                    s.fields[k], s.fem[k], s.whole[k], s.window[k]));
  std::vector<std::pair<std::string, double>> numbers(metrics.begin(), metrics.end());
  std::vector<std::pair<std::string, std::string>> texts;
  for (const GateResult& g : results)
    texts.push_back({"gate." + g.gate.name, to_string(g.status) + ": " + g.message});
  reports::write_multiblock(out / "report.vtm", blocks, numbers, texts);

  std::vector<std::string> pictures;
  std::string why;
  const bool drew = figures && reports::can_render(why);
  if (drew) {
    for (std::size_t k = 0; k < rep.comparisons.size(); ++k) {
      const Comparison& c = rep.comparisons[k];
      const std::string f = fmt::format("map_{}_{}.png", c.name, role(c.constants));
      render_block(out / f,
                   fmt::format("{} ({}, FEM with {} constants): window rel. L2 {:.1f} %", c.name,
                               role(c.constants), to_string(c.constants), 100 * c.window.rel_l2),
                   blocks[k]);
      pictures.push_back(f);
    }
    for (const ConvergenceStudy& s : rep.convergence) {
      const std::vector<std::pair<const char*, const std::vector<FieldMetrics>*>> curves = {
          {"window, corners in (old)", &s.window},
          {"window without corners", &s.window_no_corners},
          {"cell averages", &s.cells},
          {"cell averages without corners", &s.cells_no_corners},
          {"whole block", &s.whole}};
      std::vector<reports::Series> series;
      for (const auto& [label, m] : curves) {
        reports::Series c{label, {}, {}};
        for (std::size_t k = 0; k < s.refine.size(); ++k) {
          c.x.push_back(s.h_m[k] * 1e6);
          c.y.push_back((*m)[k].rel_l2);
        }
        series.push_back(std::move(c));
      }
      const std::string f = fmt::format("convergence_{}.png", s.name);
      reports::render_loglog(
          out / f,
          fmt::format("MSDM vs fine FEM ({}, load x {:g}): order {:.2f} without corners", s.name,
                      s.load_factor, s.order_window_no_corners),
          "lattice spacing [um]", "relative L2 error of tr(eps)", series);
      pictures.push_back(f);
    }
  } else if (figures) {
    fmt::print(stderr, "msdm-validate: figures skipped: {}\n", why);
  }

  // summary.json
  json j = reports::summary_header("msdm-validate");
  j["seconds"] = seconds;
  j["metrics"] = metrics;
  j["comparisons"] = json::array();
  for (const Comparison& c : rep.comparisons)
    j["comparisons"].push_back({{"name", c.name},
                                {"role", role(c.constants)},
                                {"fem_constants", to_string(c.constants)},
                                {"case_file", c.case_file},
                                {"whole", metrics_json(c.whole)},
                                {"window", metrics_json(c.window)},
                                {"msdm_iterations", c.msdm_iterations},
                                {"msdm_seconds", c.msdm_seconds},
                                {"fem_seconds", c.fem_seconds},
                                {"fem_dofs", c.fem_dofs}});
  j["convergence"] = json::array();
  for (const ConvergenceStudy& s : rep.convergence) {
    json levels = json::array();
    for (std::size_t k = 0; k < s.refine.size(); ++k)
      levels.push_back({{"refine", s.refine[k]},
                        {"spacing_m", s.h_m[k]},
                        {"window", metrics_json(s.window[k])},
                        {"whole", metrics_json(s.whole[k])}});
    j["convergence"].push_back(
        {{"name", s.name},
         {"case_file", s.case_file},
         {"load_factor", s.load_factor},
         {"force_N", s.force_N},
         {"fem_constants", to_string(s.constants)},
         {"fem_refine", s.fem_refine},
         {"fem_dofs", s.fem_dofs},
         {"levels", levels},
         {"order_window", s.order_window},
         {"order_whole", s.order_whole},
         {"order_window_no_corners", s.order_window_no_corners},
         {"order_cells", s.order_cells},
         {"order_cells_no_corners", s.order_cells_no_corners},
         {"gci_mean_tr_eps",
          s.gci_mean_tr_eps.valid ? json(s.gci_mean_tr_eps.gci_fine) : json(nullptr)}});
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
    if (!c.msdm_grain_frame.empty()) {
      parts.push_back({"window, grain-frame average", &c.grain_frame_window});
      parts.push_back(
          {"window without corners, grain-frame average", &c.grain_frame_window_no_corners});
    }
    if (!c.msdm_time_window.empty()) {
      parts.push_back({"window, time average", &c.time_window_window});
      parts.push_back({"window without corners, time average", &c.time_window_window_no_corners});
    }
    if (!c.msdm_at_rest.empty()) {
      parts.push_back({"window, against the lattice at rest (not the FEM)", &c.at_rest_window});
      parts.push_back({"window without corners, against the lattice at rest (not the FEM)",
                       &c.at_rest_window_no_corners});
      parts.push_back({"window, the lattice at rest against the FEM", &c.at_rest_fem_window});
      parts.push_back({"window without corners, the lattice at rest against the FEM",
                       &c.at_rest_fem_window_no_corners});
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
  for (const Comparison& c : rep.comparisons)
    if (!c.msdm_grain_frame.empty()) {
      md += fmt::format(
          "Grain-frame average: the specimen's field sampled each time the grain's centre "
          "reaches a site column, {} samples from {} spacings before the contact centre to {} "
          "after, each shifted back by the columns the grain has moved, averaged; a field moving "
          "with the grain is unchanged by it, ringing not locked to the grain averages down "
          "(docs/validation.md). The other rows are the instant the grain's centre reaches the "
          "contact centre.\n",
          c.grain_frame_samples, (c.grain_frame_samples - 1) / 2, (c.grain_frame_samples - 1) / 2);
      md += fmt::format(
          "Time average: the snapshot's field averaged over every step while the grain's centre "
          "is within {:g} of a spacing of the contact centre (the grain's ringing on its contact "
          "springs, about a megahertz, averaged out; docs/g65.md).\n",
          kTimeWindowSpacings / 2);
      md += "The lattice at rest: the snapshot's static counterpart (the same grain pressed with "
            "the same load at the contact centre) relaxed on the snapshot's own lattice; the "
            "snapshot against it is what the dynamics add, it against the FEM is the lattice's "
            "static error, which the snapshot's comparison with the FEM also holds.\n";
      md += "The grain's contact force: what the grain does to the specimen at each sample, the "
            "sum of the forces the specimen's sites hold (their bonds' cancel), against the "
            "load its static counterpart's grain is pressed with.\n";
      for (const Comparison& d : rep.comparisons) {
        if (d.grain_contact_fy_N.empty() || d.constants != c.constants)
          continue;
        const auto& fy = d.grain_contact_fy_N;
        const auto& fx = d.grain_contact_fx_N;
        double my = 0, mx = 0;
        for (std::size_t k = 0; k < fy.size(); ++k) {
          my += fy[k] / double(fy.size());
          mx += fx[k] / double(fx.size());
        }
        md += fmt::format("- {}: down {:.3f} N at the instant, {:.3f}-{:.3f} N over the samples "
                          "(mean {:.3f}), against {:.3f} N at rest; along the pass {:+.3f} N at "
                          "the instant (mean {:+.3f}); the wheel's load on the grain {:.3f} N "
                          "at the instant, {:.3f}-{:.3f} N over the samples; the contact force's "
                          "time average {:.3f} N over {} steps\n",
                          d.name, fy[fy.size() / 2], *std::min_element(fy.begin(), fy.end()),
                          *std::max_element(fy.begin(), fy.end()), my, d.grain_load_N,
                          fx[fx.size() / 2], mx, d.wheel_on_grain_N[fy.size() / 2],
                          *std::min_element(d.wheel_on_grain_N.begin(), d.wheel_on_grain_N.end()),
                          *std::max_element(d.wheel_on_grain_N.begin(), d.wheel_on_grain_N.end()),
                          d.time_window_contact_fy_N, d.time_window_steps);
      }
      break;
    }
  for (const std::string& n : rep.notes)
    md += "\n- " + n;
  for (const ConvergenceStudy& s : rep.convergence) {
    md += fmt::format("\n\n## Convergence: {} ({}), against one FEM solution at {} elements per "
                      "spacing ({} dofs), continuum-limit geometry\n\n",
                      s.name, role(s.constants), s.fem_refine, s.fem_dofs);
    md += s.load_factor == 1.0
              ? fmt::format("At the case's load ({:g} N on the grain).\n\n", s.force_N)
              : fmt::format("At {:g} times the case's load ({:g} N on the grain): the linear "
                            "limit, where the lattice's contact springs barely tilt "
                            "(docs/validation.md, \"The linear limit\").\n\n",
                            s.load_factor, s.force_N);
    md += "| refine | spacing (um) | window rel. L2 (old, corners in) | window without corners | "
          "cell averages | cell averages without corners | corner disks alone | whole rel. L2 | "
          "window sign agreement | min tr(eps) in window | mean tr(eps) in window "
          "|\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < s.refine.size(); ++k)
      md += fmt::format("| {} | {:.3g} | {:.2f} % | {:.2f} % | {:.2f} % | {:.2f} % | {:.2f} % | "
                        "{:.2f} % | {:.1f} % | {:.4e} | {:.4e} |\n",
                        s.refine[k], s.h_m[k] * 1e6, 100 * s.window[k].rel_l2,
                        100 * s.window_no_corners[k].rel_l2, 100 * s.cells[k].rel_l2,
                        100 * s.cells_no_corners[k].rel_l2, 100 * s.corners[k].rel_l2,
                        100 * s.whole[k].rel_l2, 100 * s.window[k].sign_agreement, s.min_tr_eps[k],
                        s.mean_tr_eps[k]);
    md += fmt::format("\nObserved order (least squares over the levels): window {:.2f} (old), "
                      "window without corners {:.2f}, cell averages {:.2f} (without corners "
                      "{:.2f}), whole {:.2f}. "
                      "Refinements nest ((nx - 1) r + 1 sites); the continuum is the region the "
                      "sites span. ",
                      s.order_window, s.order_window_no_corners, s.order_cells,
                      s.order_cells_no_corners, s.order_whole);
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
  if (figures && reports::display_is_broken(drew)) { // everything else is written
    fmt::print(stderr, "msdm-validate: no PNG figures: {}\n", why);
    return 1;
  }
  return failed ? 1 : 0;
}

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// One comparison into the report; a lattice without a continuum counterpart for these constants
// (fem::NoContinuumForLattice, a typed reason) is a note.
void add_comparison(StrainReport& rep, const std::string& name, const std::string& file,
                    FemConstants constants, Progress progress) {
  try {
    rep.comparisons.push_back(run_comparison(name, file, constants, progress));
  } catch (const fem::NoContinuumForLattice& e) {
    rep.notes.push_back(fmt::format("{}: no {} comparison: {}", name, role(constants), e.what()));
  }
}
} // namespace

int run_strain_suite(const std::string& suite_file, const std::string& gates_file,
                     const fs::path& out, bool figures, Progress progress) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!gates_file.empty())
    read_gates(gates_file);
  const SuiteSpec spec = read_suite(suite_file);
  for (const auto& item : spec.comparisons)
    read_case(item.case_file);
  const reports::OutputFolder claim(out);
  StrainReport rep;
  for (const auto& item : spec.comparisons)
    for (const FemConstants c : item.constants)
      add_comparison(rep, item.name, item.case_file, c, progress);
  for (const auto& item : spec.dynamic) {
    for (const FemConstants c : item.constants)
      rep.comparisons.push_back(run_dynamic_snapshot(item.name, item.case_file, c, progress));
    rep.notes.push_back(fmt::format(
        "{}: MSDM during a rubber-wheel pass ({}), the grain at the contact centre, "
        "against the FEM of the same grain pressed statically with the wheel's load there",
        item.name, item.case_file));
  }
  for (const ConvergenceSpec& c : spec.convergence)
    rep.convergence.push_back(run_convergence(c, progress));
  return write_strain_report(rep, out, gates_file, figures, seconds_since(t0));
}

int run_strain_compare(const std::string& case_file, const std::string& constants,
                       const std::string& gates_file, const fs::path& out, bool figures,
                       Progress progress) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!gates_file.empty())
    read_gates(gates_file);
  read_case(case_file);
  const reports::OutputFolder claim(out);
  StrainReport rep;
  const std::string name = fs::path(case_file).stem().string();
  for (const FemConstants c : {FemConstants::lattice, FemConstants::material})
    if (constants == "both" || constants == to_string(c))
      add_comparison(rep, name, case_file, c, progress);
  return write_strain_report(rep, out, gates_file, figures, seconds_since(t0));
}

} // namespace msdm::validation
