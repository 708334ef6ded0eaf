#include "msdm_validation/wear_suite.hpp"

#include "msdm/g65_case.hpp"
#include "msdm/input_error.hpp"
#include "msdm/toml_reader.hpp"
#include "msdm_runner/run_g65.hpp"
#include "msdm_validation/rank_stats.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

namespace msdm::validation {

namespace fs = std::filesystem;
namespace col = runner::col;

WearSuiteSpec read_wear_suite(const std::string& path) {
  const toml::table root_table = parse_toml_file(path);
  TomlReader root(root_table, path, "", 1);
  root.allow(
      {"sweep", "claim", "robustness", "measure", "u_num_mass_scale", "u_num_domain", "u_num_dt"});
  WearSuiteSpec s;
  s.file = path;
  s.measure = root.choice("measure", col::volume_loss, {col::volume_loss, col::wear_rate});
  s.u_num_mass_scale = root.number("u_num_mass_scale", 0.0, Range::closed(0.0, 1.0));
  s.u_num_domain = root.number("u_num_domain", 0.0, Range::closed(0.0, 2.0));
  s.u_num_dt = root.number("u_num_dt", 0.0, Range::closed(0.0, 1.0));
  const fs::path dir = fs::path(path).parent_path();
  auto tables = [&](const char* key) { return array_of_tables(root_table, root, key); };
  std::set<std::string> sweep_names;
  for (const toml::table* t : tables("sweep")) {
    TomlReader r(*t, path, "sweep", int(t->source().begin.line));
    r.allow({"name", "case"});
    WearSweepSpec w;
    w.name = r.string("name");
    w.case_file = (dir / r.string("case")).lexically_normal().string();
    if (!fs::exists(w.case_file))
      r.fail("case", "\"" + w.case_file + "\"", "case file not found");
    if (!sweep_names.insert(w.name).second)
      r.fail("name", "\"" + w.name + "\"", "each sweep needs its own name");
    s.sweeps.push_back(w);
  }
  for (const toml::table* t : tables("claim")) {
    TomlReader r(*t, path, "claim", int(t->source().begin.line));
    r.allow({"id", "sweep", "check", "across", "series", "materials", "tolerance", "robustness",
             "monotone"});
    WearClaimSpec c;
    c.id = r.string("id");
    c.sweep = r.string("sweep");
    if (!sweep_names.count(c.sweep))
      r.fail("sweep", "\"" + c.sweep + "\"", "not the name of a [[sweep]] above");
    c.check = r.choice("check", "",
                       {"ranking", "linear", "rises", "falls", "flat", "interior_max",
                        "sand_hardness", "converges"});
    c.across = r.choice("across", col::load_N,
                        {col::load_N, col::speed_m_s, col::relative_load, col::dt_factor,
                         col::fraction_asked, col::particle_sites, col::interface_strength_Pa});
    c.series = r.choice("series", col::material,
                        {col::material, col::fraction_asked, col::particle_sites});
    for (const TomlReader::ArrayItem& item : r.array_items("materials"))
      c.materials.push_back(r.item_reader(item).string("materials"));
    // flat: the change over the range; linear: the curvature its uncertainty verdict allows.
    c.tolerance = r.number("tolerance", c.check == "flat" || c.check == "linear" ? 0.1 : 0.0,
                           Range::closed(0.0, 10.0));
    c.robustness = r.boolean("robustness", false);
    c.monotone = r.boolean("monotone", false);
    if (c.monotone && c.check != "rises" && c.check != "falls")
      r.fail("monotone", "true", "only for check = \"rises\" or \"falls\"");
    s.claims.push_back(c);
  }
  TomlReader rb = root.table("robustness", false);
  rb.allow({"seeds", "dt_factor", "entry_spread_spacings"});
  if (rb.has("seeds"))
    for (const TomlReader::ArrayItem& item : rb.array_items("seeds"))
      s.robustness_seeds.push_back(rb.item_reader(item).integer("seeds", 0, 1L << 62));
  s.robustness_dt_factor =
      rb.number("dt_factor", 0.5, Range::open_closed(0.0, 1.0, "1 leaves the dt variant out"));
  s.robustness_entry_spread = rb.number("entry_spread_spacings", 0.0,
                                        Range::closed(0.0, 1e6, "0 leaves the entry variant out"));
  if (s.robustness_entry_spread > 0.0) {
    // Checked here, before any run: the spread must leave every run's grain a path, as
    // wheel.entry_spread_spacings must in a case file.
    std::set<std::string> robust;
    for (const WearClaimSpec& c : s.claims)
      if (c.robustness)
        robust.insert(c.sweep);
    for (const WearSweepSpec& w : s.sweeps) {
      if (!robust.count(w.name))
        continue;
      const G65File f = read_g65_case(w.case_file);
      if (f.base.preset != Preset::physical)
        continue;
      for (const SweepRun& run : f.runs)
        if (run.c.sides == SpecimenSides::periodic)
          rb.fail("entry_spread_spacings", fmt::format("{:g}", s.robustness_entry_spread),
                  fmt::format("sweep \"{}\" (run {}) has a periodic specimen, whose grains "
                              "start along the whole period already: no entry spread applies",
                              w.name, run.name));
        else if (s.robustness_entry_spread >= run.c.nx - 3.0 - run.c.grain_n)
          rb.fail("entry_spread_spacings", fmt::format("{:g}", s.robustness_entry_spread),
                  fmt::format("below nx - 3 - grain_sites = {} for sweep \"{}\" (run {}), so "
                              "that a grain started anywhere in the spread still slides",
                              run.c.nx - 3 - run.c.grain_n, w.name, run.name));
    }
  }
  return s;
}

Verdict entry_verdict(Verdict base, Verdict alternative) {
  if (base == alternative)
    return base;
  return Verdict::unresolved;
}

std::map<std::string, MeanSeries>
mean_series(const WearClaimSpec& c, const std::vector<SweepRow>& rows, const std::string& column) {
  std::map<std::string, std::map<double, std::vector<double>>> pts;
  for (const SweepRow& r : rows) {
    const std::string m = r.text(c.series);
    if (std::find(c.materials.begin(), c.materials.end(), m) == c.materials.end())
      continue;
    if (!r.finished())
      throw std::runtime_error("run " + r.text(col::run) + " did not finish");
    pts[m][r.number(c.across)].push_back(r.number(column));
  }
  std::map<std::string, MeanSeries> out;
  for (const std::string& m : c.materials) {
    auto it = pts.find(m);
    if (it == pts.end() || it->second.empty())
      throw std::runtime_error(
          fmt::format("claim {}: no runs with {} = {} in sweep {}", c.id, c.series, m, c.sweep));
    for (const auto& [x, ys] : it->second) {
      double mean = 0.0, ss = 0.0;
      for (double v : ys)
        mean += v / double(ys.size());
      for (double v : ys)
        ss += (v - mean) * (v - mean);
      MeanSeries& se = out[m];
      se.x.push_back(x);
      se.y.push_back(mean);
      se.sd.push_back(ys.size() > 1 ? std::sqrt(ss / double(ys.size() - 1)) : 0.0);
      se.n.push_back(int(ys.size()));
    }
  }
  return out;
}

namespace {

using Series = MeanSeries;

// "[m1 m2 ...]" or, with repeats, "[m1+-sd1 ...] (mean+-sd of n)".
std::string join_spread(const Series& se) {
  std::string s;
  const bool repeats = !se.n.empty() && se.n.front() > 1;
  for (std::size_t i = 0; i < se.y.size(); ++i)
    s += repeats ? fmt::format("{}{:.4g}+-{:.2g}", s.empty() ? "" : " ", se.y[i], se.sd[i])
                 : fmt::format("{}{:.4g}", s.empty() ? "" : " ", se.y[i]);
  return repeats ? fmt::format("[{}] (mean+-sd of {})", s, se.n.front()) : "[" + s + "]";
}

std::string join(const std::vector<double>& v) {
  std::string s;
  for (double d : v)
    s += fmt::format("{}{:.4g}", s.empty() ? "" : " ", d);
  return s;
}

} // namespace

namespace {
ClaimOutcome judge(const WearClaimSpec& c, const std::vector<SweepRow>& rows,
                   const std::string& wear_column);
} // namespace

ClaimOutcome check_claim(const WearClaimSpec& c, const std::vector<SweepRow>& rows,
                         const std::string& wear_column) {
  ClaimOutcome o = judge(c, rows, wear_column);
  o.verdict = o.holds ? Verdict::holds : Verdict::does_not_hold;
  // Nothing wore (or no sand was damaged) in any run the claim reads: an order or a trend of
  // zeros is no evidence either way.
  const std::string column = c.check == "sand_hardness" ? col::mean_sand_damage_pct : wear_column;
  bool any = false;
  for (const auto& [name, se] : mean_series(c, rows, column))
    for (double v : se.y)
      any = any || v != 0.0;
  if (!any) {
    o.holds = false;
    o.verdict = Verdict::untestable;
    o.detail = "nothing wore in any run (" + column + " 0 everywhere): " + o.detail;
  }
  return o;
}

namespace {
ClaimOutcome judge(const WearClaimSpec& c, const std::vector<SweepRow>& rows,
                   const std::string& wear_column) {
  ClaimOutcome o;
  o.id = c.id;
  o.check = c.check;
  o.sweep = c.sweep;
  const std::string column = c.check == "sand_hardness" ? col::mean_sand_damage_pct : wear_column;
  const std::map<std::string, Series> s = mean_series(c, rows, column);
  const std::size_t nm = c.materials.size();

  if (c.check == "ranking") {
    const std::vector<double>& xs = s.at(c.materials[0]).x;
    std::vector<double> claimed(nm);
    for (std::size_t k = 0; k < nm; ++k)
      claimed[k] = double(nm - k); // most wear first
    std::size_t exact = 0;
    double rho_min = 1.0;
    std::vector<double> pooled(nm, 0.0);
    std::string detail;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      std::vector<double> w(nm);
      for (std::size_t k = 0; k < nm; ++k) {
        w[k] = s.at(c.materials[k]).y.at(i);
        pooled[k] += w[k] / double(xs.size());
      }
      bool ok = true;
      for (std::size_t k = 1; k < nm; ++k)
        ok = ok && w[k - 1] > w[k];
      exact += ok ? 1 : 0;
      rho_min = std::min(rho_min, spearman_rho(claimed, w));
    }
    o.metrics["exact_order_fraction"] = double(exact) / double(xs.size());
    o.metrics["spearman_min"] = rho_min;
    o.metrics["spearman_pooled"] = spearman_rho(claimed, pooled);
    o.metrics["kendall_pooled"] = kendall_tau_b(claimed, pooled);
    o.holds = exact == xs.size();
    std::vector<std::size_t> order(nm);
    for (std::size_t k = 0; k < nm; ++k)
      order[k] = k;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return pooled[a] > pooled[b]; });
    for (std::size_t k : order)
      detail += fmt::format("{}{}", detail.empty() ? "" : " > ", c.materials[k]);
    o.detail = fmt::format("pooled order {}; exact at {}/{} values; rho pooled {:.3f}, tau-b "
                           "{:.3f}, rho min {:.3f}",
                           detail, exact, xs.size(), o.metrics["spearman_pooled"],
                           o.metrics["kendall_pooled"], rho_min);
    return o;
  }

  if (c.check == "sand_hardness") {
    // Sand damage ranks with the target's hardness (pooled over the sweep) and rises along it.
    std::vector<double> hrc, mean;
    bool rising = true;
    for (const std::string& m : c.materials) {
      double h = 0;
      for (const SweepRow& r : rows)
        if (r.text(col::material) == m)
          h = r.number(col::hardness_HRC);
      hrc.push_back(h);
      const Series& se = s.at(m);
      double sum = 0;
      for (double v : se.y)
        sum += v;
      mean.push_back(sum / double(se.y.size()));
      rising = rising && fit_line(se.x, se.y).slope > 0;
    }
    o.metrics["spearman_hardness"] = spearman_rho(hrc, mean);
    o.metrics["rises_for_all"] = rising ? 1.0 : 0.0;
    o.holds = o.metrics["spearman_hardness"] > 0.999 && rising;
    o.detail = fmt::format("mean sand damage % by material [{}] vs HRC [{}]: rho {:.3f}; rises "
                           "along {} for every material: {}",
                           join(mean), join(hrc), o.metrics["spearman_hardness"], c.across,
                           rising ? "yes" : "no");
    return o;
  }

  bool all = true;
  double worst = c.check == "flat" || c.check == "converges" ? 0.0 : INFINITY;
  std::string detail;
  for (const std::string& m : c.materials) {
    const Series& se = s.at(m);
    const LineFit f = fit_line(se.x, se.y);
    double mean = 0;
    for (double v : se.y)
      mean += v / double(se.y.size());
    bool ok = false;
    std::string d;
    if (c.check == "linear") {
      // A line through two points always fits: linearity needs three values at least.
      ok = f.r2 >= 0.9 && se.x.size() >= 3;
      worst = std::min(worst, f.r2);
      const double rel_intercept = mean > 0 ? f.intercept / mean : 0.0;
      o.metrics["intercept_rel." + m] = rel_intercept;
      d = fmt::format("{}: R^2 {:.3f}, intercept/mean {:+.2f}", m, f.r2, rel_intercept);
    } else if (c.check == "rises" || c.check == "falls") {
      const int sign = c.check == "rises" ? 1 : -1;
      const double mono = monotone_fraction(se.y, sign);
      ok = f.slope * sign > 0 && (se.y.back() - se.y.front()) * sign > 0 &&
           (!c.monotone || mono >= 1.0);
      worst = std::min(worst, mono);
      d = fmt::format("{}: {} slope {:+.3g}, monotone {:.2f}", m, join_spread(se), f.slope, mono);
    } else if (c.check == "flat") {
      const double change =
          mean > 0 ? std::abs(f.slope) * (se.x.back() - se.x.front()) / mean : 0.0;
      ok = change <= c.tolerance;
      worst = std::max(worst, change);
      d = fmt::format("{}: change over the range {:.1f} % of the mean", m, 100 * change);
    } else if (c.check == "converges") {
      // Wear against dt (thesis figure 6-3): the change between the two smallest steps, relative
      // to the value at the smallest, within the tolerance.
      const double w0 = se.y.front(), w1 = se.y.size() > 1 ? se.y[1] : se.y.front();
      const double change = w0 > 0 ? std::abs(w1 - w0) / w0 : (w1 > 0 ? INFINITY : 0.0);
      ok = change <= c.tolerance;
      worst = std::max(worst, change);
      d = fmt::format("{}: wear at dt factors [{}] = [{}]; last halving changes it {:.1f} %", m,
                      join(se.x), join(se.y), 100 * change);
    } else if (c.check == "interior_max") {
      const int k = interior_maximum(se.y, c.tolerance);
      ok = k >= 0;
      worst = std::min(worst, ok ? 1.0 : 0.0);
      d = fmt::format("{}: [{}] maximum {}", m, join(se.y),
                      ok ? fmt::format("inside, at {:g}", se.x[std::size_t(k)]) : "at an end");
    }
    all = all && ok;
    detail += fmt::format("{}{}", detail.empty() ? "" : "; ", d);
  }
  o.holds = all;
  o.metrics[c.check == "linear"                           ? "r2_min"
            : c.check == "flat" || c.check == "converges" ? "max_relative_change"
            : c.check == "interior_max"                   ? "interior_max"
                                                          : "monotone_min"] = worst;
  o.detail = detail;
  return o;
}

