#include "wear_report.hpp"

#include "gate_junit.hpp"
#include "msdm/g65_case.hpp"
#include "msdm/input_error.hpp"
#include "msdm_reports/atomic_file.hpp"
#include "msdm_reports/output_folder.hpp"
#include "msdm_reports/summary_header.hpp"
#include "msdm_validation/gates.hpp"

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>

namespace msdm::validation {

namespace {
std::string verdict(const ClaimOutcome& o) {
  return verdict_name(o.verdict);
}
std::string csv_cell(std::string s) {
  for (char& ch : s)
    if (ch == ',' || ch == '\n')
      ch = ';';
  return s;
}
} // namespace

const std::vector<reports::CsvColumn<ClaimCsvRow>>& claims_columns() {
  using R = ClaimCsvRow;
  static const std::vector<reports::CsvColumn<R>> cols = {
      {"claim", "", "findings.csv row", [](const R& r) { return r.o.id; }},
      {"check", "", "ranking, linear, rises, falls, flat, interior_max, sand_hardness, converges",
       [](const R& r) { return r.o.check; }},
      {"sweep", "", "the suite's sweep the claim is checked on",
       [](const R& r) { return r.o.sweep; }},
      {"variant", "", "base, a robustness variant (seed s, dt x f, entry spread S) or Archard",
       [](const R& r) { return r.archard ? std::string("Archard") : r.o.variant; }},
      {"holds", "", "1 when the verdict on the point values is holds",
       [](const R& r) { return std::string(r.o.holds ? "1" : "0"); }},
      {"verdict", "", "on the point values: holds, does not hold or untestable",
       [](const R& r) { return verdict(r.o); }},
      {"verdict_with_uncertainty", "",
       "base and entry-variant rows: holds, does not hold, unresolved or untestable, with "
       "uncertainty (else empty)",
       [](const R& r) { return r.judged() ? verdict_name(r.o.verdict_u) : std::string(); }},
      {"p_claim", "",
       "base and entry-variant rows: the probability of the claim under the uncertainty "
       "(empty: none)",
       [](const R& r) {
         return r.judged() && std::isfinite(r.o.p_claim) ? fmt::format("{:.3f}", r.o.p_claim)
                                                         : std::string();
       }},
      {"detail", "", "the numbers behind the verdict (commas written as ;)",
       [](const R& r) { return csv_cell(r.o.detail); }},
      {"detail_with_uncertainty", "",
       "base and entry-variant rows: the numbers behind the uncertainty verdict",
       [](const R& r) { return csv_cell(r.judged() ? r.o.detail_u : std::string()); }},
  };
  return cols;
}

const std::vector<runner::JsonKey>& wear_summary_keys() {
  using namespace runner::json_types;
  using S = runner::KeyScope;
  static const std::vector<runner::JsonKey> keys = reports::with_summary_header({
      {"suite", kString, "", "the suite file"},
      {"measure", kString, "", "what the claims judge: `volume_loss` or `wear_rate`"},
      {"u_num_mass_scale", kNumber, "",
       "the mass scale's share of u_num, relative to each wear value (0: not counted)"},
      {"u_num_domain", kNumber, "",
       "the domain's share of u_num, relative to each wear value (0: not counted)"},
      {"u_num_dt", kNumber, "",
       "the time step's share of u_num, relative to each wear value (0: not counted)"},
      {"calibration", kStrings, "", "the global calibration, one line per preset"},
      {"seconds", kNumber, "s", "wall time of the suite"},
      {"claims", kObjects, "", "one entry per claim and variant, as claims.csv's MSDM rows"},
      {"claims[].claim", kString, "", "findings.csv row"},
      {"claims[].check", kString, "", "the check"},
      {"claims[].sweep", kString, "", "the sweep it is checked on"},
      {"claims[].variant", kString, "", "base or a robustness variant"},
      {"claims[].holds", kBoolean, "", "the verdict on the point values is holds"},
      {"claims[].verdict", kString, "", "holds, does not hold or untestable"},
      {"claims[].detail", kString, "", "the numbers behind the verdict"},
      {"claims[].metrics", kObject, "", "the claim's metrics by name", S::open},
      {"claims[].verdict_with_uncertainty", kString, "",
       "base and entry-variant entries: holds, does not hold, unresolved or untestable (the "
       "base's under both entries when the suite has an entry variant)"},
      {"claims[].p_claim", kNumberOrNull, "",
       "base and entry-variant entries: P(claim) (null: no model)"},
      {"claims[].detail_with_uncertainty", kString, "",
       "base and entry-variant entries: the numbers behind it"},
      {"metrics", kObject, "", "wear.<sweep>.<claim>.<metric> and archard.* for the gates",
       S::open},
      {"timings", kObjects, "", "the run time by sweep, as the report's table"},
      {"timings[].sweep", kString, "", "the sweep's folder under sweeps/"},
      {"timings[].runs", kInteger, "", "finished runs"},
      {"timings[].run_seconds", kNumber, "s", "the runs' own wall times, summed"},
      {"timings[].grain_passes", kInteger, "", "runs x grains"},
      {"timings[].steps", kNumber, "", "time steps over the runs"},
      {"gates", kObjects, "", "one entry per gate (empty without a gates file)"},
      {"gates[].name", kString, "", "the gate"},
      {"gates[].kind", kString, "", "goal or regression"},
      {"gates[].status", kString, "", "pass, FAIL, goal not met or missing"},
      {"gates[].value", kNumberOrNull, "", "the measured metric (null: missing)"},
      {"gates[].message", kString, "", "the measurement against the gate, in words"},
      {"gates[].why", kString, "", "why the gate exists"},
  });
  return keys;
}

int write_wear_report(const WearSuiteSpec& spec, const WearSuiteResult& res,
                      const std::filesystem::path& out, const std::string& gates_file,
                      double seconds) {
  std::vector<GateResult> gates;
  if (!gates_file.empty())
    gates = evaluate_gates(read_gates(gates_file), res.metrics);

  std::string md = "# MSDM wear against the thesis's findings\n\n";
  md += fmt::format(
      "Claims: cases/experiments/findings.csv. Checks: docs/g65.md. Each claim is evaluated on "
      "{} of its sweep (sand damage for sand_hardness); robustness re-runs the sweep with other "
      "seeds and a smaller dt{}; Archard is wear ~ load / hardness (HRC of Table 5-1).\n\n"
      "Calibration (one global set, docs/g65.md):\n\n",
      spec.measure == runner::col::wear_rate
          ? "the steady-state wear rate (mm^3/m, after the run-in; each run's batch-means "
            "standard error is its statistical uncertainty)"
          : "the volume loss",
      spec.robustness_entry_spread > 0
          ? fmt::format(", and its physical-preset runs with the grains started over {:g} "
                        "spacings (the entry variant: a verdict with uncertainty that differs "
                        "between the two entries is unresolved)",
                        spec.robustness_entry_spread)
          : "");
  for (const std::string& l : res.calibration_lines)
    md += "- " + l + "\n";
  md += fmt::format(
      "Two verdicts per claim: on the point values as before, and with uncertainty (replicates: "
      "the base sweep and its seed variants; numerics: the dt variant{}; holds or does not hold "
      "at 95 %, otherwise unresolved; docs/validation.md, \"Verdicts\").\n",
      spec.u_num_relative() > 0
          ? fmt::format(" and the mass scale, domain and time step, {:g} %, {:g} % and {:g} % "
                        "of each wear value of the physical-preset sweeps (u_num_mass_scale, "
                        "u_num_domain, u_num_dt: the checks in docs/g65.md)",
                        100 * spec.u_num_mass_scale, 100 * spec.u_num_domain, 100 * spec.u_num_dt)
          : "");
  md += "\n| claim | check | sweep | variant | MSDM | with uncertainty | P(claim) | numbers | "
        "with uncertainty: numbers |\n|---|---|---|---|---|---|---|---|---|\n";
  std::string csv = reports::csv_header(claims_columns());
  nlohmann::json js = reports::summary_header("msdm-validate wear");
  js.update({{"suite", spec.file},
             {"measure", spec.measure},
             {"u_num_mass_scale", spec.u_num_mass_scale},
             {"u_num_domain", spec.u_num_domain},
             {"u_num_dt", spec.u_num_dt},
             {"calibration", res.calibration_lines},
             {"seconds", seconds}});
  nlohmann::json claims = nlohmann::json::array();
  auto row = [&](const ClaimOutcome& o) {
    const bool base = o.judged_u; // judged with uncertainty: the base and the entry variant
    const std::string vu = base ? verdict_name(o.verdict_u) : "";
    const std::string p = base && std::isfinite(o.p_claim) ? fmt::format("{:.3f}", o.p_claim) : "";
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", o.id, o.check, o.sweep,
                      o.variant, verdict(o), vu, p, o.detail, base ? o.detail_u : "");
    csv += reports::csv_line(claims_columns(), ClaimCsvRow{o, false});
    nlohmann::json j = {{"claim", o.id},        {"check", o.check},    {"sweep", o.sweep},
                        {"variant", o.variant}, {"holds", o.holds},    {"verdict", verdict(o)},
                        {"detail", o.detail},   {"metrics", o.metrics}};
    if (base) {
      j["verdict_with_uncertainty"] = vu;
      j["p_claim"] = std::isfinite(o.p_claim) ? nlohmann::json(o.p_claim) : nlohmann::json();
      j["detail_with_uncertainty"] = o.detail_u;
    }
    claims.push_back(j);
  };
  for (const ClaimOutcome& o : res.outcomes)
    row(o);
  md += "\n## Archard baseline on the same runs\n\n| claim | check | sweep | Archard | numbers "
        "|\n|---|---|---|---|---|\n";
  for (const ClaimOutcome& o : res.archard) {
    md += fmt::format("| {} | {} | {} | {} | {} |\n", o.id, o.check, o.sweep, verdict(o), o.detail);
    csv += reports::csv_line(claims_columns(), ClaimCsvRow{o, true});
  }
  md += "\n## MSDM against Archard\n\n";
  for (const ClaimOutcome& a : res.archard) {
    const ClaimOutcome* m = nullptr;
    for (const ClaimOutcome& o : res.outcomes)
      if (!m && o.id == a.id && o.sweep == a.sweep && o.variant == "base")
        m = &o;
    if (!m)
      continue;
    md += fmt::format("- {} ({}): MSDM {}, Archard {} -> {}\n", a.id, a.sweep, verdict(*m),
                      verdict(a),
                      m->verdict == a.verdict        ? "same verdict"
                      : m->verdict == Verdict::holds ? "MSDM better"
                      : a.verdict == Verdict::holds  ? "Archard better"
                                                     : "neither holds");
  }
  js["claims"] = claims;
  js["metrics"] = res.metrics;
  // The cost by sweep (issues 14 and 18 ask for time per run and per grain pass).
  md += "\n## Run time by sweep\n\nThe runs' own wall times (one thread each; with several "
        "workers they overlap), summed per sweep.\n\n| sweep | runs | run seconds | s per run | "
        "grain passes | s per pass | us per step |\n|---|---|---|---|---|---|---|\n";
  nlohmann::json tj = nlohmann::json::array();
  SweepTiming all{"all"};
  auto timing_row = [&](const SweepTiming& t) {
    auto per = [](double a, double b) { return b > 0 ? fmt::format("{:.3g}", a / b) : "-"; };
    md +=
        fmt::format("| {} | {} | {:.1f} | {} | {} | {} | {} |\n", t.folder, t.runs, t.run_seconds,
                    per(t.run_seconds, t.runs), t.grain_passes,
                    per(t.run_seconds, double(t.grain_passes)), per(1e6 * t.run_seconds, t.steps));
    tj.push_back({{"sweep", t.folder},
                  {"runs", t.runs},
                  {"run_seconds", t.run_seconds},
                  {"grain_passes", t.grain_passes},
                  {"steps", t.steps}});
  };
  for (const SweepTiming& t : res.timings) {
    timing_row(t);
    all.runs += t.runs;
    all.run_seconds += t.run_seconds;
    all.steps += t.steps;
    all.grain_passes += t.grain_passes;
  }
  timing_row(all);
  js["timings"] = tj;
  nlohmann::json gj = nlohmann::json::array();
  if (!gates.empty()) {
    md += "\n## Gates (" + gates_file +
          ")\n\n| gate | kind | status | measured |\n|---|---|---|---|\n";
    for (const GateResult& g : gates) {
      md += fmt::format("| {} | {} | {} | {} |\n", g.gate.name, g.gate.kind, to_string(g.status),
                        g.message);
      gj.push_back({{"name", g.gate.name},
                    {"kind", g.gate.kind},
                    {"status", to_string(g.status)},
                    {"value", g.value},
                    {"message", g.message},
                    {"why", g.gate.why}});
    }
  }
  js["gates"] = gj;
  reports::write_text_atomically(out / "claims.csv", csv);
  reports::write_text_atomically(out / "summary.json", js.dump(2) + "\n");
  reports::write_text_atomically(out / "summary.md", md);
  const int failed = write_gate_junit(gates, out / "junit.xml", "msdm-validate-wear");

