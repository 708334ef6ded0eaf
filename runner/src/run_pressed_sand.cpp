#include "msdm_runner/run_pressed_sand.hpp"

#include "msdm/calibration.hpp"
#include "msdm/parallel.hpp"
#include "msdm/pressed_sand.hpp"
#include "msdm/version.hpp"
#include "msdm_reports/atomic_file.hpp"
#include "msdm_reports/lattice_vtu.hpp"
#include "msdm_reports/output_folder.hpp"
#include "msdm_reports/summary_header.hpp"
#include "sites_table.hpp"
#include "summary_json.hpp"
#include "terminal_progress.hpp"

#include <chrono>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace msdm::runner {

int run_pressed_sand(const PressedSandCase& c, const RunOptions& opt) {
  const auto t_start = Clock::now();
  // Everything that can reject the input happens before the run folder is touched.
  PressedSandProblem prob = build_pressed_sand(c);
  const double t_build = seconds_since(t_start);
  const reports::OutputFolder claim(opt.out); // a bad --out is refused before the solve
  if (opt.overwrite)
    claim.clear_contents();

  TerminalProgress progress(opt.quiet);
  const auto t_solve0 = Clock::now();
  PressedSandResult res = solve_pressed_sand(prob, c, [&](std::size_t it, double r) {
    progress.update(fmt::format("relaxing: iteration {:>8}  residual/load {:.3e} (target {:.1e})",
                                it, r, c.solver.tolerance));
  });
  progress.done();
  const double t_solve = seconds_since(t_solve0);

  const auto t_out0 = Clock::now();
  std::filesystem::create_directories(opt.out);
  const Lattice& lat = prob.lattice;
  write_sites_csv(opt.out / "sites.csv", lat, res.site_strain);
  reports::write_lattice_vtu(opt.out / "lattice.vtu", lat, res.site_strain, res.cell_strain);
  const double t_out = seconds_since(t_out0);

  const RelaxationResult& rr = res.relaxation;
  json bond_classes = json::array();
  for (const BondParams& p : lat.bond_classes)
    bond_classes.push_back(bond_class_json(p));
  LatticeSpec block_spec = c.lattice;
  json summary = {
      {"problem", "pressed_sand"},
      {"case_file", c.file},
      {"materials_file", c.materials_file},
      {"inputs", json::parse(c.toml_json)},
      {"threads", max_threads()},
      {"lattice",
       {{"stencil", std::string(to_string(c.lattice.stencil))},
        {"plane", std::string(to_string(c.lattice.plane))},
        {"surface", std::string(to_string(c.lattice.surface))},
        {"spacing_m", c.lattice.l0_m},
        {"thickness_m", c.lattice.t_m},
        {"refine", c.refine},
        {"block_sites", {c.nx, c.ny}},
        {"grain_sites", c.grain_n},
        {"sites", lat.size()},
        {"bytes_per_site", bytes_per_site(lat)},
        {"bond_classes", bond_classes}}},
      {"materials",
       {{"block", material_summary_json(c.block_material)},
        {"grain", material_summary_json(c.grain_material)}}},
      {"effective_constants_block",
       {{"analytic", constants_json(analytic_constants(block_spec, c.block_material))},
        {"measured", constants_json(measure_constants(block_spec, c.block_material))}}},
      {"load", {{"force_N", c.force_N}, {"grain_guided", c.grain_guided}}},
      {"solver",
       {{"method", "dynamic relaxation, adaptive viscous damping"},
        {"tolerance", c.solver.tolerance},
        {"dt_s", rr.dt_s},
        {"dt_critical_s", prob.limit.dt_critical_s},
        {"iterations", rr.iterations},
        {"residual_N", rr.residual_N},
        {"relative_residual", rr.relative_residual},
        {"converged", rr.converged},
        {"failure", rr.failure},
        {"contacts", rr.contacts},
        {"broken_bonds", rr.broken_bonds}}},
      {"results",
       {{"reaction_N", res.reaction_N},
        {"min_tr_eps", res.min_tr_eps},
        {"min_tr_eps_at_m", {lat.X[res.min_tr_eps_site], lat.Y[res.min_tr_eps_site]}},
        {"max_tr_eps", res.max_tr_eps},
        {"yielded_bonds", res.yielded_bonds}}},
      {"timings_s", {{"build", t_build}, {"solve", t_solve}, {"output", t_out}}},
      {"files", {"sites.csv", "lattice.vtu"}},
  };
  summary.update(reports::summary_header("msdm run"));
  reports::write_text_atomically(opt.out / "summary.json", summary.dump(2) + "\n");

  fmt::print("pressed sand: {} x {} block ({}), {} x {} grain ({}), F = {:g} N, {} stencil\n", c.nx,
             c.ny, c.block_material.name, c.grain_n, c.grain_n, c.grain_material.name, c.force_N,
             to_string(c.lattice.stencil));
  fmt::print("  relaxation: {} iterations, residual/load {:.2e} ({}), {:.2f} s\n", rr.iterations,
             rr.relative_residual, rr.converged ? "converged" : "NOT converged", t_solve);
  fmt::print("  reaction {:.6g} N of {:.6g} N; tr(eps) in block from {:.4e} to {:.4e}; {} bonds "
             "yielded, {} broke\n",
             res.reaction_N, c.force_N, res.min_tr_eps, res.max_tr_eps, res.yielded_bonds,
             rr.broken_bonds);
  fmt::print("  wrote {}/{{summary.json, sites.csv, lattice.vtu}}\n", opt.out.string());
  if (!rr.converged) {
    if (!rr.failure.empty())
      fmt::print(stderr, "msdm: the relaxation failed: {}\n", rr.failure);
    else
      fmt::print(stderr, "msdm: the relaxation did not reach the tolerance {:g} in {} iterations\n",
                 c.solver.tolerance, c.solver.max_iterations);
    return 1;
  }
  return 0;
}

} // namespace msdm::runner
