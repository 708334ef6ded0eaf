// msdm-fem's two kinds of run: a pressed-sand case solved once, a rubber-wheel case as
// quasi-static snapshots. Each rank takes part in every solve; the first writes the folder.

#include "fem_runs.hpp"

#include "fem_outputs.hpp"
#include "msdm/abrasion.hpp"
#include "msdm/pressed_sand.hpp"
#include "msdm/wheel_load.hpp"
#include "msdm_fem/case_setup.hpp"
#include "msdm_reports/atomic_file.hpp"
#include "msdm_reports/output_folder.hpp"
#include "msdm_reports/summary_header.hpp"

#include <algorithm>
#include <deal.II/base/mpi.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace msdm::fem {

void Overrides::apply(FemSpec& f) const {
  if (!loading.empty())
    f.loading = fem_choice<FemLoading>(loading);
  if (degree)
    f.degree = degree;
  if (refine)
    f.refine = refine;
  if (!constants.empty())
    f.constants = fem_choice<FemConstants>(constants);
  if (!solver.empty())
    f.linear_solver = fem_choice<FemSolver>(solver);
  if (adaptive_cycles >= 0)
    f.adaptive_cycles = adaptive_cycles;
}

namespace {

namespace fs = std::filesystem;

nlohmann::json solver_json(const SolveReport& rep) {
  nlohmann::json cycles = nlohmann::json::array();
  for (const auto& c : rep.cycles)
    cycles.push_back({{"dofs", c.n_dofs},
                      {"cells", c.n_cells},
                      {"newton_iterations", c.newton_iterations},
                      {"linear_iterations", c.linear_iterations},
                      {"contact_force_N", c.contact_force_N},
                      {"seconds", c.seconds}});
  return {{"converged", rep.converged},
          {"newton_iterations", rep.newton_iterations},
          {"active_set_iterations", rep.active_set_iterations},
          {"linear_solves", rep.linear_solves},
          {"linear_iterations", rep.linear_iterations},
          {"linear_solver", rep.linear_solver},
          {"relative_residual", rep.relative_residual},
          {"dofs", rep.n_dofs},
          {"cells", rep.n_cells},
          {"mpi_ranks", rep.mpi_ranks},
          {"cycles", cycles}};
}

struct SolvedCase {
  SolveReport rep;
  double min_tr_eps = 0.0, max_tr_eps = 0.0; // at the block's sites
};

// Solves c's FEM problem on every rank; the first rank writes DIR/{fem.vtu, sites.csv,
// contact.csv, summary.json}. 'extra' is merged into summary.json.
SolvedCase solve_and_write(const PressedSandCase& c, MPI_Comm comm, const fs::path& dir,
                           const nlohmann::json& extra) {
  ProblemSetup setup = setup_from_case(c);
  setup.comm = comm;
  ContactProblem problem(setup);
  SolvedCase out;
  out.rep = problem.run();
  const SolveReport& rep = out.rep;
  const auto sites = block_site_positions(c);
  const std::vector<double> tr = problem.volumetric_strain_at(sites);
  const auto disp = problem.displacement_at(sites);
  const auto cells = problem.samples_at(sites); // collective
  out.min_tr_eps = *std::min_element(tr.begin(), tr.end());
  out.max_tr_eps = *std::max_element(tr.begin(), tr.end());
  const bool writer = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  if (writer)
    fs::create_directories(dir);
  problem.write_vtu((dir / "fem.vtu").string()); // collective; the first rank writes
  if (!writer)
    return out;
  reports::write_stream_atomically(dir / "sites.csv", [&](std::ostream& f) {
    const auto& cols = sites_columns();
    f << reports::csv_header(cols);
    for (std::size_t k = 0; k < sites.size(); ++k) {
      const CellSample& s = cells[k];
      f << reports::csv_line(cols, SiteRow{int(k % c.nx), int(k / c.nx), sites[k][0], sites[k][1],
                                           disp[k][0], disp[k][1], tr[k], s.stress[0][0],
                                           s.stress[1][1], s.stress[0][1], s.strain[0][0],
                                           s.strain[1][1], s.strain[0][1], s.tr_eps, s.alpha});
    }
  });
  reports::write_stream_atomically(dir / "contact.csv", [&](std::ostream& f) {
    const auto& cols = contact_columns();
    f << reports::csv_header(cols);
    for (const auto& n : problem.contact_nodes())
      f << reports::csv_line(cols, ContactRow{n.x_m, n.force_N, n.pressure_Pa, n.gap_m, n.active});
  });
  nlohmann::json summary = {{"case_file", c.file},
                            {"fem",
                             {{"loading", to_string(c.fem.loading)},
                              {"degree", c.fem.degree},
                              {"refine", c.fem.refine},
                              {"constants", to_string(c.fem.constants)},
                              {"adaptive_cycles", c.fem.adaptive_cycles},
                              {"adaptive_fraction", c.fem.adaptive_fraction},
                              {"plane", setup.plane == Plane::stress ? "stress" : "strain"}}},
                            {"solver", solver_json(rep)},
                            {"results",
                             {{"force_N", c.force_N},
                              {"contact_force_N", rep.contact_force_N},
                              {"reaction_N", rep.reaction_N},
                              {"active_contacts", rep.active_contacts},
                              {"candidate_contacts", rep.candidate_contacts},
                              {"max_equivalent_plastic_strain", rep.max_plastic_strain},
                              {"min_tr_eps_at_sites", out.min_tr_eps},
                              {"max_tr_eps_at_sites", out.max_tr_eps}}},
                            {"timings_s",
                             {{"total", rep.seconds},
                              {"setup", rep.phases.setup},
                              {"assembly", rep.phases.assembly},
                              {"linear_solve", rep.phases.linear_solve},
                              {"projection", rep.phases.projection}}},
                            {"files", {"fem.vtu", "sites.csv", "contact.csv"}}};
  summary.update(extra);
  summary.update(reports::summary_header("msdm-fem"));
  reports::write_text_atomically(dir / "summary.json", summary.dump(2) + "\n");
  return out;
}

std::string solver_line(const PressedSandCase& c, const SolveReport& rep) {
  return fmt::format(
      "{} loading, Q{}, refine {}{}, {} constants: {} dofs on {} rank{}, {} Newton / {} "
      "active-set iterations, {}{}, {:.2f} s, {}",
      to_string(c.fem.loading), c.fem.degree, c.fem.refine,
      c.fem.adaptive_cycles ? fmt::format(" + {} adaptive cycles", c.fem.adaptive_cycles) : "",
      to_string(c.fem.constants), rep.n_dofs, rep.mpi_ranks, rep.mpi_ranks == 1 ? "" : "s",
      rep.newton_iterations, rep.active_set_iterations, rep.linear_solver,
      rep.linear_iterations ? fmt::format(" ({} CG iterations)", rep.linear_iterations) : "",
      rep.seconds, rep.converged ? "converged" : "NOT converged");
}

} // namespace