// Archard: wear ~ load x sliding distance / hardness (Table 5-1 HRC as the hardness index; the
// distance is the same for every run of a sweep, so speed does not enter).
bool archard_rows(const std::vector<SweepRow>& rows, std::vector<SweepRow>& out) {
  out = rows;
  for (SweepRow& r : out) {
    const double h = r.number(col::hardness_HRC);
    if (h <= 0)
      return false;
    r.set_number(col::volume_loss, r.number(col::load_N) / h);
  }
  return true;
}

} // namespace

namespace {
// Per series and point (in mean_series's order): the standard uncertainty of the point's mean
// from its runs' own standard uncertainties (u_column); infinite where a run has none.
std::map<std::string, std::vector<double>> within_run_u(const WearClaimSpec& c,
                                                        const std::vector<SweepRow>& rows,
                                                        const std::string& u_column) {
  std::map<std::string, std::map<double, std::vector<double>>> pts;
  for (const SweepRow& r : rows) {
    const std::string m = r.text(c.series);
    if (std::find(c.materials.begin(), c.materials.end(), m) == c.materials.end())
      continue;
    const double u = r.text(u_column).empty() ? INFINITY : r.number(u_column);
    pts[m][r.number(c.across)].push_back(u);
  }
  std::map<std::string, std::vector<double>> out;
  for (const auto& [m, by_x] : pts)
    for (const auto& [x, us] : by_x) {
      double ss = 0.0;
      for (double u : us)
        ss += u * u;
      out[m].push_back(std::sqrt(ss) / double(us.size()));
    }
  return out;
}

// Per series and point: the mean of its runs' numerical uncertainty (u_column, e.g.
// wear_rate_u_run_in); an empty cell counts as 0 (nothing estimated).
std::map<std::string, std::vector<double>>
mean_run_u(const WearClaimSpec& c, const std::vector<SweepRow>& rows, const std::string& u_column) {
  std::map<std::string, std::map<double, std::vector<double>>> pts;
  for (const SweepRow& r : rows) {
    const std::string m = r.text(c.series);
    if (std::find(c.materials.begin(), c.materials.end(), m) == c.materials.end())
      continue;
    pts[m][r.number(c.across)].push_back(r.text(u_column).empty() ? 0.0 : r.number(u_column));
  }
  std::map<std::string, std::vector<double>> out;
  for (const auto& [m, by_x] : pts)
    for (const auto& [x, us] : by_x)
      out[m].push_back(std::accumulate(us.begin(), us.end(), 0.0) / double(us.size()));
  return out;
}
} // namespace

