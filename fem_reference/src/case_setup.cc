#include "msdm_fem/case_setup.hpp"

#include "msdm/calibration.hpp"
#include "msdm/input_error.hpp"

#include <fmt/format.h>

namespace msdm::fem {

namespace {

ElasticPlasticMaterial fem_material(const PressedSandCase& c, const Material& m) {
  if (c.fem.constants == FemConstants::lattice) {
    const ElasticConstants k = measure_constants(c.lattice, m);
    if (!(k.C44_Pa > 1e-9 * k.C11_Pa))
      throw NoContinuumForLattice(
          {c.file, 0}, "fem.constants", "\"lattice\"",
          fmt::format("the {} lattice has no shear stiffness (C44 = {:.3g} Pa), so "
                      "no continuum has its constants; use \"material\"",
                      to_string(c.lattice.stencil), k.C44_Pa));
    return ElasticPlasticMaterial::cubic(k.C11_Pa, k.C12_Pa, k.C44_Pa);
  }
  if (m.brittle)
    return ElasticPlasticMaterial::elastic(m.E_Pa, m.poisson);
  return ElasticPlasticMaterial::j2(m.E_Pa, m.poisson, m.sigma_y_Pa, m.Ep_Pa());
}

} // namespace

ProblemSetup setup_from_case(const PressedSandCase& c) {
  ProblemSetup s;
  const double l0 = c.lattice.l0_m;
  const unsigned r = unsigned(c.fem.refine);
  s.plane = c.lattice.plane == PlaneMode::stress ? Plane::stress : Plane::strain;
  s.degree = unsigned(c.fem.degree);
  s.thickness_m = c.lattice.t_m;
  // Nodes on the lattice sites: the block spans the site positions of msdm's block.
  s.block = MeshedRect::uniform(-0.5 * (c.nx - 1) * l0, 0.0, (c.nx - 1) * l0, (c.ny - 1) * l0,
                                unsigned(c.nx - 1) * r, unsigned(c.ny - 1) * r);
  s.block_material = fem_material(c, c.block_material);
  s.force_N = c.force_N;
  s.centre_x_m = 0.0;
  const double half_span = 0.5 * (c.grain_n - 1) * l0; // from the first to the last grain site
  if (c.fem.loading == FemLoading::grain) {
    s.loading = Loading::grain;
    s.grain = MeshedRect::uniform(-half_span, c.ny * l0, 2 * half_span, (c.grain_n - 1) * l0,
                                  unsigned(c.grain_n - 1) * r, unsigned(c.grain_n - 1) * r);
    s.grain_material = fem_material(c, c.grain_material);
    s.grain_gap_m = l0; // msdm's sites touch at distance l0
    s.grain_guided = c.grain_guided;
  } else if (c.fem.loading == FemLoading::punch) {
    s.loading = Loading::punch;
    s.half_width_m = half_span;
  } else {
    s.loading = Loading::patch;
    s.half_width_m = half_span;
    s.elliptical = c.fem.patch_profile == PatchProfile::elliptical;
  }
  s.load_steps = unsigned(c.fem.load_steps);
  s.newton_tolerance = c.fem.newton_tolerance;
  s.max_newton_iterations = unsigned(c.fem.max_newton_iterations);
  s.max_active_set_iterations = unsigned(c.fem.max_active_set_iterations);
  s.linear_solver = c.fem.linear_solver == FemSolver::direct ? LinearSolver::direct
                    : c.fem.linear_solver == FemSolver::amg  ? LinearSolver::amg
                                                             : LinearSolver::automatic;
  s.adaptive_cycles = unsigned(c.fem.adaptive_cycles);
  s.adaptive_fraction = c.fem.adaptive_fraction;
  return s;
}

PressedSandCase static_counterpart(const G65Case& g, double force_N) {
  if (g.preset != Preset::physical)
    throw InputError({g.file, 0}, "preset", std::string("\"") + to_string(g.preset) + "\"",
                     "a rubber-wheel snapshot needs the physical preset");
  if (g.sides == SpecimenSides::periodic)
    throw InputError({g.file, 0}, "specimen.sides", "\"periodic\"",
                     "a rubber-wheel snapshot's static counterpart has fixed sides (\"fixed\"); "
                     "take the snapshot on the fixed-sided case");
  if ((g.nx - g.grain_n) % 2 != 0)
    throw InputError({g.file, 0}, "specimen.nx", std::to_string(g.nx),
                     "must have the parity of sand.grain_sites so a grain can sit centred");
  PressedSandCase pc;
  pc.file = g.file;
  pc.lattice = g.lattice;
  pc.block_material = g.specimen;
  pc.grain_material = g.sand;
  // With an absorbing boundary the lattice specimen is the block plus its layer: the damping
  // acts on velocities only, so the static counterpart is the whole extended block (its bottom
  // at y = 0, the lattice's at y = -L l0).
  const int L = g.boundary == SpecimenBoundary::absorbing ? g.absorbing_layer_sites : 0;
  pc.nx = g.nx + 2 * L;
  pc.ny = g.ny + L;
  pc.grain_n = g.grain_n;
  pc.force_N = force_N;
  pc.grain_guided = true;
  return pc;
}

std::vector<dealii::Point<2>> block_site_positions(const PressedSandCase& c) {
  std::vector<dealii::Point<2>> pts;
  const double l0 = c.lattice.l0_m;
  for (int j = 0; j < c.ny; ++j)
    for (int i = 0; i < c.nx; ++i)
      pts.emplace_back((i - 0.5 * (c.nx - 1)) * l0, j * l0);
  return pts;
}

} // namespace msdm::fem
