#include "msdm/pressed_sand.hpp"

#include "msdm/forces.hpp"

#include <cmath>

namespace msdm {

PressedSandProblem build_pressed_sand(const PressedSandCase& c) {
  BodyLayout block;
  block.body.name = "block";
  block.body.nx = c.nx;
  block.body.ny = c.ny;
  block.body.i0 = -0.5 * (c.nx - 1);
  block.phase.assign(std::size_t(c.nx) * c.ny, 0);

  BodyLayout grain;
  grain.body.name = "grain";
  grain.body.nx = grain.body.ny = c.grain_n;
  grain.body.i0 = -0.5 * (c.grain_n - 1);
  grain.body.j0 = c.ny; // bottom row one spacing above the block's top row: just touching
  grain.phase.assign(std::size_t(c.grain_n) * c.grain_n, 1);

  PressedSandProblem prob;
  prob.lattice = build_lattice(c.lattice, {c.block_material, c.grain_material}, {block, grain});
  Lattice& lat = prob.lattice;
  const Body& b = lat.bodies[PressedSandProblem::kBlock];
  for (int j = 0; j < b.ny; ++j)
    for (int i = 0; i < b.nx; ++i)
      if (i == 0 || i == b.nx - 1 || j == 0)
        lat.fix[b.site(i, j)] = kFixXY;
  const Body& g = lat.bodies[PressedSandProblem::kGrain];
  for (int i = 0; i < g.nx; ++i) {
    const std::size_t s = g.site(i, g.ny - 1);
    prob.loads.push_back({s, 0.0, -c.force_N / g.nx});
    if (c.grain_guided)
      lat.fix[s] = kFixX;
  }
  prob.limit = estimate_stable_step(lat, true);
  check_stable_step(prob.limit, lat, {c.materials_file, 0});
  if (c.solver.dt_s > 0.0)
    check_time_step(c.solver.dt_s, prob.limit, c.dt_location, "solver.dt_s");
  return prob;
}

PressedSandResult solve_pressed_sand(PressedSandProblem& prob, const PressedSandCase& c,
                                     const RelaxationProgress& progress) {
  Lattice& lat = prob.lattice;
  ForceField ff(lat);
  PressedSandResult out;
  out.relaxation = relax(lat, ff, prob.loads, c.solver, progress);
  out.site_strain = site_volumetric_strain(lat);
  out.cell_strain = cell_volumetric_strain(lat);

  for (std::size_t k = 0; k < lat.alpha_m.size(); ++k)
    out.yielded_bonds += lat.alpha_m[k] > 0.0 ? 1 : 0;
  const Body& b = lat.bodies[PressedSandProblem::kBlock];
  out.min_tr_eps = INFINITY;
  out.max_tr_eps = -INFINITY;
  for (std::size_t s = b.first_site; s < b.first_site + b.size(); ++s) {
    if (lat.fix[s] & kFixY)
      out.reaction_N -= lat.fy[s]; // the supports push back on the block
    const double e = out.site_strain.tr_eps[s];
    if (std::isnan(e))
      continue;
    if (e < out.min_tr_eps) {
      out.min_tr_eps = e;
      out.min_tr_eps_site = s;
    }
    out.max_tr_eps = std::max(out.max_tr_eps, e);
  }
  return out;
}

} // namespace msdm
