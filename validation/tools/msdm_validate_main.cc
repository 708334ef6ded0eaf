// msdm-validate: MSDM against the FEM reference and the thesis's findings, with gates CI can
// trust. Commands (each --help says more): suite and compare (strain fields against the FEM),
// wear (the wear findings, with uncertainty), ladder (thesis program -> physical model),
// figures (the thesis's figures), summary (a wear report's verdict table) and schema (a report
// file's declaration).
// Exit codes: 0 all gates pass (goals may be unmet), 1 a regression gate failed or a metric
// named by a gate is missing, 2 bad input (nothing written).

#include "figures_report.hpp"
#include "msdm/data_dir.hpp"
#include "msdm/input_error.hpp"
#include "msdm/tool_exit.hpp"
#include "msdm/version.hpp"
#include "msdm_validation/ladder.hpp"
#include "report_schemas.hpp"
#include "strain_report.hpp"
#include "wear_report.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <deal.II/base/mpi.h>
#include <filesystem>
#include <fmt/format.h>
#include <thread>
#include <unistd.h>

namespace {

using namespace msdm;
using namespace msdm::validation;
namespace fs = std::filesystem;

bool g_quiet = false;
const auto g_start = std::chrono::steady_clock::now();
void progress(const std::string& what) {
  if (!g_quiet)
    fmt::print(stderr, "[msdm-validate {:6.1f} s] {}\n",
               std::chrono::duration<double>(std::chrono::steady_clock::now() - g_start).count(),
               what);
}

} // namespace

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  CLI::App app{"msdm-validate: MSDM strain fields against the deal.II reference, with gates"};
  app.set_version_flag("--version", std::string("msdm-validate ") + MSDM_VERSION);
  app.require_subcommand(1);
  fs::path out;
  std::string suite_file = "validation/suite.toml", gates_file = "validation/gates.toml", case_file,
              constants = "both";
  bool no_figures = false;
  auto* suite = app.add_subcommand("suite", "run the validation suite and apply the gates");
  suite->add_option("--suite", suite_file, "suite definition (TOML)");
  auto* compare = app.add_subcommand("compare", "compare MSDM and FEM on one case file");
  compare->add_option("case", case_file, "case file (TOML)")->required();
  compare
      ->add_option("--constants", constants,
                   "FEM constants: lattice (verification), "
                   "material (validation) or both")
      ->check(CLI::IsMember({"lattice", "material", "both"}));
  std::string wear_file = "validation/wear_suite.toml", wear_gates = "validation/wear_gates.toml";
  int jobs = int(std::max(1u, std::thread::hardware_concurrency()));
  bool resume = false;
  auto* wear = app.add_subcommand(
      "wear", "run the rubber-wheel sweeps and check the thesis's wear findings (rankings, "
              "trends, robustness, Archard)");
  wear->add_option("--suite", wear_file, "wear suite definition (TOML)");
  wear->add_option("--gates", wear_gates, "gates file (TOML); empty for none");
  std::string ladder_file = "validation/ladder.toml";
  auto* ladder = app.add_subcommand(
      "ladder", "step from the thesis's program (the thesis-code replica) to the physical model, "
                "one change per rung, checking the chapter-3 claims at every rung");
  ladder->add_option("--ladder", ladder_file, "ladder definition (TOML)");
  std::string figures_file = "validation/figures.toml";
  fs::path gallery;
  std::vector<std::string> figure_ids;
  auto* figures = app.add_subcommand(
      "figures", "reproduce the thesis's figures: PNG + CSV each, figures.md with the verdicts");
  figures->add_option("ids", figure_ids, "figure ids to make (default: all), e.g. 3-5 5-2");
  figures->add_option("--suite", figures_file, "figure definitions (TOML)");
  figures->add_option("--gallery", gallery,
                      "also write gallery.md and gallery/*.png into this folder (e.g. docs)");
  fs::path report_folder;
  auto* summary = app.add_subcommand(
      "summary", "print the verdict table of a written wear report as Markdown (the README's "
                 "results table is this)");
  summary->add_option("report", report_folder, "wear report folder (msdm-validate wear --out)")
      ->required();
  std::string schema_file;
  auto* schema = app.add_subcommand(
      "schema", "print a report file's columns (name, unit, meaning) as a Markdown table");
  fs::path schema_check;
  schema
      ->add_option("file", schema_file,
                   "the report file: msdm-validate wear's claims.csv or wear/summary.json, "
                   "msdm-validate ladder's ladder.csv or ladder.json, msdm-validate suite's and "
                   "compare's strain/summary.json or report.vtm, msdm-validate figures' "
                   "figure_KIND.csv or figures.json")
      ->required()
      ->check(CLI::IsMember(report_schema_files()));
  schema->add_option("--check", schema_check,
                     "a JSON file or report.vtm: hold this written file against the declaration "
                     "instead (exit 1 and one line per key or array that differs)");
  // The commands that run sweeps: a report folder, workers, resume.
  for (auto* sc : {wear, ladder, figures}) {
    sc->add_option("--out", out, "report folder (created if missing)")->required();
    sc->add_option("--jobs", jobs, "runs at once (default: cores)")->check(CLI::Range(1, 1024));
    sc->add_flag("--resume", resume, "reuse finished runs in the report folder");
    sc->add_flag("--quiet", g_quiet, "no progress messages");
  }
  for (auto* sc : {suite, compare}) {
    sc->add_option("--out", out, "report folder (created if missing)")->required();
    sc->add_option("--gates", gates_file,
                   sc == suite ? "gates file (TOML); empty for none"
                               : "gates file (TOML) to apply (default: none for one case)");
    sc->add_flag("--no-figures", no_figures, "do not render PNG figures");
    sc->add_flag("--quiet", g_quiet, "no progress messages");
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  // One case is not the suite: `compare` applies gates only when a gates file is named (the
  // suite's gates refer to metrics of comparisons that one case does not compute).
  if (*compare && compare->count("--gates") == 0)
    gates_file.clear();
  // The shipped inputs are found from any folder (msdm/data_dir.hpp).
  for (std::string* f :
       {&suite_file, &gates_file, &case_file, &wear_file, &wear_gates, &ladder_file, &figures_file})
    *f = shipped_file(*f);
  return run_tool("msdm-validate", [&]() -> int {
    if (*schema)
      return run_report_schema(schema_file, schema_check);
    if (*summary) {
      fmt::print("{}", wear_verdict_table(report_folder));
      return 0;
    }
    if (*figures)
      return run_figures(read_figure_suite(figures_file),
                         {out, gallery, figure_ids, jobs, resume, g_quiet});
    if (*ladder)
      return run_ladder_command(ladder_file, {out.string(), jobs, resume, g_quiet});
    if (*wear)
      return run_wear_command(wear_file, wear_gates, {out.string(), jobs, resume, g_quiet});
    return *suite
               ? run_strain_suite(suite_file, gates_file, out, !no_figures, progress)
               : run_strain_compare(case_file, constants, gates_file, out, !no_figures, progress);
  });
}