  fmt::print("msdm-validate wear: report in {} (summary.md, claims.csv, summary.json, junit.xml)\n",
             out.string());
  for (const ClaimOutcome& o : res.outcomes)
    fmt::print("  {:<18} {:<10} {:<14} {}\n", o.id, o.variant, verdict(o), o.detail);
  int unmet = 0;
  for (const GateResult& g : gates) {
    unmet += g.status == GateStatus::goal_not_met;
    if (g.status != GateStatus::pass)
      fmt::print("  [{}] {}: {}\n", to_string(g.status), g.gate.name, g.message);
  }
  fmt::print("{} gates passed, {} failed, {} goals not met ({:.0f} s)\n",
             int(gates.size()) - failed - unmet, failed, unmet, seconds);
  return failed ? 1 : 0;
}

std::string wear_verdict_table(const std::filesystem::path& report_folder) {
  const std::filesystem::path file = report_folder / "summary.json";
  std::ifstream in(file);
  if (!in)
    throw InputError({file.string(), 0}, "summary.json", "(missing)",
                     "a wear report folder (written by msdm-validate wear)");
  nlohmann::json js;
  try {
    in >> js;
  } catch (const std::exception& e) {
    throw InputError({file.string(), 0}, "summary.json", "(not JSON)", e.what());
  }
  if (js.value("tool", std::string()) != "msdm-validate wear" || !js.contains("claims"))
    throw InputError({file.string(), 0}, "tool", js.value("tool", std::string("(none)")),
                     "a report of msdm-validate wear");
  std::string md = "| claim | sweep | check | verdict | with uncertainty | P(claim) |\n"
                   "|---|---|---|---|---|---|\n";
  for (const nlohmann::json& c : js["claims"]) {
    if (c.value("variant", std::string()) != "base")
      continue;
    const nlohmann::json& p = c.contains("p_claim") ? c["p_claim"] : nlohmann::json();
    md += fmt::format("| {} | {} | {} | {} | {} | {} |\n", c.value("claim", std::string()),
                      c.value("sweep", std::string()), c.value("check", std::string()),
                      c.value("verdict", std::string()),
                      c.value("verdict_with_uncertainty", std::string()),
                      p.is_number() ? fmt::format("{:.2f}", p.get<double>()) : std::string("-"));
  }
  return md;
}

int run_wear_command(const std::string& suite_file, const std::string& gates_file,
                     const WearSuiteOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!gates_file.empty())
    read_gates(gates_file);
  const WearSuiteSpec spec = read_wear_suite(suite_file);
  for (const WearSweepSpec& sw : spec.sweeps)
    read_g65_case(sw.case_file);
  const reports::OutputFolder claim(options.out);
  const WearSuiteResult res = run_wear_suite(spec, options);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return write_wear_report(spec, res, options.out, gates_file, secs);
}

} // namespace msdm::validation
