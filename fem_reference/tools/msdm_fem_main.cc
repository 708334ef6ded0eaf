// msdm-fem: the deal.II elastoplastic contact reference, driven by the same case files as msdm.
//   msdm-fem CASE --out DIR [--loading grain|punch|patch] [--degree 1|2] [--refine R]
//                 [--constants material|lattice] [--linear-solver auto|direct|amg]
//                 [--adaptive-cycles N] [--positions F1,F2,...]
// A pressed-sand case is solved once. A rubber-wheel (g65) case is solved as quasi-static
// snapshots: its grain pressed with the wheel's load at each position of the contact, one
// sub-folder a position. Runs the same under mpirun (every rank takes part in each solve; the
// first writes). Options given on the command line override the case file's [fem] section.
// Exit codes: 0 success, 1 a solve failed, 2 bad input (nothing written).

#include "fem_outputs.hpp"
#include "msdm/abrasion.hpp"
#include "msdm/data_dir.hpp"
#include "msdm/input_error.hpp"
#include "msdm/pressed_sand.hpp"
#include "msdm/tool_exit.hpp"
#include "msdm/version.hpp"
#include "msdm/wheel_load.hpp"
#include "msdm_fem/case_setup.hpp"
#include "msdm_reports/atomic_file.hpp"
#include "msdm_reports/output_folder.hpp"

#include <CLI/CLI.hpp>
#include <deal.II/base/mpi.h>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using msdm::fem::SolveReport;

