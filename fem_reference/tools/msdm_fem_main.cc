// msdm-fem: the deal.II elastoplastic contact reference, driven by the same case files as msdm.
//   msdm-fem CASE --out DIR [--loading grain|punch|patch] [--degree 1|2] [--refine R]
//                 [--constants material|lattice]
// Options given on the command line override the case file's [fem] section.
// Exit codes: 0 success, 1 the solve failed, 2 bad input (nothing written).

#include "msdm/input_error.hpp"
#include "msdm_fem/case_setup.hpp"
#include "msdm_reports/atomic_file.hpp"

#include <CLI/CLI.hpp>
#include <deal.II/base/mpi.h>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  CLI::App app{"msdm-fem: deal.II elastoplastic contact reference for msdm case files"};
  std::string case_file, loading, constants, solver;
  std::filesystem::path out;
  int degree = 0, refine = 0;
  app.add_option("case", case_file, "case file (TOML), e.g. cases/pressed_sand.toml")->required();
  app.add_option("--out", out, "run folder to write (created if missing)")->required();
  app.add_option("--loading", loading, "override fem.loading")
      ->check(CLI::IsMember({"grain", "punch", "patch"}));
  app.add_option("--degree", degree, "override fem.degree (1: Q1, 2: Q2)")->check(CLI::Range(1, 2));
  app.add_option("--refine", refine, "override fem.refine (elements per lattice spacing)")
      ->check(CLI::Range(1, 32));
  app.add_option("--constants", constants, "override fem.constants")
      ->check(CLI::IsMember({"material", "lattice"}));
  app.add_option("--linear-solver", solver, "override fem.linear_solver")
      ->check(CLI::IsMember({"auto", "direct", "amg"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  try {
    msdm::CaseFile cf = msdm::read_case(case_file);
    msdm::PressedSandCase& c = cf.pressed_sand;
    if (!loading.empty())
      c.fem.loading = loading;
    if (degree)
      c.fem.degree = degree;
    if (refine)
      c.fem.refine = refine;
    if (!constants.empty())
      c.fem.constants = constants;
    if (!solver.empty())
      c.fem.linear_solver = solver;
    const msdm::fem::ProblemSetup setup = msdm::fem::setup_from_case(c);

    msdm::fem::ContactProblem problem(setup);
    const msdm::fem::SolveReport rep = problem.run();
    const auto sites = msdm::fem::block_site_positions(c);
    const std::vector<double> tr = problem.volumetric_strain_at(sites);
    const auto disp = problem.displacement_at(sites);

    std::filesystem::create_directories(out);
    problem.write_vtu((out / "fem.vtu").string());
    msdm::reports::write_atomically(out / "sites.csv", [&](const std::filesystem::path& tmp) {
      std::ofstream f(tmp);
      f << "i,j,X_m,Y_m,ux_m,uy_m,tr_eps\n";
      for (std::size_t k = 0; k < sites.size(); ++k)
        f << fmt::format("{},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", k % c.nx, k / c.nx,
                         sites[k][0], sites[k][1], disp[k][0], disp[k][1], tr[k]);
    });
    msdm::reports::write_atomically(out / "contact.csv", [&](const std::filesystem::path& tmp) {
      std::ofstream f(tmp);
      f << "x_m,force_N,gap_m,active\n";
      for (const auto& n : problem.contact_nodes())
        f << fmt::format("{:.17g},{:.17g},{:.17g},{}\n", n.x_m, n.force_N, n.gap_m,
                         n.active ? 1 : 0);
    });
    nlohmann::json summary = {
        {"tool", "msdm-fem"},
        {"version", MSDM_VERSION},
        {"case_file", c.file},
        {"inputs", nlohmann::json::parse(c.toml_json)},
        {"fem",
         {{"loading", c.fem.loading},
          {"degree", c.fem.degree},
          {"refine", c.fem.refine},
          {"constants", c.fem.constants},
          {"plane", setup.plane == msdm::fem::Plane::stress ? "stress" : "strain"}}},
        {"solver",
         {{"converged", rep.converged},
          {"newton_iterations", rep.newton_iterations},
          {"active_set_iterations", rep.active_set_iterations},
          {"linear_solves", rep.linear_solves},
          {"linear_iterations", rep.linear_iterations},
          {"linear_solver", rep.linear_solver},
          {"relative_residual", rep.relative_residual},
          {"dofs", rep.n_dofs},
          {"cells", rep.n_cells}}},
        {"results",
         {{"contact_force_N", rep.contact_force_N},
          {"reaction_N", rep.reaction_N},
          {"active_contacts", rep.active_contacts},
          {"candidate_contacts", rep.candidate_contacts},
          {"max_equivalent_plastic_strain", rep.max_plastic_strain}}},
        {"timings_s", {{"total", rep.seconds}}},
        {"files", {"fem.vtu", "sites.csv", "contact.csv"}}};
    msdm::reports::write_text_atomically(out / "summary.json", summary.dump(2) + "\n");
    fmt::print("msdm-fem: {} loading, Q{}, refine {}, {} constants: {} dofs, {} Newton / {} "
               "active-set iterations, {}{}, {:.2f} s, {}\n",
               c.fem.loading, c.fem.degree, c.fem.refine, c.fem.constants, rep.n_dofs,
               rep.newton_iterations, rep.active_set_iterations, rep.linear_solver,
               rep.linear_iterations ? fmt::format(" ({} CG iterations)", rep.linear_iterations)
                                     : std::string(),
               rep.seconds, rep.converged ? "converged" : "NOT converged");
    fmt::print("  contact force {:.6g} N of {:.6g} N ({} of {} contact nodes active), reaction "
               "{:.6g} N\n  wrote {}/{{summary.json, sites.csv, contact.csv, fem.vtu}}\n",
               rep.contact_force_N, c.force_N, rep.active_contacts, rep.candidate_contacts,
               rep.reaction_N, out.string());
    return rep.converged ? 0 : 1;
  } catch (const msdm::InputError& e) {
    fmt::print(stderr, "msdm-fem: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "msdm-fem: failed: {}\n", e.what());
    return 1;
  }
}
