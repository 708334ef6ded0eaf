// msdm: the Micro-Scale Dynamic Model engine's command-line tool.
//   msdm run CASE --out DIR     solve a case and write its run folder
//   msdm check CASE             validate a case file and print what it resolves to
//   msdm calibrate MATERIAL     effective elastic constants of the lattice, measured vs analytic
//   msdm schema FILE            the columns (or keys) of an output file, as a Markdown table
// Exit codes: 0 success, 1 the run failed (e.g. no convergence), 2 bad input.

#include "msdm/data_dir.hpp"
#include "msdm/parallel.hpp"
#include "msdm/tool_exit.hpp"
#include "msdm/version.hpp"
#include "msdm_commands.hpp"
#include "msdm_runner/output_schema.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <thread>

using namespace msdm;

int main(int argc, char** argv) {
  runner::MpiSession mpi;
  CLI::App app{"msdm: Micro-Scale Dynamic Model for abrasive wear (Elalem & Li), with "
               "verification and validation tools"};
  app.require_subcommand(1);
  app.fallthrough(); // global options (--threads) may follow the subcommand
  app.set_version_flag("--version", std::string("msdm ") + MSDM_VERSION);
  int threads = 0;
  app.add_option("--threads", threads,
                 "OpenMP threads (default: all cores); results do not "
                 "depend on it")
      ->check(CLI::Range(1, 1024));

  std::string case_file;
  std::filesystem::path out;
  bool quiet = false, resume = false;
  int jobs = int(std::max(1u, std::thread::hardware_concurrency()));
  auto* run = app.add_subcommand(
      "run", "solve a case file and write a run folder (a g65 case with [sweep] runs the sweep; "
             "under mpirun its runs are split over the ranks)");
  run->add_option("case", case_file,
                  "case file (TOML), e.g. cases/pressed_sand.toml or cases/g65/ch3_loads.toml")
      ->required();
  run->add_option("--out", out, "run folder to write (created if missing)")->required();
  run->add_flag("--quiet", quiet, "no progress output");
  bool overwrite = false;
  run->add_flag("--overwrite", overwrite,
                "clear a non-empty --out folder first (without it, or --resume, it is refused)");
  run->add_flag("--resume", resume,
                "g65: continue from the last checkpoint and skip sweep runs already finished");
  run->add_option("--jobs", jobs, "g65 sweeps: runs at once on this machine (default: cores)")
      ->check(CLI::Range(1, 1024));

  auto* check = app.add_subcommand("check", "validate a case file without running it");
  check->add_option("case", case_file, "case file (TOML)")->required();
  bool dump = false;
  check->add_flag("--dump", dump,
                  "print the resolved case as TOML, every default filled in (msdm run accepts "
                  "it unchanged)");
  std::string max_memory;
  for (CLI::App* sc : {run, check})
    sc->add_option("--max-memory", max_memory,
                   "refuse a case whose estimated memory exceeds this (e.g. 8G; default: the "
                   "memory this machine has available)");

  std::string material, stencil = "moore", plane = "stress", materials = "cases/materials.toml";
  auto* cal = app.add_subcommand("calibrate", "effective elastic constants of the lattice, "
                                              "measured by homogeneous strain tests");
  cal->add_option("material", material, "material name in the materials table")->required();
  cal->add_option("--stencil", stencil, "lattice stencil")
      ->check(CLI::IsMember({"moore", "von_neumann"}));
  cal->add_option("--plane", plane, "2D assumption used to calibrate the bonds")
      ->check(CLI::IsMember({"stress", "strain"}));
  cal->add_option("--materials", materials, "materials table");

  std::string schema_file;
  auto* schema = app.add_subcommand(
      "schema", "print an output file's columns or keys (name, unit, meaning) as a Markdown table");
  schema
      ->add_option("file", schema_file,
                   "the output file (summary.json: a rubber-wheel run's; "
                   "pressed_sand/summary.json: a pressed-sand run's; "
                   "thesis_code/summary.json: a thesis-code replica run's)")
      ->required()
      ->check(CLI::IsMember(runner::schema_files()));
  std::filesystem::path schema_check;
  schema->add_option("--check", schema_check,
                     "a summary.json, lattice.vtu (or final.vtu) or frame.vtu: hold this written "
                     "file against the declaration instead (exit 1 and one line per key or array "
                     "that differs)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (threads > 0)
    set_threads(threads);
  // cases/... and the materials table from any folder (msdm/data_dir.hpp).
  case_file = shipped_file(case_file);
  materials = shipped_file(materials);

  return run_tool("msdm", [&]() -> int {
    if (*cal)
      return runner::calibrate_command(material, stencil, plane, materials);
    if (*schema) {
      if (!schema_check.empty())
        return runner::check_written_file(schema_file, schema_check);
      fmt::print("{}", runner::schema_markdown(schema_file));
      return 0;
    }
    runner::CaseCommand c{case_file, bool(*run), bool(*check), dump,       out,      quiet,
                          resume,    overwrite,  jobs,         max_memory, mpi.rank, mpi.size};
    return runner::case_command(c);
  });
}