int run_snapshots(const std::string& case_file, const std::vector<double>& positions,
                  const Overrides& o, const std::filesystem::path& out, MPI_Comm comm) {
  const bool writer = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  G65Case g = read_g65_case(case_file).runs.front().c;
  PressedSandCase base = static_counterpart(g, 0.0);
  o.apply(base.fem);
  setup_from_case(base);  // refuses impossible combinations before any output
  check_g65_time_step(g); // what msdm run would refuse, refused here too
  const HertzLineContact hertz = wheel_contact(g);
  const reports::OutputFolder claim(out, writer); // checked and locked before a solve
  const double a = hertz.half_width_m;
  if (writer)
    fmt::print("msdm-fem: {} snapshots of {} (contact half-width a = {:.4g} mm)\n",
               positions.size(), case_file, 1e3 * a);
  nlohmann::json list = nlohmann::json::array();
  std::string table = reports::csv_header(snapshots_columns());
  bool all_converged = true;
  for (const double s : positions) {
    PressedSandCase c = base;
    c.force_N = grain_load_N(g, hertz, s * a);
    const std::string name = fmt::format("x{:+.3f}a", s);
    const SolvedCase r = solve_and_write(c, comm, out / name,
                                         {{"snapshot",
                                           {{"g65_case", case_file},
                                            {"x_over_a", s},
                                            {"x_m", s * a},
                                            {"contact_half_width_m", a},
                                            {"wheel_pressure_Pa", hertz.pressure_Pa(s * a)}}}});
    all_converged = all_converged && r.rep.converged;
    list.push_back({{"folder", name},
                    {"x_over_a", s},
                    {"x_m", s * a},
                    {"force_N", c.force_N},
                    {"contact_force_N", r.rep.contact_force_N},
                    {"min_tr_eps_at_sites", r.min_tr_eps},
                    {"max_tr_eps_at_sites", r.max_tr_eps},
                    {"converged", r.rep.converged}});
    table += reports::csv_line(snapshots_columns(),
                               SnapshotRow{s, s * a, c.force_N, r.rep.contact_force_N, r.min_tr_eps,
                                           r.max_tr_eps, r.rep.max_plastic_strain,
                                           r.rep.newton_iterations, r.rep.n_dofs, r.rep.converged});
    if (writer)
      fmt::print("  x = {:+.3f} a: grain load {:.4g} N, {}; min tr(eps) {:.4g}\n", s, c.force_N,
                 solver_line(c, r.rep), r.min_tr_eps);
  }
  if (writer) {
    reports::write_text_atomically(out / "snapshots.csv", table);
    nlohmann::json summary = {{"case_file", case_file},
                              {"inputs", nlohmann::json::parse(*g.toml_json)},
                              {"contact_half_width_m", a},
                              {"peak_pressure_Pa", hertz.p_max_Pa},
                              {"snapshots", list}};
    summary.update(reports::summary_header("msdm-fem"));
    reports::write_text_atomically(out / "summary.json", summary.dump(2) + "\n");
    fmt::print("  wrote {}/{{summary.json, snapshots.csv, x.../}}\n", out.string());
  }
  return all_converged ? 0 : 1;
}

int run_pressed_sand(const std::string& case_file, const Overrides& o,
                     const std::filesystem::path& out, MPI_Comm comm) {
  const bool writer = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  CaseFile cf = read_case(case_file);
  PressedSandCase& c = cf.pressed_sand;
  o.apply(c.fem);
  setup_from_case(c); // refuses impossible combinations before any output
  // The case must be one `msdm run` accepts too (one set of [solver] rules, and a material
  // without a finite stable step refused by key rather than failing inside deal.II).
  (void)build_pressed_sand(c);
  const reports::OutputFolder claim(out, writer); // checked and locked before a solve
  const SolvedCase r =
      solve_and_write(c, comm, out, {{"inputs", nlohmann::json::parse(c.toml_json)}});
  if (writer) {
    fmt::print("msdm-fem: {}\n", solver_line(c, r.rep));
    fmt::print("  contact force {:.6g} N of {:.6g} N ({} of {} contact nodes active), reaction "
               "{:.6g} N\n  wrote {}/{{summary.json, sites.csv, contact.csv, fem.vtu}}\n",
               r.rep.contact_force_N, c.force_N, r.rep.active_contacts, r.rep.candidate_contacts,
               r.rep.reaction_N, out.string());
  }
  return r.rep.converged ? 0 : 1;
}

} // namespace msdm::fem