struct Overrides {
  std::string loading, constants, solver;
  int degree = 0, refine = 0, adaptive_cycles = -1;
  void apply(msdm::FemSpec& f) const {
    if (!loading.empty())
      f.loading = loading;
    if (degree)
      f.degree = degree;
    if (refine)
      f.refine = refine;
    if (!constants.empty())
      f.constants = constants;
    if (!solver.empty())
      f.linear_solver = solver;
    if (adaptive_cycles >= 0)
      f.adaptive_cycles = adaptive_cycles;
  }
};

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
SolvedCase solve_and_write(const msdm::PressedSandCase& c, MPI_Comm comm, const fs::path& dir,
                           const nlohmann::json& extra) {
  msdm::fem::ProblemSetup setup = msdm::fem::setup_from_case(c);
  setup.comm = comm;
  msdm::fem::ContactProblem problem(setup);
  SolvedCase out;
  out.rep = problem.run();
  const SolveReport& rep = out.rep;
  const auto sites = msdm::fem::block_site_positions(c);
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
  msdm::reports::write_stream_atomically(dir / "sites.csv", [&](std::ostream& f) {
    const auto& cols = msdm::fem::sites_columns();
    f << msdm::reports::csv_header(cols);
    for (std::size_t k = 0; k < sites.size(); ++k) {
      const msdm::fem::CellSample& s = cells[k];
      f << msdm::reports::csv_line(
          cols,
          msdm::fem::SiteRow{int(k % c.nx), int(k / c.nx), sites[k][0], sites[k][1], disp[k][0],
                             disp[k][1], tr[k], s.stress[0][0], s.stress[1][1], s.stress[0][1],
                             s.strain[0][0], s.strain[1][1], s.strain[0][1], s.tr_eps, s.alpha});
    }
  });
  msdm::reports::write_stream_atomically(dir / "contact.csv", [&](std::ostream& f) {
    const auto& cols = msdm::fem::contact_columns();
    f << msdm::reports::csv_header(cols);
    for (const auto& n : problem.contact_nodes())
      f << msdm::reports::csv_line(
          cols, msdm::fem::ContactRow{n.x_m, n.force_N, n.pressure_Pa, n.gap_m, n.active});
  });
  nlohmann::json summary = {
      {"tool", "msdm-fem"},
      {"version", MSDM_VERSION},
      {"case_file", c.file},
      {"fem",
       {{"loading", c.fem.loading},
        {"degree", c.fem.degree},
        {"refine", c.fem.refine},
        {"constants", c.fem.constants},
        {"adaptive_cycles", c.fem.adaptive_cycles},
        {"adaptive_fraction", c.fem.adaptive_fraction},
        {"plane", setup.plane == msdm::fem::Plane::stress ? "stress" : "strain"}}},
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
  msdm::reports::write_text_atomically(dir / "summary.json", summary.dump(2) + "\n");
  return out;
}

std::string solver_line(const msdm::PressedSandCase& c, const SolveReport& rep) {
  return fmt::format(
      "{} loading, Q{}, refine {}{}, {} constants: {} dofs on {} rank{}, {} Newton / {} "
      "active-set iterations, {}{}, {:.2f} s, {}",
      c.fem.loading, c.fem.degree, c.fem.refine,
      c.fem.adaptive_cycles ? fmt::format(" + {} adaptive cycles", c.fem.adaptive_cycles) : "",
      c.fem.constants, rep.n_dofs, rep.mpi_ranks, rep.mpi_ranks == 1 ? "" : "s",
      rep.newton_iterations, rep.active_set_iterations, rep.linear_solver,
      rep.linear_iterations ? fmt::format(" ({} CG iterations)", rep.linear_iterations) : "",
      rep.seconds, rep.converged ? "converged" : "NOT converged");
}

std::vector<double> parse_positions(const std::string& text) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !(std::abs(v) < 1.0))
      throw msdm::InputError({"--positions", 0}, "--positions", "\"" + item + "\"",
                             "fractions x/a of the contact half-width a, each in (-1, 1)");
    out.push_back(v);
  }
  if (out.empty())
    throw msdm::InputError({"--positions", 0}, "--positions", "\"\"", "at least one position");
  return out;
}

} // namespace

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm comm = MPI_COMM_WORLD;
  const bool writer = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  CLI::App app{"msdm-fem: deal.II elastoplastic contact reference for msdm case files.\n"
               "A pressed-sand case is solved once; a rubber-wheel (g65) case as quasi-static\n"
               "snapshots of its grain under the wheel's load at --positions in the contact.\n"
               "Runs under mpirun -np N as well (the first rank writes)."};
  app.set_version_flag("--version", std::string("msdm-fem ") + MSDM_VERSION);
  std::string case_file, positions_text = "0,0.25,0.5,0.75,0.9";
  fs::path out;
  Overrides o;
  app.add_option("case", case_file, "case file (TOML), e.g. cases/pressed_sand.toml");
  app.add_option("--out", out, "run folder to write (created if missing)");
  std::string schema_file;
  fs::path schema_check;
  auto* schema = app.add_subcommand(
      "schema", "print an output file's columns or keys (name, unit, meaning) as a Markdown table");
  schema
      ->add_option("file", schema_file,
                   "summary.json (a pressed-sand solve), snapshot/summary.json (one position's "
                   "sub-folder), snapshots/summary.json (a g65 case's folder), sites.csv, "
                   "contact.csv, snapshots.csv")
      ->required()
      ->check(CLI::IsMember(msdm::fem::schema_files()));
  schema->add_option("--check", schema_check,
                     "a summary.json: hold this written file against the declaration instead "
                     "(exit 1 and one line per key that differs)");
  app.add_option("--loading", o.loading, "override fem.loading")
      ->check(CLI::IsMember({"grain", "punch", "patch"}));
  app.add_option("--degree", o.degree, "override fem.degree (1: Q1, 2: Q2)")
      ->check(CLI::Range(1, 2));
  app.add_option("--refine", o.refine, "override fem.refine (elements per lattice spacing)")
      ->check(CLI::Range(1, 32));
  app.add_option("--constants", o.constants, "override fem.constants")
      ->check(CLI::IsMember({"material", "lattice"}));
  app.add_option("--linear-solver", o.solver, "override fem.linear_solver")
      ->check(CLI::IsMember({"auto", "direct", "amg"}));
  app.add_option("--adaptive-cycles", o.adaptive_cycles,
                 "override fem.adaptive_cycles (Kelly refinement cycles after the first solve)")
      ->check(CLI::Range(0, 10));
  app.add_option("--positions", positions_text,
                 "g65 cases: grain positions in the wheel contact as fractions x/a of its "
                 "half-width, comma-separated")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (*schema)
    return msdm::run_tool(
        "msdm-fem",
        [&]() -> int {
          const auto* keys = msdm::fem::json_keys_of(schema_file);
          if (schema_check.empty()) {
            fmt::print("{}", msdm::fem::schema_markdown(schema_file));
            return 0;
          }
          if (!keys)
            throw msdm::InputError({"(command line)", 0}, "--check", schema_check.string(),
                                   "only for a summary.json");
          return msdm::reports::check_json_file(schema_check, *keys);
        },
        writer);
  if (case_file.empty() || out.empty()) {
    if (writer)
      fmt::print(stderr, "msdm-fem: a case file and --out are required (or: msdm-fem schema "
                         "FILE); see --help\n");
    return 2;
  }
  case_file = msdm::shipped_file(case_file); // cases/... from any folder (msdm/data_dir.hpp)

  return msdm::run_tool(
      "msdm-fem",
      [&]() -> int {
        if (msdm::read_problem_kind(case_file) == "g65") {
          const std::vector<double> positions = parse_positions(positions_text);
          msdm::G65Case g = msdm::read_g65_case(case_file).runs.front().c;
          msdm::PressedSandCase base = msdm::fem::static_counterpart(g, 0.0);
          o.apply(base.fem);
          msdm::fem::setup_from_case(base); // refuses impossible combinations before any output
          msdm::check_g65_time_step(g);     // what msdm run would refuse, refused here too
          const msdm::HertzLineContact hertz = msdm::wheel_contact(g);
          const msdm::reports::OutputFolder claim(out, writer); // checked and locked before a solve
          const double a = hertz.half_width_m;
          if (writer)
            fmt::print("msdm-fem: {} snapshots of {} (contact half-width a = {:.4g} mm)\n",
                       positions.size(), case_file, 1e3 * a);
          nlohmann::json list = nlohmann::json::array();
          std::string table = msdm::reports::csv_header(msdm::fem::snapshots_columns());
          bool all_converged = true;
          for (const double s : positions) {
            msdm::PressedSandCase c = base;
            c.force_N = msdm::grain_load_N(g, hertz, s * a);
            const std::string name = fmt::format("x{:+.3f}a", s);
            const SolvedCase r =
                solve_and_write(c, comm, out / name,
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
            table += msdm::reports::csv_line(
                msdm::fem::snapshots_columns(),
                msdm::fem::SnapshotRow{s, s * a, c.force_N, r.rep.contact_force_N, r.min_tr_eps,
                                       r.max_tr_eps, r.rep.max_plastic_strain,
                                       r.rep.newton_iterations, r.rep.n_dofs, r.rep.converged});
            if (writer)
              fmt::print("  x = {:+.3f} a: grain load {:.4g} N, {}; min tr(eps) {:.4g}\n", s,
                         c.force_N, solver_line(c, r.rep), r.min_tr_eps);
          }
          if (writer) {
            msdm::reports::write_text_atomically(out / "snapshots.csv", table);
            const nlohmann::json summary = {
                {"tool", "msdm-fem"},        {"version", MSDM_VERSION},
                {"case_file", case_file},    {"inputs", nlohmann::json::parse(*g.toml_json)},
                {"contact_half_width_m", a}, {"peak_pressure_Pa", hertz.p_max_Pa},
                {"snapshots", list}};
            msdm::reports::write_text_atomically(out / "summary.json", summary.dump(2) + "\n");
            fmt::print("  wrote {}/{{summary.json, snapshots.csv, x.../}}\n", out.string());
          }
          return all_converged ? 0 : 1;
        }

        msdm::CaseFile cf = msdm::read_case(case_file);
        msdm::PressedSandCase& c = cf.pressed_sand;
        o.apply(c.fem);
        msdm::fem::setup_from_case(c); // refuses impossible combinations before any output
        // The case must be one `msdm run` accepts too (one set of [solver] rules, and a material
        // without a finite stable step refused by key rather than failing inside deal.II).
        (void)msdm::build_pressed_sand(c);
        const msdm::reports::OutputFolder claim(out, writer); // checked and locked before a solve
        const SolvedCase r =
            solve_and_write(c, comm, out, {{"inputs", nlohmann::json::parse(c.toml_json)}});
        if (writer) {
          fmt::print("msdm-fem: {}\n", solver_line(c, r.rep));
          fmt::print(
              "  contact force {:.6g} N of {:.6g} N ({} of {} contact nodes active), reaction "
              "{:.6g} N\n  wrote {}/{{summary.json, sites.csv, contact.csv, fem.vtu}}\n",
              r.rep.contact_force_N, c.force_N, r.rep.active_contacts, r.rep.candidate_contacts,
              r.rep.reaction_N, out.string());
        }
        return r.rep.converged ? 0 : 1;
      },
      writer);
}
