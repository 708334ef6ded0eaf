#include "msdm_validation/strain_suite.hpp"

#include "msdm/abrasion.hpp"
#include "msdm/input_error.hpp"
#include "msdm/pressed_sand.hpp"
#include "msdm/toml_reader.hpp"
#include "msdm_fem/case_setup.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>

namespace msdm::validation {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string role(const std::string& constants) {
  return constants == "lattice" ? "verification" : "validation";
}

SuiteSpec read_suite(const std::string& path) {
  const toml::table root = parse_toml_file(path);
  TomlReader top(root, path, "", 1);
  top.allow({"comparison", "convergence", "dynamic"});
  SuiteSpec spec;
  const fs::path dir = fs::path(path).parent_path();
  auto resolve = [&](const std::string& p) { return (dir / p).lexically_normal().string(); };
  auto constants_of = [&](const TomlReader& r, const toml::table& t) {
    std::vector<std::string> out;
    const toml::array* a = t["constants"].as_array();
    if (!a)
      r.fail("constants", "(missing)", "an array of \"lattice\" and/or \"material\"");
    for (const auto& v : *a) {
      auto s = v.value<std::string>();
      if (!s || (*s != "lattice" && *s != "material"))
        r.fail("constants", "(array)", "each entry must be \"lattice\" or \"material\"");
      out.push_back(*s);
    }
    return out;
  };
  // [[comparison]] and [[dynamic]] items: name, case, constants.
  auto items = [&](const char* key, std::vector<SuiteSpec::Item>& out) {
    const toml::array* arr = root[key].as_array();
    if (!arr)
      return;
    for (std::size_t k = 0; k < arr->size(); ++k) {
      const toml::table& t = *(*arr)[k].as_table();
      TomlReader r(t, path, fmt::format("{}[{}]", key, k), int((*arr)[k].source().begin.line));
      r.allow({"name", "case", "constants"});
      out.push_back({r.string("name"), resolve(r.string("case")), constants_of(r, t)});
    }
  };
  items("comparison", spec.comparisons);
  items("dynamic", spec.dynamic);
  if (root.contains("convergence")) {
    const toml::table& t = *root["convergence"].as_table();
    TomlReader r = top.table("convergence", true);
    r.allow({"name", "case", "constants", "refine", "fem_refine"});
    spec.has_convergence = true;
    spec.convergence = {r.string("name"),
                        resolve(r.string("case")),
                        {r.choice("constants", "lattice", {"lattice", "material"})}};
    spec.refine.clear();
    const toml::array* a = t["refine"].as_array();
    if (!a || a->size() < 3)
      r.fail("refine", "(array)", "at least three refinement levels, e.g. [1, 2, 4]");
    for (const auto& v : *a) {
      auto i = v.value<int64_t>();
      if (!i || *i < 1 || *i > 16)
        r.fail("refine", "(array)", "integers in [1, 16]");
      spec.refine.push_back(int(*i));
    }
    spec.fem_refine =
        int(r.integer("fem_refine", 8, 2, 32, "even, so the grain edges fall on nodes"));
    if (spec.fem_refine % 2 != 0)
      r.fail("fem_refine", std::to_string(spec.fem_refine), "must be even");
  }
  return spec;
}

std::vector<bool> contact_window(const std::vector<Point2>& at, double w, double top) {
  std::vector<bool> m(at.size());
  for (std::size_t k = 0; k < at.size(); ++k)
    m[k] = std::abs(at[k].x) <= 1.5 * w && at[k].y >= top - 1.5 * w;
  return m;
}

namespace {

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The case refined by r (the case file itself must be at refine 1).
PressedSandCase refined(const PressedSandCase& base, int r) {
  PressedSandCase c = base;
  c.refine = r;
  c.nx = base.nx * r;
  c.ny = base.ny * r;
  c.grain_n = base.grain_n * r;
  c.lattice.l0_m = base.lattice.l0_m / r;
  return c;
}

SiteField run_msdm(const PressedSandCase& c, std::size_t& iterations, double& seconds) {
  const auto t0 = Clock::now();
  PressedSandProblem prob = build_pressed_sand(c);
  const PressedSandResult res = solve_pressed_sand(prob, c);
  if (!res.relaxation.converged)
    throw std::runtime_error("MSDM did not converge on " + c.file);
  iterations = res.relaxation.iterations;
  seconds = seconds_since(t0);
  const Lattice& lat = prob.lattice;
  const Body& b = lat.bodies[PressedSandProblem::kBlock];
  SiteField f;
  f.nx = b.nx;
  f.ny = b.ny;
  double top = -INFINITY;
  for (std::size_t s = b.first_site; s < b.first_site + b.size(); ++s) {
    f.at.push_back({lat.X[s], lat.Y[s]});
    f.tr_eps.push_back(res.site_strain.tr_eps[s]);
    top = std::max(top, lat.Y[s]);
  }
  f.window = contact_window(f.at, c.grain_n * c.lattice.l0_m, top);
  return f;
}

std::vector<dealii::Point<2>> to_points(const std::vector<Point2>& at) {
  std::vector<dealii::Point<2>> p;
  for (const Point2& a : at)
    p.emplace_back(a.x, a.y);
  return p;
}

// The continuum limit of the case's geometry: each site stands for an l0 x l0 cell, so the
// block is nx l0 x ny l0 with its bottom on the bottom sites and the grain n l0 wide.
fem::ProblemSetup continuum_setup(const PressedSandCase& base, int fem_refine) {
  PressedSandCase c = base;
  fem::ProblemSetup s = fem::setup_from_case(c);
  const double l0 = base.lattice.l0_m;
  const unsigned r = unsigned(fem_refine);
  s.block = fem::MeshedRect::uniform(-0.5 * base.nx * l0, 0.0, base.nx * l0, base.ny * l0,
                                     unsigned(base.nx) * r, unsigned(base.ny) * r);
  const double w = base.grain_n * l0;
  s.grain = fem::MeshedRect::uniform(-0.5 * w, base.ny * l0 + l0 / r, w, w,
                                     unsigned(base.grain_n) * r, unsigned(base.grain_n) * r);
  s.grain_gap_m = l0 / r;
  return s;
}

} // namespace

namespace {
// Solves the FEM of 'setup', samples it at c.msdm's sites and fills c's metrics.
void solve_and_compare(Comparison& c, const fem::ProblemSetup& setup, Progress progress) {
  if (progress)
    progress(fmt::format("{} ({}): fem", c.name, role(c.constants)));
  const auto t0 = Clock::now();
  fem::ContactProblem prob(setup);
  const fem::SolveReport rep = prob.run();
  if (!rep.converged)
    throw std::runtime_error("the FEM reference did not converge on " + c.case_file);
  c.fem = prob.volumetric_strain_at(to_points(c.msdm.at));
  c.fem_seconds = seconds_since(t0);
  c.fem_dofs = rep.n_dofs;
  const std::vector<bool> all(c.fem.size(), true);
  c.whole = compare_fields(c.msdm.tr_eps, c.fem, c.msdm.at, all);
  c.window = compare_fields(c.msdm.tr_eps, c.fem, c.msdm.at, c.msdm.window);
}
} // namespace

Comparison run_comparison(const std::string& name, const std::string& case_file,
                          const std::string& constants, Progress progress) {
  Comparison c;
  c.name = name;
  c.constants = constants;
  c.case_file = case_file;
  PressedSandCase pc = read_case(case_file).pressed_sand;
  pc.fem.constants = constants;
  const fem::ProblemSetup setup = fem::setup_from_case(pc); // refuses impossible combinations
  if (progress)
    progress(fmt::format("{} ({}): msdm", name, role(constants)));
  c.msdm = run_msdm(pc, c.msdm_iterations, c.msdm_seconds);
  solve_and_compare(c, setup, progress);
  return c;
}

Comparison run_dynamic_snapshot(const std::string& name, const std::string& g65_case_file,
                                const std::string& constants, Progress progress) {
  Comparison c;
  c.name = name;
  c.constants = constants;
  c.case_file = g65_case_file;
  G65Case g = read_g65_case(g65_case_file).runs.front().c;
  // Refuses the thesis preset and a specimen a grain cannot sit centred on.
  PressedSandCase pc = fem::static_counterpart(g, 0.0);
  g.grains = 1;
  g.movie_pass = 0;
  g.checkpoint_every = 1; // the callback below watches every step
  AbrasionSim sim(g);

  // The static counterpart: the same specimen and grain, the wheel's load at the centre.
  pc.force_N = sim.grain_load_N(0.0);
  pc.fem.constants = constants;
  const fem::ProblemSetup setup = fem::setup_from_case(pc);

  if (progress)
    progress(fmt::format("{} ({}): msdm pass to the contact centre", name, role(constants)));
  const auto t0 = Clock::now();
  std::atomic<bool> stop{false};
  AbrasionCallbacks cb;
  cb.stop = &stop;
  const Body& grain = sim.lattice().bodies[1];
  cb.checkpoint = [&] {
    double xc = 0;
    std::size_t n = 0;
    for (std::size_t s = grain.first_site; s < grain.first_site + grain.size(); ++s)
      if (sim.lattice().active[s]) {
        xc += sim.lattice().x[s];
        ++n;
      }
    if (n > 0 && xc / double(n) >= 0.0)
      stop = true;
  };
  if (sim.run(cb))
    throw std::runtime_error("the grain of " + g65_case_file + " never reached the centre");
  const Lattice& lat = sim.lattice();
  const SiteStrain strain = site_volumetric_strain(lat);
  const Body& b = lat.bodies[AbrasionSim::kSpecimen];
  SiteField f;
  f.nx = b.nx;
  f.ny = b.ny;
  for (std::size_t s = b.first_site; s < b.first_site + b.size(); ++s) {
    f.at.push_back({lat.X[s], lat.Y[s]});
    f.tr_eps.push_back(strain.tr_eps[s]);
  }
  f.window = contact_window(f.at, g.grain_n * g.lattice.l0_m, sim.surface_y_m());
  c.msdm = f;
  c.msdm_seconds = seconds_since(t0);

  solve_and_compare(c, setup, progress);
  return c;
}

ConvergenceStudy run_convergence(const SuiteSpec& spec, Progress progress) {
  ConvergenceStudy s;
  s.name = spec.convergence.name;
  s.case_file = spec.convergence.case_file;
  s.constants = spec.convergence.constants.front();
  s.refine = spec.refine;
  s.fem_refine = spec.fem_refine;
  PressedSandCase base = read_case(s.case_file).pressed_sand;
  if (base.refine != 1)
    throw InputError({s.case_file, 0}, "lattice.refine", std::to_string(base.refine),
                     "must be 1 for a convergence study (the study refines it)");
  base.fem.constants = s.constants;
  if (progress)
    progress(fmt::format("convergence: fine FEM (refine {})", s.fem_refine));
  fem::ContactProblem fine(continuum_setup(base, s.fem_refine));
  const fem::SolveReport rep = fine.run();
  if (!rep.converged)
    throw std::runtime_error("the fine FEM reference did not converge");
  s.fem_dofs = rep.n_dofs;
  for (int r : s.refine) {
    if (progress)
      progress(fmt::format("convergence: msdm at refine {}", r));
    const PressedSandCase c = refined(base, r);
    std::size_t its;
    double secs;
    SiteField f = run_msdm(c, its, secs);
    if (progress)
      progress(fmt::format("convergence: sampling the fine FEM at {} sites", f.at.size()));
    std::vector<double> fem = fine.volumetric_strain_at(to_points(f.at));
    const std::vector<bool> all(f.at.size(), true);
    s.whole.push_back(compare_fields(f.tr_eps, fem, f.at, all));
    s.window.push_back(compare_fields(f.tr_eps, fem, f.at, f.window));
    s.h_m.push_back(c.lattice.l0_m);
    s.min_tr_eps.push_back(s.window.back().min_a);
    double sum = 0;
    std::size_t count = 0;
    for (std::size_t k = 0; k < f.at.size(); ++k)
      if (f.window[k]) {
        sum += f.tr_eps[k];
        ++count;
      }
    s.mean_tr_eps.push_back(sum / double(count));
    s.fields.push_back(std::move(f));
    s.fem.push_back(std::move(fem));
  }
  std::vector<double> ew, ea;
  for (std::size_t k = 0; k < s.refine.size(); ++k) {
    ew.push_back(s.window[k].rel_l2);
    ea.push_back(s.whole[k].rel_l2);
  }
  s.order_window = observed_order(s.h_m, ew);
  s.order_whole = observed_order(s.h_m, ea);
  const std::size_t n = s.refine.size();
  s.gci_mean_tr_eps =
      grid_convergence_index(s.mean_tr_eps[n - 1], s.mean_tr_eps[n - 2], s.mean_tr_eps[n - 3],
                             double(s.refine[n - 1]) / s.refine[n - 2]);
  return s;
}

void add_metrics(std::map<std::string, double>& out, const Comparison& c) {
  const std::string p = c.name + "." + role(c.constants) + ".";
  for (const auto& [where, m] : {std::pair{"whole", &c.whole}, std::pair{"window", &c.window}}) {
    const std::string q = p + where + ".";
    out[q + "rel_l2"] = m->rel_l2;
    out[q + "pearson_r"] = m->pearson_r;
    out[q + "sign_agreement"] = m->sign_agreement;
    out[q + "max_abs_error"] = m->max_abs_error;
    out[q + "min_distance_m"] = m->min_distance_m;
  }
}

void add_metrics(std::map<std::string, double>& out, const ConvergenceStudy& s) {
  const std::string p = "convergence." + s.name + "." + role(s.constants) + ".";
  for (std::size_t k = 0; k < s.refine.size(); ++k) {
    const std::string r = fmt::format("r{}", s.refine[k]);
    out[p + "window.rel_l2." + r] = s.window[k].rel_l2;
    out[p + "whole.rel_l2." + r] = s.whole[k].rel_l2;
    out[p + "window.sign_agreement." + r] = s.window[k].sign_agreement;
  }
  out[p + "window.order"] = s.order_window;
  out[p + "whole.order"] = s.order_whole;
  if (s.gci_mean_tr_eps.valid)
    out[p + "gci_mean_tr_eps"] = s.gci_mean_tr_eps.gci_fine;
}

} // namespace msdm::validation
