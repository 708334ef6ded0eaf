#include "msdm_commands.hpp"

#include "msdm/abrasion.hpp"
#include "msdm/calibration.hpp"
#include "msdm/case_spec.hpp"
#include "msdm/data_dir.hpp"
#include "msdm/input_error.hpp"
#include "msdm/memory_budget.hpp"
#include "msdm/pressed_sand.hpp"
#include "msdm_reports/output_folder.hpp"
#include "msdm_runner/run_g65.hpp"
#include "msdm_runner/run_pressed_sand.hpp"

#include <cstdlib>
#include <fmt/format.h>
#include <mpi.h>

namespace msdm::runner {

int calibrate_command(const std::string& material, const std::string& stencil,
                      const std::string& plane, const std::string& materials_file) {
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

int case_command(const CaseCommand& c) {
  const std::size_t memory_limit = c.max_memory.empty() ? 0 : parse_memory_size(c.max_memory);
  // A folder of an earlier run is not written over silently: old frames or files would sit
  // beside the new results. Every rank looks before any writes (barrier).
  if (c.run && !c.resume && !c.overwrite && reports::has_results(c.out))
    throw InputError({}, "--out", "\"" + c.out.string() + "\"",
                     "is not empty (an earlier run's folder?): give --overwrite to clear it "
                     "first, --resume to continue it, or another folder");
  if (c.run && c.resume && c.overwrite)
    throw InputError({}, "--overwrite", "(given)", "not with --resume");
  if (c.ranks > 1)
    MPI_Barrier(MPI_COMM_WORLD);
  if (read_problem_kind(c.case_file) == "g65") {
    const G65File gf = read_g65_case(c.case_file);
    // Before anything is allocated: the largest run, as many at once as will run here.
    MemoryEstimate largest;
    for (const SweepRun& r : gf.runs)
      if (const MemoryEstimate e = estimate_memory(r.c); e.bytes > largest.bytes)
        largest = e;
    const std::size_t here = (gf.runs.size() + std::size_t(c.ranks) - 1) / std::size_t(c.ranks);
    check_memory(largest, c.check || !gf.has_sweep ? 1 : int(std::min<std::size_t>(c.jobs, here)),
                 memory_limit, c.case_file);
    if (c.check && c.dump) {
      fmt::print("{}", resolved_g65_case_toml(c.case_file));
      return 0;
    }
    if (c.check) {
      const AbrasionSim sim(gf.runs.front().c);
      fmt::print("{}: valid g65 case ({} preset), {} run(s), {} sites, dt {:.4g} (limit {:.4g}), "
                 "~{} steps per pass\n",
                 c.case_file, to_string(gf.base.preset), gf.runs.size(), sim.lattice().size(),
                 sim.dt_s(), sim.stable_step().dt_critical_s, sim.steps_per_pass_estimate());
      return 0;
    }
    runner::G65RunOptions opt{c.out, c.quiet, c.resume, c.overwrite, c.jobs, c.rank, c.ranks};
    return runner::run_g65(gf, opt);
  }
  const CaseFile cf = read_case(c.case_file);
  check_memory(estimate_memory(cf.pressed_sand), 1, memory_limit, c.case_file);
  if (c.check && c.dump) {
    fmt::print("{}", resolved_case_toml(c.case_file));
    return 0;
  }
  if (c.check) {
    const PressedSandProblem prob = build_pressed_sand(cf.pressed_sand);
    fmt::print("{}: valid {} case, {} sites, stable dt {:.4g} s\n", c.case_file, cf.problem,
               prob.lattice.size(), prob.limit.dt_critical_s);
    return 0;
  }
  runner::RunOptions opt{c.out, c.quiet, c.overwrite};
  return runner::run_pressed_sand(cf.pressed_sand, opt);
}

namespace {
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v))
      return true;
  return false;
}
} // namespace

MpiSession::MpiSession() {
  if (!launched_by_mpi())
    return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  on = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
}

MpiSession::~MpiSession() {
  if (on)
    MPI_Finalize();
}

} // namespace msdm::runner