std::map<std::string, std::vector<Uncertain>> uncertain_series(
    const WearClaimSpec& c, const std::vector<const std::vector<SweepRow>*>& replicates,
    const std::vector<SweepRow>* dt_variant, const std::string& column, const std::string& u_column,
    double u_num_relative, const std::string& u_num_column) {
  std::vector<std::map<std::string, MeanSeries>> reps;
  std::vector<std::map<std::string, std::vector<double>>> within, run_num;
  for (const std::vector<SweepRow>* r : replicates) {
    reps.push_back(mean_series(c, *r, column));
    if (!u_column.empty())
      within.push_back(within_run_u(c, *r, u_column));
    if (!u_num_column.empty())
      run_num.push_back(mean_run_u(c, *r, u_num_column));
  }
  std::map<std::string, MeanSeries> dt;
  if (dt_variant)
    dt = mean_series(c, *dt_variant, column);
  std::map<std::string, std::vector<Uncertain>> out;
  const double R = double(reps.size());
  for (const std::string& m : c.materials) {
    const MeanSeries& base = reps.front().at(m);
    std::vector<Uncertain>& u = out[m];
    for (std::size_t i = 0; i < base.y.size(); ++i) {
      Uncertain p;
      double ss = 0.0;
      for (const auto& rep : reps)
        p.value += rep.at(m).y.at(i) / R;
      for (const auto& rep : reps)
        ss += (rep.at(m).y.at(i) - p.value) * (rep.at(m).y.at(i) - p.value);
      if (reps.size() > 1)
        p.u_stat = std::sqrt(ss / (R - 1.0) / R);
      else if (base.n[i] > 1)
        p.u_stat = base.sd[i] / std::sqrt(double(base.n[i]));
      else
        p.u_stat = INFINITY;
      if (!within.empty()) {
        // The within-run uncertainty of the mean over replicates; the replicates' scatter
        // (when there are several) can only add to what one run's interval says.
        double uw = 0.0;
        for (const auto& w : within)
          uw += w.at(m).at(i) * w.at(m).at(i);
        uw = std::sqrt(uw) / R;
        p.u_stat = reps.size() > 1 || base.n[i] > 1 ? std::max(p.u_stat, uw) : uw;
      }
      if (dt_variant)
        p.u_num = std::abs(dt.at(m).y.at(i) - base.y[i]);
      p.u_num = std::hypot(p.u_num, u_num_relative * std::abs(p.value));
      double u_run = 0.0;
      for (const auto& rn : run_num)
        u_run += rn.at(m).at(i) / R;
      p.u_num = std::hypot(p.u_num, u_run);
      u.push_back(p);
    }
  }
  return out;
}

