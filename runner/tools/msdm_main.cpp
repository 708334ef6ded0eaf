// msdm: the Micro-Scale Dynamic Model engine's command-line tool.
//   msdm run CASE --out DIR     solve a case and write its run folder
//   msdm check CASE             validate a case file and print what it resolves to
//   msdm calibrate MATERIAL     effective elastic constants of the lattice, measured vs analytic
//   msdm schema FILE            the columns of an output file, as a Markdown table
// Exit codes: 0 success, 1 the run failed (e.g. no convergence), 2 bad input.

#include "msdm/abrasion.hpp"
#include "msdm/calibration.hpp"
#include "msdm/case_spec.hpp"
#include "msdm/data_dir.hpp"
#include "msdm/input_error.hpp"
#include "msdm/memory_budget.hpp"
#include "msdm/parallel.hpp"
#include "msdm/pressed_sand.hpp"
#include "msdm/tool_exit.hpp"
#include "msdm/version.hpp"
#include "msdm_reports/output_folder.hpp"
#include "msdm_runner/output_schema.hpp"
#include "msdm_runner/run_g65.hpp"
#include "msdm_runner/run_pressed_sand.hpp"

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <mpi.h>
#include <thread>

namespace {

using namespace msdm;

int calibrate(const std::string& material, const std::string& stencil, const std::string& plane,
              const std::string& materials_file) {
  if (!std::filesystem::exists(materials_file))
    throw InputError({}, "--materials", "\"" + materials_file + "\"",
                     "materials table not found, from here or in the data folder '" + data_dir() +
                         "' (pass --materials PATH)");
  const MaterialTable table = read_materials(materials_file);
  auto it = table.by_name.find(material);
  if (it == table.by_name.end()) {
    std::string known;
    for (const auto& [n, m] : table.by_name)
      known += (known.empty() ? "" : ", ") + n;
    throw InputError({}, "MATERIAL", "\"" + material + "\"",
                     "not in " + materials_file + "; known: " + known);
  }
  LatticeSpec spec;
  spec.stencil = stencil == "moore" ? Stencil::moore : Stencil::von_neumann;
  spec.plane = plane == "stress" ? PlaneMode::stress : PlaneMode::strain;
  spec.l0_m = 1e-5;
  spec.t_m = 1e-5;
  const ElasticConstants a = analytic_constants(spec, it->second);
  const ElasticConstants m = measure_constants(spec, it->second);
  fmt::print("{}: {} stencil, plane {}, E = {:.6g} GPa in the table\n", material, stencil, plane,
             it->second.E_Pa / 1e9);
  // Differences relative to C11 for stiffnesses and absolute for ratios, so a zero analytic
  // value (C12 = C44 = 0 on the von Neumann lattice) still gives a meaningful column.
  fmt::print("{:>16} {:>14} {:>14} {:>12}\n", "", "measured", "analytic", "difference");
  auto row = [](const char* name, double mv, double av, double unit, double scale) {
    fmt::print("{:>16} {:>14.8g} {:>14.8g} {:>12.2e}\n", name, mv / unit, av / unit,
               (mv - av) / scale);
  };
  row("C11 [GPa]", m.C11_Pa, a.C11_Pa, 1e9, a.C11_Pa);
  row("C12 [GPa]", m.C12_Pa, a.C12_Pa, 1e9, a.C11_Pa);
  row("C44 [GPa]", m.C44_Pa, a.C44_Pa, 1e9, a.C11_Pa);
  row("E [GPa]", m.E_Pa, a.E_Pa, 1e9, a.E_Pa);
  row("nu", m.nu, a.nu, 1.0, 1.0);
  row("2C44/(C11-C12)", m.isotropy_ratio(), a.isotropy_ratio(), 1.0, 1.0);
  fmt::print("(difference: relative to C11 for C's, to E for E, absolute for ratios)\n");
  return 0;
}

// MPI only when launched by mpirun/srun (a plain start must not need an MPI runtime).
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v))
      return true;
  return false;
}

struct MpiSession {
  bool on = false;
  int rank = 0, size = 1;
  MpiSession() {
    if (!launched_by_mpi())
      return;
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    on = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }
  ~MpiSession() {
    if (on)
      MPI_Finalize();
  }
};

} // namespace

int main(int argc, char** argv) {
  MpiSession mpi;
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
      "schema", "print an output file's columns (name, unit, meaning) as a Markdown table");
  schema->add_option("file", schema_file, "the output file")
      ->required()
      ->check(CLI::IsMember(runner::schema_files()));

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
      return calibrate(material, stencil, plane, materials);
    if (*schema) {
      fmt::print("{}", runner::schema_markdown(schema_file));
      return 0;
    }
    const std::size_t memory_limit = max_memory.empty() ? 0 : parse_memory_size(max_memory);
    // A folder of an earlier run is not written over silently: old frames or files would sit
    // beside the new results. Every rank looks before any writes (barrier).
    if (*run && !resume && !overwrite && reports::has_results(out))
      throw InputError({}, "--out", "\"" + out.string() + "\"",
                       "is not empty (an earlier run's folder?): give --overwrite to clear it "
                       "first, --resume to continue it, or another folder");
    if (*run && resume && overwrite)
      throw InputError({}, "--overwrite", "(given)", "not with --resume");
    if (mpi.size > 1)
      MPI_Barrier(MPI_COMM_WORLD);
    if (read_problem_kind(case_file) == "g65") {
      const G65File gf = read_g65_case(case_file);
      // Before anything is allocated: the largest run, as many at once as will run here.
      MemoryEstimate largest;
      for (const SweepRun& r : gf.runs)
        if (const MemoryEstimate e = estimate_memory(r.c); e.bytes > largest.bytes)
          largest = e;
      const std::size_t here = (gf.runs.size() + std::size_t(mpi.size) - 1) / std::size_t(mpi.size);
      check_memory(largest, *check || !gf.has_sweep ? 1 : int(std::min<std::size_t>(jobs, here)),
                   memory_limit, case_file);
      if (*check && dump) {
        fmt::print("{}", resolved_g65_case_toml(case_file));
        return 0;
      }
      if (*check) {
        const AbrasionSim sim(gf.runs.front().c);
        fmt::print("{}: valid g65 case ({} preset), {} run(s), {} sites, dt {:.4g} (limit {:.4g}), "
                   "~{} steps per pass\n",
                   case_file, to_string(gf.base.preset), gf.runs.size(), sim.lattice().size(),
                   sim.dt_s(), sim.stable_step().dt_critical_s, sim.steps_per_pass_estimate());
        return 0;
      }
      runner::G65RunOptions opt{out, quiet, resume, overwrite, jobs, mpi.rank, mpi.size};
      return runner::run_g65(gf, opt);
    }
    const CaseFile cf = read_case(case_file);
    check_memory(estimate_memory(cf.pressed_sand), 1, memory_limit, case_file);
    if (*check && dump) {
      fmt::print("{}", resolved_case_toml(case_file));
      return 0;
    }
    if (*check) {
      const PressedSandProblem prob = build_pressed_sand(cf.pressed_sand);
      fmt::print("{}: valid {} case, {} sites, stable dt {:.4g} s\n", case_file, cf.problem,
                 prob.lattice.size(), prob.limit.dt_critical_s);
      return 0;
    }
    runner::RunOptions opt{out, quiet, overwrite};
    return runner::run_pressed_sand(cf.pressed_sand, opt);
  });
}
