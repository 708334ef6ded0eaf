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
#include "fem_runs.hpp"
#include "msdm/data_dir.hpp"
#include "msdm/input_error.hpp"
#include "msdm/tool_exit.hpp"
#include "msdm/version.hpp"
#include "msdm_fem/fem_vtu_arrays.hpp"
#include "msdm_reports/vtu_check.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <deal.II/base/mpi.h>
#include <filesystem>
#include <fmt/format.h>
#include <sstream>

namespace {

namespace fs = std::filesystem;

// The case file's names of a [fem] choice, for the command line's check.
template <class Choice> std::vector<std::string> names_of() {
  const std::vector<const char*>& n = msdm::fem_choice_names<Choice>();
  return {n.begin(), n.end()};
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
  msdm::fem::Overrides o;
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
                   "contact.csv, snapshots.csv, fem.vtu")
      ->required()
      ->check(CLI::IsMember(msdm::fem::schema_files()));
  schema->add_option("--check", schema_check,
                     "a summary.json or fem.vtu: hold this written file against the declaration "
                     "instead (exit 1 and one line per key or array that differs)");
  app.add_option("--loading", o.loading, "override fem.loading")
      ->check(CLI::IsMember(names_of<msdm::FemLoading>()));
  app.add_option("--degree", o.degree, "override fem.degree (1: Q1, 2: Q2)")
      ->check(CLI::Range(1, 2));
  app.add_option("--refine", o.refine, "override fem.refine (elements per lattice spacing)")
      ->check(CLI::Range(1, 32));
  app.add_option("--constants", o.constants, "override fem.constants")
      ->check(CLI::IsMember(names_of<msdm::FemConstants>()));
  app.add_option("--linear-solver", o.solver, "override fem.linear_solver")
      ->check(CLI::IsMember(names_of<msdm::FemSolver>()));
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
          if (schema_file == "fem.vtu")
            return msdm::reports::report_vtk_check(
                schema_check,
                msdm::reports::check_vtu_arrays(schema_check, msdm::fem::fem_vtu_arrays()),
                msdm::fem::fem_vtu_arrays().size());
          if (!keys)
            throw msdm::InputError({"(command line)", 0}, "--check", schema_check.string(),
                                   "only for a summary.json or fem.vtu");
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
        if (msdm::read_problem_kind(case_file) == "g65")
          return msdm::fem::run_snapshots(case_file, parse_positions(positions_text), o, out, comm);
        return msdm::fem::run_pressed_sand(case_file, o, out, comm);
      },
      writer);
}