namespace {
std::string with_u(const std::vector<Uncertain>& v) {
  std::string s;
  for (const Uncertain& p : v)
    s += fmt::format("{}{:.4g}+-{:.2g}", s.empty() ? "" : " ", p.value, p.u());
  return "[" + s + "]";
}

// A material's mean over the swept values, u of a mean of independent points.
Uncertain pooled_over_values(const std::vector<Uncertain>& v) {
  Uncertain p;
  double un = 0.0, us = 0.0;
  for (const Uncertain& q : v) {
    p.value += q.value / double(v.size());
    un += q.u_num / double(v.size()); // numerical errors of one sign add up
    us += q.u_stat * q.u_stat;
  }
  p.u_num = un;
  p.u_stat = std::sqrt(us) / double(v.size());
  return p;
}

} // namespace

void judge_with_uncertainty(const WearClaimSpec& c,
                            const std::map<std::string, std::vector<Uncertain>>& s,
                            const std::vector<double>& xs, ClaimOutcome& o,
                            const std::vector<double>& hardness_HRC) {
  bool finite = true;
  for (const auto& [m, v] : s)
    for (const Uncertain& p : v)
      finite = finite && std::isfinite(p.u());
  if (!finite) {
    o.verdict_u = Verdict::unresolved;
    o.p_claim = NAN;
    o.detail_u = "one run per point and no replicate sweep: the scatter is unknown";
    return;
  }
  if (c.check == "ranking") {
    std::vector<Uncertain> pooled;
    for (const std::string& m : c.materials)
      pooled.push_back(pooled_over_values(s.at(m)));
    const ClaimVerdict v = ranking_verdict(pooled);
    o.verdict_u = v.verdict;
    o.p_claim = v.p_claim;
    o.detail_u = fmt::format("means {} in the claimed order: P(order) {:.3f}, largest P(a "
                             "neighbour pair reversed) {:.3f}",
                             with_u(pooled), v.p_claim, v.p_opposite);
    return;
  }
  if (c.check == "sand_hardness") {
    if (hardness_HRC.size() != c.materials.size())
      throw std::logic_error(
          "judge_with_uncertainty: sand_hardness needs one hardness per material");
    std::vector<std::size_t> order(c.materials.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      order[k] = k;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return hardness_HRC[a] > hardness_HRC[b]; });
    bool tie = false;
    for (std::size_t k = 0; k + 1 < order.size(); ++k)
      tie = tie || hardness_HRC[order[k]] == hardness_HRC[order[k + 1]];
    if (tie || xs.size() < 2) {
      o.verdict_u = Verdict::untestable;
      o.p_claim = NAN;
      o.detail_u = tie ? "two materials of equal hardness: no order to claim"
                       : fmt::format("{} values along {}: a rise needs 2", xs.size(), c.across);
      return;
    }
    std::vector<Uncertain> hardest_first;
    std::string names;
    for (std::size_t k : order) {
      hardest_first.push_back(pooled_over_values(s.at(c.materials[k])));
      names += (names.empty() ? "" : " > ") + c.materials[k];
    }
    const ClaimVerdict rank = ranking_verdict(hardest_first);
    double p_all = rank.p_claim, p_opp = rank.p_opposite;
    std::string rises;
    for (const std::string& m : c.materials) {
      const ClaimVerdict v = trend_verdict(xs, s.at(m), +1);
      p_all *= v.p_claim;
      p_opp = std::max(p_opp, v.p_opposite);
      rises += fmt::format("{}{} {:.3f}", rises.empty() ? "" : ", ", m, v.p_claim);
    }
    o.verdict_u = verdict_from(p_all, p_opp);
    o.p_claim = p_all;
    o.detail_u = fmt::format("mean sand damage {} in hardness order {}: P(order) {:.3f}; P(rises "
                             "along {}): {}",
                             with_u(hardest_first), names, rank.p_claim, c.across, rises);
    return;
  }
  // Every series must show it: P(all) is the product (independent series), the claim is
  // refuted when one series shows the opposite at 95 %.
  const std::size_t need = c.check == "interior_max" || c.check == "linear" ? 3 : 2;
  if (xs.size() < need) {
    o.verdict_u = Verdict::untestable;
    o.p_claim = NAN;
    o.detail_u = fmt::format("{} values along {}: the check needs {}", xs.size(), c.across, need);
    return;
  }
  double p_all = 1.0, p_opp = 0.0;
  std::string detail;
  for (const std::string& m : c.materials) {
    const std::vector<Uncertain>& y = s.at(m);
    ClaimVerdict v;
    if (c.check == "interior_max")
      v = interior_maximum_verdict(y);
    else if (c.check == "flat")
      v = flat_verdict(xs, y, c.tolerance);
    else if (c.check == "linear")
      v = linear_verdict(xs, y, c.tolerance);
    else if (c.check == "converges")
      v = converges_verdict(y, c.tolerance);
    else
      v = trend_verdict(xs, y, c.check == "rises" ? 1 : -1);
    p_all *= v.p_claim;
    p_opp = std::max(p_opp, v.p_opposite);
    detail +=
        fmt::format("{}{}: {} P {:.3f}", detail.empty() ? "" : "; ", m, with_u(s.at(m)), v.p_claim);
  }
  o.verdict_u = verdict_from(p_all, p_opp);
  o.p_claim = p_all;
  o.detail_u = detail;
}

