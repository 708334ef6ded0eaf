#include "msdm_validation/strain_suite.hpp"

#include "msdm/abrasion.hpp"
#include "msdm/forces.hpp"
#include "msdm/input_error.hpp"
#include "msdm/pressed_sand.hpp"
#include "msdm/strain.hpp"
#include "msdm/toml_reader.hpp"
#include "msdm_fem/case_setup.hpp"
#include "msdm_validation/grain_frame.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <stdexcept>

namespace msdm::validation {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string role(FemConstants constants) {
  return constants == FemConstants::lattice ? "verification" : "validation";
}

SuiteSpec read_suite(const std::string& path) {
  const toml::table root = parse_toml_file(path);
  TomlReader top(root, path, "", 1);
  top.allow({"comparison", "convergence", "dynamic"});
  SuiteSpec spec;
  const fs::path dir = fs::path(path).parent_path();
  auto resolve = [&](const std::string& p) { return (dir / p).lexically_normal().string(); };
  // The allowed names are fem_choice_names<FemConstants>(), the case files' own.
  auto constants_of = [&](const TomlReader& r, const toml::table& t) {
    std::string names;
    for (const char* n : fem_choice_names<FemConstants>())
      names += (names.empty() ? "\"" : "\" or \"") + std::string(n);
    names += "\"";
    std::vector<FemConstants> out;
    const toml::array* a = t["constants"].as_array();
    if (!a)
      r.fail("constants", "(missing)", "an array of " + names);
    for (const auto& v : *a) {
      const auto s = v.value<std::string>();
      try {
        out.push_back(fem_choice<FemConstants>(s.value_or("")));
      } catch (const std::invalid_argument&) {
        r.fail("constants", "(array)", "each entry must be " + names);
      }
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
  // One study per table: [convergence] (one) or [[convergence]] (several).
  auto convergence = [&](const TomlReader& r, const toml::table& t) {
    r.allow({"name", "case", "constants", "refine", "fem_refine", "load_factor"});
    ConvergenceSpec c;
    c.name = r.string("name");
    c.case_file = resolve(r.string("case"));
    c.constants = fem_choice<FemConstants>(
        r.choice("constants", "lattice", fem_choice_names<FemConstants>()));
    c.refine.clear();
    const toml::array* a = t["refine"].as_array();
    if (!a || a->size() < 3)
      r.fail("refine", "(array)", "at least three refinement levels, e.g. [1, 2, 4]");
    for (const auto& v : *a) {
      auto i = v.value<int64_t>();
      if (!i || *i < 1 || *i > 16)
        r.fail("refine", "(array)", "integers in [1, 16]");
      c.refine.push_back(int(*i));
    }
    c.fem_refine = int(r.integer("fem_refine", 8, 2, 32, "even, so the grain edges fall on nodes"));
    if (c.fem_refine % 2 != 0)
      r.fail("fem_refine", std::to_string(c.fem_refine), "must be even");
    c.load_factor = r.number("load_factor", 1.0,
                             Range::open_closed(0.0, 1.0, "the grain's force times this factor"));
    for (const ConvergenceSpec& other : spec.convergence)
      if (other.name == c.name)
        r.fail("name", c.name, "a name no other convergence study of this suite has");
    spec.convergence.push_back(std::move(c));
  };
  if (root["convergence"].is_table()) {
    convergence(top.table("convergence", true), *root["convergence"].as_table());
  } else if (const toml::array* arr = root["convergence"].as_array()) {
    for (std::size_t k = 0; k < arr->size(); ++k) {
      const toml::table* t = (*arr)[k].as_table();
      if (!t)
        top.fail("convergence", "(array)", "tables: [convergence] or [[convergence]]");
      convergence(TomlReader(*t, path, fmt::format("convergence[{}]", k),
                             int((*arr)[k].source().begin.line)),
                  *t);
    }
  }
  return spec;
}

std::vector<bool> contact_window(int nx, int ny, int grain_width_sites) {
  // |x| <= 1.5 w and top - y <= 1.5 w in doubled site units: integers, no rounding at the edge.
  std::vector<bool> m(std::size_t(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      m[std::size_t(j) * nx + i] = std::abs(2 * i - (nx - 1)) <= 3 * grain_width_sites &&
                                   2 * (ny - 1 - j) <= 3 * grain_width_sites;
  return m;
}

std::vector<bool> corner_disks(int nx, int ny, int corner_x2, int radius2) {
  std::vector<bool> m(std::size_t(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const long x2 = 2 * i - (nx - 1), y2 = 2 * (ny - 1 - j);
      const long dl = x2 + corner_x2, dr = x2 - corner_x2, r2 = long(radius2) * radius2;
      m[std::size_t(j) * nx + i] = dl * dl + y2 * y2 <= r2 || dr * dr + y2 * y2 <= r2;
    }
  return m;
}

namespace {

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The case refined by r (the case file itself must be at refine 1), nested: the sites of each
// level are sites of the next, the block and the grain span the same region at every level.
PressedSandCase refined(const PressedSandCase& base, int r) {
  PressedSandCase c = base;
  c.refine = r;
  c.nx = (base.nx - 1) * r + 1;
  c.ny = (base.ny - 1) * r + 1;
  c.grain_n = (base.grain_n - 1) * r + 1;
  c.lattice.l0_m = base.lattice.l0_m / r;
  return c;
}

// Where the window and the corner disks are, in the sites of one level.
struct WindowGeometry {
  int width_sites = 0; // w, the window's unit, in spacings
  int corner_x2 = 0;   // the grain corners' distance from the centre line, in half spacings
  int radius2 = 0;     // the corner disks' radius (two thesis spacings), in half spacings
};

// A case as read (its own refine r0 applied by the reader): w = n spacings, corners at the
// grain's outer sites, disks of two unrefined spacings.
WindowGeometry window_of(const PressedSandCase& c) {
  return {c.grain_n, c.grain_n - 1, 4 * c.refine};
}

void mark_window(SiteField& f, const WindowGeometry& g) {
  f.window = contact_window(f.nx, f.ny, g.width_sites);
  f.corners = corner_disks(f.nx, f.ny, g.corner_x2, g.radius2);
  f.window_no_corners.resize(f.window.size());
  for (std::size_t k = 0; k < f.window.size(); ++k) {
    f.window_no_corners[k] = f.window[k] && !f.corners[k];
    f.corners[k] = f.corners[k] && f.window[k];
  }
}

SiteField run_msdm(const PressedSandCase& c, const WindowGeometry& g, std::size_t& iterations,
                   double& seconds) {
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
  for (std::size_t s = b.first_site; s < b.first_site + b.size(); ++s) {
    f.at.push_back({lat.X[s], lat.Y[s]});
    f.tr_eps.push_back(res.site_strain.tr_eps[s]);
  }
  mark_window(f, g);
  f.lattice = std::make_shared<const Lattice>(lat);
  return f;
}

// MSDM's site estimator on another solution's displacements at the block's sites.
std::vector<double> lattice_estimator(const Lattice& solved,
                                      const std::vector<dealii::Tensor<1, 2>>& u) {
  Lattice lat = solved;
  const Body& b = lat.bodies[PressedSandProblem::kBlock];
  for (std::size_t k = 0; k < b.size(); ++k) {
    const std::size_t s = b.first_site + k;
    lat.x[s] = lat.X[s] + u[k][0];
    lat.y[s] = lat.Y[s] + u[k][1];
  }
  const SiteStrain st = site_volumetric_strain(lat);
  return std::vector<double>(st.tr_eps.begin() + std::ptrdiff_t(b.first_site),
                             st.tr_eps.begin() + std::ptrdiff_t(b.first_site + b.size()));
}

// Cell averages of tr(eps) over the window's lattice cells: MSDM's area change of each cell,
// and the continuum's exact average, the flux of u through the cell's edges over its area
// (Gauss-Legendre, three points on each of the 'segments' element edges an edge spans, exact
// for the FEM's polynomial u). Cell centres in 'at'; 'away' marks the cells none of whose
// sites lies in a corner disk.
void cell_averages(const SiteField& f, const fem::ContactProblem& fine, int segments,
                   std::vector<double>& msdm, std::vector<double>& cont, std::vector<Point2>& at,
                   std::vector<bool>& away) {
  const Lattice& lat = *f.lattice;
  const Body& b = lat.bodies[PressedSandProblem::kBlock];
  const CellStrain cs = cell_volumetric_strain(lat);
  const double h = lat.spec.l0_m;
  static const double gx[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
  static const double gw[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  // Integral of u_c along the edge from p to p + h e (e a unit axis, c the normal component).
  auto edge = [&](double x0, double y0, bool along_x, int c) {
    std::vector<dealii::Point<2>> pts;
    std::vector<double> w;
    const double seg = h / segments;
    for (int k = 0; k < segments; ++k)
      for (int q = 0; q < 3; ++q) {
        const double t = (k + 0.5 + 0.5 * gx[q]) * seg;
        pts.emplace_back(along_x ? x0 + t : x0, along_x ? y0 : y0 + t);
        w.push_back(0.5 * seg * gw[q]);
      }
    const std::vector<dealii::Tensor<1, 2>> u = fine.displacement_at(pts);
    double sum = 0.0;
    for (std::size_t k = 0; k < u.size(); ++k)
      sum += w[k] * u[k][c];
    return sum;
  };
  for (std::size_t k = 0; k < cs.corners.size(); ++k) {
    const auto& q = cs.corners[k];
    if (q[0] < b.first_site || q[0] >= b.first_site + b.size())
      continue;
    bool inside = true, clear = true;
    for (std::size_t s : q) {
      inside = inside && f.window[s - b.first_site];
      clear = clear && f.window_no_corners[s - b.first_site];
    }
    if (!inside)
      continue;
    double x0 = INFINITY, y0 = INFINITY;
    for (std::size_t s : q) {
      x0 = std::min(x0, lat.X[s]);
      y0 = std::min(y0, lat.Y[s]);
    }
    const double flux = edge(x0 + h, y0, false, 0) - edge(x0, y0, false, 0) +
                        edge(x0, y0 + h, true, 1) - edge(x0, y0, true, 1);
    msdm.push_back(cs.area_change[k]);
    cont.push_back(flux / (h * h));
    at.push_back({x0 + 0.5 * h, y0 + 0.5 * h});
    away.push_back(clear);
  }
}

std::vector<dealii::Point<2>> to_points(const std::vector<Point2>& at) {
  std::vector<dealii::Point<2>> p;
  for (const Point2& a : at)
    p.emplace_back(a.x, a.y);
  return p;
}

// The continuum the lattice discretises: the region its sites span (node-based cells, docs/
// decisions.md), the block (nx - 1) l0 x (ny - 1) l0 with its top on the top sites and the grain
// (n - 1) l0 wide, as the same-node reference of case_setup has it, meshed r times finer.
// Nested refinements of the lattice ((nx - 1) r + 1 sites) span the same region.
fem::ProblemSetup continuum_setup(const PressedSandCase& base, int fem_refine) {
  PressedSandCase c = base;
  fem::ProblemSetup s = fem::setup_from_case(c);
  const double l0 = base.lattice.l0_m;
  const unsigned r = unsigned(fem_refine);
  s.block = fem::MeshedRect::uniform(-0.5 * (base.nx - 1) * l0, 0.0, (base.nx - 1) * l0,
                                     (base.ny - 1) * l0, unsigned(base.nx - 1) * r,
                                     unsigned(base.ny - 1) * r);
  const double w = (base.grain_n - 1) * l0;
  s.grain =
      fem::MeshedRect::uniform(-0.5 * w, (base.ny - 1) * l0 + l0 / r, w, w,
                               unsigned(base.grain_n - 1) * r, unsigned(base.grain_n - 1) * r);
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
  c.window_no_corners = compare_fields(c.msdm.tr_eps, c.fem, c.msdm.at, c.msdm.window_no_corners);
  c.corners = compare_fields(c.msdm.tr_eps, c.fem, c.msdm.at, c.msdm.corners);
  if (!c.msdm_grain_frame.empty()) {
    c.grain_frame_window = compare_fields(c.msdm_grain_frame, c.fem, c.msdm.at, c.msdm.window);
    c.grain_frame_window_no_corners =
        compare_fields(c.msdm_grain_frame, c.fem, c.msdm.at, c.msdm.window_no_corners);
  }
  if (!c.msdm_time_window.empty()) {
    c.time_window_window = compare_fields(c.msdm_time_window, c.fem, c.msdm.at, c.msdm.window);
    c.time_window_window_no_corners =
        compare_fields(c.msdm_time_window, c.fem, c.msdm.at, c.msdm.window_no_corners);
  }
  if (!c.msdm_at_rest.empty()) {
    c.at_rest_window = compare_fields(c.msdm.tr_eps, c.msdm_at_rest, c.msdm.at, c.msdm.window);
    c.at_rest_window_no_corners =
        compare_fields(c.msdm.tr_eps, c.msdm_at_rest, c.msdm.at, c.msdm.window_no_corners);
    c.at_rest_fem_window = compare_fields(c.msdm_at_rest, c.fem, c.msdm.at, c.msdm.window);
    c.at_rest_fem_window_no_corners =
        compare_fields(c.msdm_at_rest, c.fem, c.msdm.at, c.msdm.window_no_corners);
  }
  if (c.msdm.lattice) { // a static solve: its lattice is at rest, the estimator applies
    c.fem_lattice_estimator =
        lattice_estimator(*c.msdm.lattice, prob.displacement_at(to_points(c.msdm.at)));
    c.like_window =
        compare_fields(c.msdm.tr_eps, c.fem_lattice_estimator, c.msdm.at, c.msdm.window);
    c.like_window_no_corners =
        compare_fields(c.msdm.tr_eps, c.fem_lattice_estimator, c.msdm.at, c.msdm.window_no_corners);
  }
}
} // namespace

Comparison run_comparison(const std::string& name, const std::string& case_file,
                          FemConstants constants, Progress progress) {
  Comparison c;
  c.name = name;
  c.constants = constants;
  c.case_file = case_file;
  PressedSandCase pc = read_case(case_file).pressed_sand;
  pc.fem.constants = constants;
  const fem::ProblemSetup setup = fem::setup_from_case(pc); // refuses impossible combinations
  if (progress)
    progress(fmt::format("{} ({}): msdm", name, role(constants)));
  c.msdm = run_msdm(pc, window_of(pc), c.msdm_iterations, c.msdm_seconds);
  solve_and_compare(c, setup, progress);
  return c;
}

Comparison run_dynamic_snapshot(const std::string& name, const std::string& g65_case_file,
                                FemConstants constants, Progress progress) {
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
  c.grain_load_N = pc.force_N;
  pc.fem.constants = constants;
  const fem::ProblemSetup setup = fem::setup_from_case(pc);

  if (progress)
    progress(fmt::format("{} ({}): msdm pass to the contact centre", name, role(constants)));
  const auto t0 = Clock::now();
  std::atomic<bool> stop{false};
  AbrasionCallbacks cb;
  cb.stop = &stop;
  const Body& grain = sim.lattice().bodies[1];
  const Body& b = sim.lattice().bodies[AbrasionSim::kSpecimen];
  const double l0 = g.lattice.l0_m;
  // Samples for the grain-frame average: the specimen's field each time the grain's centre
  // first reaches k spacings past the contact centre, k = -K..K, accumulated at the site k
  // columns back (where the grain-relative point was at k = 0). The instant comparison is k = 0.
  const int K = kGrainFrameHalfSamples;
  int next_k = -K;
  GrainFrameAverage frame(b.nx, b.ny);
  std::vector<double> instant;
  auto sample = [&](int k) {
    const SiteStrain st = site_volumetric_strain(sim.lattice());
    const std::vector<double> block(st.tr_eps.begin() + std::ptrdiff_t(b.first_site),
                                    st.tr_eps.begin() + std::ptrdiff_t(b.first_site + b.size()));
    frame.add(block, k);
    if (k == 0)
      instant = block;
    // What the grain does to the specimen at this sample: its contact force (body_net_force).
    const NetForce on_specimen = body_net_force(sim.lattice(), AbrasionSim::kSpecimen);
    c.grain_contact_fx_N.push_back(on_specimen.fx_N);
    c.grain_contact_fy_N.push_back(-on_specimen.fy_N);
    c.wheel_on_grain_N.push_back(sim.wheel_force_N());
  };
  // The time average: every step while the grain's centre is within a window of travel centred
  // on the contact centre (kTimeWindowSpacings long), the field and the contact force.
  std::vector<double> window_sum(b.size(), 0.0);
  std::size_t window_steps = 0;
  double window_fy = 0.0;
  const double half_window = 0.5 * kTimeWindowSpacings * l0;
  cb.checkpoint = [&] {
    double xc = 0;
    std::size_t n = 0;
    for (std::size_t s = grain.first_site; s < grain.first_site + grain.size(); ++s)
      if (sim.lattice().active[s]) {
        xc += sim.lattice().x[s];
        ++n;
      }
    if (n == 0)
      return;
    if (std::abs(xc / double(n)) <= half_window) {
      const SiteStrain st = site_volumetric_strain(sim.lattice());
      for (std::size_t k = 0; k < b.size(); ++k)
        window_sum[k] += st.tr_eps[b.first_site + k];
      window_fy -= body_net_force(sim.lattice(), AbrasionSim::kSpecimen).fy_N;
      ++window_steps;
    }
    while (next_k <= K && xc / double(n) >= double(next_k) * l0)
      sample(next_k++);
    if (next_k > K)
      stop = true;
  };
  if (sim.run(cb))
    throw std::runtime_error("the grain of " + g65_case_file + " never reached " +
                             std::to_string(K) + " spacings past the centre");
  SiteField f;
  f.nx = b.nx;
  f.ny = b.ny;
  // The static counterpart's block has its bottom at y = 0 (with an absorbing layer the
  // lattice's is at -L l0; fem::static_counterpart).
  const Lattice& lat = sim.lattice();
  const double y_shift = -b.j0 * l0;
  for (std::size_t s = b.first_site; s < b.first_site + b.size(); ++s)
    f.at.push_back({lat.X[s], lat.Y[s] + y_shift});
  f.tr_eps = instant;
  c.msdm_grain_frame = frame.mean();
  c.grain_frame_samples = frame.samples();
  if (window_steps == 0)
    throw std::runtime_error("the snapshot of " + g65_case_file +
                             " took no step inside its time window");
  for (double v : window_sum)
    c.msdm_time_window.push_back(v / double(window_steps));
  c.time_window_steps = window_steps;
  c.time_window_contact_fy_N = window_fy / double(window_steps);
  mark_window(f, {g.grain_n, g.grain_n - 1, 4 * g.refine});
  c.msdm = f;
  c.msdm_seconds = seconds_since(t0);

  if (progress)
    progress(fmt::format("{} ({}): msdm at rest", name, role(constants)));
  std::size_t its = 0;
  double secs = 0;
  const SiteField rest = run_msdm(pc, window_of(pc), its, secs);
  if (rest.tr_eps.size() != c.msdm.tr_eps.size())
    throw std::logic_error("the snapshot's static counterpart has another block than its lattice");
  c.msdm_at_rest = rest.tr_eps;

  solve_and_compare(c, setup, progress);
  return c;
}

ConvergenceStudy run_convergence(const ConvergenceSpec& spec, Progress progress) {
  ConvergenceStudy s;
  s.name = spec.name;
  s.case_file = spec.case_file;
  s.constants = spec.constants;
  s.refine = spec.refine;
  s.fem_refine = spec.fem_refine;
  s.load_factor = spec.load_factor;
  PressedSandCase base = read_case(s.case_file).pressed_sand;
  if (base.refine != 1)
    throw InputError({s.case_file, 0}, "lattice.refine", std::to_string(base.refine),
                     "must be 1 for a convergence study (the study refines it)");
  base.fem.constants = s.constants;
  base.force_N *= s.load_factor;
  s.force_N = base.force_N;
  if (progress)
    progress(fmt::format("convergence {}: fine FEM (refine {})", s.name, s.fem_refine));
  fem::ContactProblem fine(continuum_setup(base, s.fem_refine));
  const fem::SolveReport rep = fine.run();
  if (!rep.converged)
    throw std::runtime_error("the fine FEM reference did not converge");
  s.fem_dofs = rep.n_dofs;
  for (int r : s.refine) {
    if (progress)
      progress(fmt::format("convergence {}: msdm at refine {}", s.name, r));
    const PressedSandCase c = refined(base, r);
    std::size_t its;
    double secs;
    // The window and the corner disks fixed in physical units at every level.
    SiteField f = run_msdm(c, {base.grain_n * r, (base.grain_n - 1) * r, 4 * r}, its, secs);
    if (progress)
      progress(
          fmt::format("convergence {}: sampling the fine FEM at {} sites", s.name, f.at.size()));
    std::vector<double> fem = fine.volumetric_strain_at(to_points(f.at));
    const std::vector<bool> all(f.at.size(), true);
    s.whole.push_back(compare_fields(f.tr_eps, fem, f.at, all));
    s.window.push_back(compare_fields(f.tr_eps, fem, f.at, f.window));
    s.window_no_corners.push_back(compare_fields(f.tr_eps, fem, f.at, f.window_no_corners));
    s.corners.push_back(compare_fields(f.tr_eps, fem, f.at, f.corners));
    if (s.fem_refine % r != 0)
      throw std::runtime_error(fmt::format(
          "convergence: fem_refine {} is not a multiple of refine {}: the lattice cells would "
          "cut the FEM's elements",
          s.fem_refine, r));
    std::vector<double> cm, cc;
    std::vector<Point2> centres;
    std::vector<bool> away;
    cell_averages(f, fine, s.fem_refine / r, cm, cc, centres, away);
    s.cells.push_back(compare_fields(cm, cc, centres, std::vector<bool>(cm.size(), true)));
    s.cells_no_corners.push_back(compare_fields(cm, cc, centres, away));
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
  // Observed order of one metric over the levels.
  auto order = [&](const std::vector<FieldMetrics>& m) {
    std::vector<double> e;
    for (const FieldMetrics& f : m)
      e.push_back(f.rel_l2);
    return observed_order(s.h_m, e);
  };
  s.order_window = order(s.window);
  s.order_whole = order(s.whole);
  s.order_window_no_corners = order(s.window_no_corners);
  s.order_cells = order(s.cells);
  s.order_cells_no_corners = order(s.cells_no_corners);
  const std::size_t n = s.refine.size();
  s.gci_mean_tr_eps =
      grid_convergence_index(s.mean_tr_eps[n - 1], s.mean_tr_eps[n - 2], s.mean_tr_eps[n - 3],
                             double(s.refine[n - 1]) / s.refine[n - 2]);
  return s;
}

void add_metrics(std::map<std::string, double>& out, const Comparison& c) {
  const std::string p = c.name + "." + role(c.constants) + ".";
  std::vector<std::pair<const char*, const FieldMetrics*>> parts = {
      {"whole", &c.whole},
      {"window", &c.window},
      {"window_no_corners", &c.window_no_corners},
      {"corners", &c.corners}};
  if (!c.fem_lattice_estimator.empty()) {
    parts.push_back({"like_estimator.window", &c.like_window});
    parts.push_back({"like_estimator.window_no_corners", &c.like_window_no_corners});
  }
  if (!c.msdm_grain_frame.empty()) {
    parts.push_back({"grain_frame.window", &c.grain_frame_window});
    parts.push_back({"grain_frame.window_no_corners", &c.grain_frame_window_no_corners});
  }
  if (!c.msdm_time_window.empty()) {
    parts.push_back({"time_window.window", &c.time_window_window});
    parts.push_back({"time_window.window_no_corners", &c.time_window_window_no_corners});
    out[p + "grain_contact.fy_time_window_over_load"] = c.time_window_contact_fy_N / c.grain_load_N;
  }
  if (!c.grain_contact_fy_N.empty()) {
    // The grain's contact force at the samples over its static counterpart's load.
    const auto& fy = c.grain_contact_fy_N;
    const auto& fx = c.grain_contact_fx_N;
    const double F = c.grain_load_N;
    double sum_y = 0, sum_x = 0;
    for (std::size_t k = 0; k < fy.size(); ++k) {
      sum_y += fy[k];
      sum_x += fx[k];
    }
    const std::string q = p + "grain_contact.";
    out[q + "fy_instant_over_load"] = fy[fy.size() / 2] / F;
    out[q + "fy_mean_over_load"] = sum_y / double(fy.size()) / F;
    out[q + "fy_min_over_load"] = *std::min_element(fy.begin(), fy.end()) / F;
    out[q + "fy_max_over_load"] = *std::max_element(fy.begin(), fy.end()) / F;
    out[q + "fx_instant_over_load"] = fx[fx.size() / 2] / F;
    out[q + "fx_mean_over_load"] = sum_x / double(fx.size()) / F;
  }
  if (!c.msdm_at_rest.empty()) {
    parts.push_back({"against_at_rest.window", &c.at_rest_window});
    parts.push_back({"against_at_rest.window_no_corners", &c.at_rest_window_no_corners});
    parts.push_back({"at_rest.window", &c.at_rest_fem_window});
    parts.push_back({"at_rest.window_no_corners", &c.at_rest_fem_window_no_corners});
  }
  for (const auto& [where, m] : parts) {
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
    out[p + "window_no_corners.rel_l2." + r] = s.window_no_corners[k].rel_l2;
    out[p + "corners.rel_l2." + r] = s.corners[k].rel_l2;
    out[p + "cells.rel_l2." + r] = s.cells[k].rel_l2;
    out[p + "cells_no_corners.rel_l2." + r] = s.cells_no_corners[k].rel_l2;
  }
  out[p + "window.order"] = s.order_window;
  out[p + "window_no_corners.order"] = s.order_window_no_corners;
  out[p + "cells.order"] = s.order_cells;
  out[p + "cells_no_corners.order"] = s.order_cells_no_corners;
  out[p + "whole.order"] = s.order_whole;
  if (s.gci_mean_tr_eps.valid)
    out[p + "gci_mean_tr_eps"] = s.gci_mean_tr_eps.gci_fine;
}

} // namespace msdm::validation