G65File sweep_variant(G65File f, long seed, double dt_factor, double entry_spread) {
  const bool seeds_swept =
      std::find(f.sweep_keys.begin(), f.sweep_keys.end(), "seed") != f.sweep_keys.end();
  for (SweepRun& r : f.runs) {
    if (seed > 0)
      r.c.seed = seeds_swept ? r.c.seed + 1000 * std::uint64_t(seed) : std::uint64_t(seed);
    r.c.dt_factor *= dt_factor;
    if (entry_spread > 0.0)
      r.c.entry_spread_spacings = entry_spread;
  }
  return f;
}

WearSuiteResult run_wear_suite(const WearSuiteSpec& spec, const WearSuiteOptions& opt) {
  WearSuiteResult res;
  struct Variant {
    std::string label, folder;
    long seed;
    double dt;
    double entry_spread = 0.0; // > 0: the entry variant
  };
  std::map<std::string, std::vector<SweepRow>> data; // folder -> rows
  std::set<std::string> robust_sweeps;
  for (const WearClaimSpec& c : spec.claims)
    if (c.robustness)
      robust_sweeps.insert(c.sweep);

  std::map<std::string, std::vector<Variant>> variants;
  std::map<std::string, bool> mass_scaled; // sweep -> physical preset (its runs mass-scaled)
  bool calibration_done = false;
  for (const WearSweepSpec& sw : spec.sweeps) {
    const G65File f = read_g65_case(sw.case_file);
    mass_scaled[sw.name] = f.base.preset == Preset::physical;
    if (!calibration_done) {
      const G65Case& c = f.base;
      res.calibration_lines.push_back(fmt::format(
          "physical preset: load_sharing {:g}, mass_scale {:g}, wheel R {:g} m, width {:g} m, "
          "rubber E {:g} Pa, dt_safety {:g}, entry ramp {:g} spacings, entry spread {:g} "
          "spacings, drive {}, sand {}",
          c.load_sharing, c.lattice.mass_scale, c.wheel_radius_m, c.wheel_width_m, c.rubber_E_Pa,
          c.dt_safety, c.entry_ramp_spacings, c.entry_spread_spacings,
          c.drive == GrainDrive::friction ? fmt::format("friction (mu {:g})", c.drag_friction)
                                          : std::string(to_string(c.drive)),
          c.sand.name));
      calibration_done = f.base.preset == Preset::physical;
    }
    std::vector<Variant> vs{{"base", sw.name, 0, 1.0}};
    if (robust_sweeps.count(sw.name)) {
      for (long s : spec.robustness_seeds)
        vs.push_back({fmt::format("seed {}", s), fmt::format("{}_seed{}", sw.name, s), s, 1.0});
      if (spec.robustness_dt_factor < 1.0)
        vs.push_back({fmt::format("dt x {:g}", spec.robustness_dt_factor), sw.name + "_dt", 0,
                      spec.robustness_dt_factor});
      if (spec.robustness_entry_spread > 0.0 && mass_scaled[sw.name])
        vs.push_back({fmt::format("entry spread {:g}", spec.robustness_entry_spread),
                      sw.name + "_entry", 0, 1.0, spec.robustness_entry_spread});
    }
    for (const Variant& v : vs) {
      data[v.folder] = runner::run_sweep(
          sweep_variant(f, v.seed, v.dt, v.entry_spread), fs::path(opt.out) / "sweeps" / v.folder,
          {opt.quiet, opt.resume, opt.jobs}, fmt::format("sweep {} ({})", sw.name, v.label));
      SweepTiming t{v.folder};
      for (const SweepRow& r : data[v.folder])
        if (r.finished()) {
          ++t.runs;
          t.run_seconds += r.number(col::seconds);
          t.steps += r.number(col::steps);
          t.grain_passes += f.base.grains;
        }
      res.timings.push_back(t);
    }
    variants[sw.name] = vs;
  }

  for (const WearClaimSpec& c : spec.claims) {
    const std::vector<Variant>& vs = variants.at(c.sweep);
    const std::string key = "wear." + c.sweep + "." + c.id;
    const bool sand = c.check == "sand_hardness";
    const std::string column = sand ? col::mean_sand_damage_pct : spec.measure;
    const bool rates = !sand && spec.measure == col::wear_rate;
    const std::string u_column = rates ? col::wear_rate_u_stat : "";
    // The suite's shares were measured on the physical preset's numerics; the thesis presets
    // reproduce the thesis's own set-up, whose findings are the claim.
    const double u_num_share = mass_scaled.at(c.sweep) ? spec.u_num_relative() : 0.0;
    // The claim with uncertainty on replicate sweeps 'reps' (and the dt variant's rows).
    auto judge_u = [&](ClaimOutcome& o, const std::vector<const std::vector<SweepRow>*>& reps,
                       const std::vector<SweepRow>* dt_rows) {
      o.judged_u = true;
      if (o.verdict == Verdict::untestable) {
        o.verdict_u = Verdict::untestable;
        o.p_claim = NAN;
        o.detail_u = "nothing wore";
        return;
      }
      const auto us = uncertain_series(c, reps, dt_rows, column, u_column, sand ? 0.0 : u_num_share,
                                       rates ? col::wear_rate_u_run_in : "");
      std::vector<double> hardness;
      if (sand)
        for (const std::string& m : c.materials)
          for (const SweepRow& r : *reps.front())
            if (r.text(col::material) == m) {
              hardness.push_back(r.number(col::hardness_HRC));
              break;
            }
      judge_with_uncertainty(c, us, mean_series(c, *reps.front(), column).begin()->second.x, o,
                             hardness);
      if (!u_column.empty()) {
        // A rate from passes that never settled is a number with a caveat: say how many.
        int runs = 0, unsettled = 0, long_run_in = 0;
        for (const auto* rows : reps)
          for (const SweepRow& r : *rows)
            if (std::find(c.materials.begin(), c.materials.end(), r.text(c.series)) !=
                c.materials.end()) {
              ++runs;
              unsettled += r.text(col::wear_rate_stationary) == "0";
              long_run_in += !r.text(col::wear_rate_u_run_in).empty() &&
                             r.number(col::wear_rate_u_run_in) > 0.0;
            }
        o.detail_u += fmt::format("; {} of {} runs not stationary after the run-in ({} with a "
                                  "run-in past half the run: u_run_in in u_num)",
                                  unsettled, runs, long_run_in);
        o.metrics["runs_not_stationary"] = unsettled;
        o.metrics["runs_run_in_unsettled"] = long_run_in;
      }
    };
    bool robust = true;
    std::size_t base_at = 0, entry_at = 0;
    bool has_entry = false;
    for (const Variant& v : vs) {
      if (v.label != "base" && !c.robustness)
        continue;
      ClaimOutcome o = check_claim(c, data.at(v.folder), spec.measure);
      o.variant = v.label;
      if (v.label == "base") {
        // With uncertainty: the base and the seed variants are replicates, dt the numerics.
        std::vector<const std::vector<SweepRow>*> reps{&data.at(v.folder)};
        const std::vector<SweepRow>* dt_rows = nullptr;
        if (c.robustness)
          for (const Variant& w : vs) {
            if (w.seed > 0)
              reps.push_back(&data.at(w.folder));
            else if (w.dt != 1.0)
              dt_rows = &data.at(w.folder);
          }
        judge_u(o, reps, dt_rows);
        res.metrics[key + ".verdict_u_holds"] = o.verdict_u == Verdict::holds ? 1.0 : 0.0;
        if (std::isfinite(o.p_claim))
          res.metrics[key + ".p_claim"] = o.p_claim;
        res.metrics[key + ".holds"] = o.holds ? 1.0 : 0.0;
        for (const auto& [k, val] : o.metrics)
          res.metrics[key + "." + k] = val;
        base_at = res.outcomes.size();
      } else {
        robust = robust && (o.holds ? 1.0 : 0.0) == res.metrics[key + ".holds"];
        if (v.entry_spread > 0.0) // the other entry: its own runs, the same shares of u_num
          judge_u(o, {&data.at(v.folder)}, nullptr);
      }
      if (v.entry_spread > 0.0) {
        has_entry = true;
        entry_at = res.outcomes.size();
      }
      res.outcomes.push_back(o);
    }
    if (has_entry) {
      // Judged under both entries: where they differ the entry, not the claim, decides.
      ClaimOutcome& base = res.outcomes[base_at];
      const ClaimOutcome* entry = &res.outcomes[entry_at];
      const Verdict both = entry_verdict(base.verdict_u, entry->verdict_u);
      base.detail_u +=
          fmt::format("; under the {}: {}{}", entry->variant, verdict_name(entry->verdict_u),
                      both != base.verdict_u ? " (so unresolved)" : "");
      base.verdict_u = both;
      res.metrics[key + ".verdict_u_holds"] = both == Verdict::holds ? 1.0 : 0.0;
      if (std::isfinite(entry->p_claim))
        res.metrics[key + ".p_claim_entry"] = entry->p_claim;
    }
    if (c.robustness)
      res.metrics[key + ".robust"] = robust ? 1.0 : 0.0;
    // Archard on the same runs, where the table gives every material a hardness.
    std::vector<SweepRow> arch;
    if (c.check != "sand_hardness" && c.check != "converges" &&
        archard_rows(data.at(c.sweep), arch)) {
      ClaimOutcome a = check_claim(c, arch, col::volume_loss);
      a.variant = "Archard";
      res.metrics["archard." + c.sweep + "." + c.id + ".holds"] = a.holds ? 1.0 : 0.0;
      res.archard.push_back(a);
    }
  }
  return res;
}

} // namespace msdm::validation
