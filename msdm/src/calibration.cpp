#include "msdm/calibration.hpp"

#include "msdm/forces.hpp"

#include <array>

namespace msdm {

void fill_engineering_constants(ElasticConstants& c, PlaneMode plane) {
  if (plane == PlaneMode::stress) {
    c.nu = c.C12_Pa / c.C11_Pa;
    c.E_Pa = c.C11_Pa - c.C12_Pa * c.C12_Pa / c.C11_Pa;
  } else {
    c.nu = c.C12_Pa / (c.C11_Pa + c.C12_Pa);
    c.E_Pa = c.C11_Pa * (1 + c.nu) * (1 - 2 * c.nu) / (1 - c.nu);
  }
}

ElasticConstants analytic_constants(const LatticeSpec& spec, const Material& m) {
  const StencilCalibration cal = calibration(spec.stencil, spec.plane);
  const double k1 = cal.nearest * m.E_Pa * spec.t_m;
  const double k2 = cal.diagonal * m.E_Pa * spec.t_m;
  ElasticConstants c;
  c.C11_Pa = (k1 + k2) / spec.t_m;
  c.C12_Pa = k2 / spec.t_m;
  c.C44_Pa = k2 / spec.t_m;
  fill_engineering_constants(c, spec.plane);
  return c;
}

namespace {

// Virial stress (sxx, syy, sxy) of the centre site of a 5 x 5 lattice under the affine map
// x = (I + G) X.
std::array<double, 3> affine_stress(const LatticeSpec& spec, const Material& m, double g11,
                                    double g12, double g21, double g22) {
  BodyLayout layout;
  layout.body.name = "probe";
  layout.body.nx = layout.body.ny = 5;
  layout.body.contact = false;
  layout.phase.assign(25, 0);
  LatticeSpec elastic = spec;
  elastic.law = BondLawOptions{};
  Lattice lat = build_lattice(elastic, {m}, {layout});
  for (std::size_t s = 0; s < lat.size(); ++s) {
    lat.x[s] = lat.X[s] + g11 * lat.X[s] + g12 * lat.Y[s];
    lat.y[s] = lat.Y[s] + g21 * lat.X[s] + g22 * lat.Y[s];
  }
  ForceField ff(lat);
  ff.evaluate(lat, {});
  const std::size_t p = lat.bodies[0].site(2, 2);
  double sxx = 0, syy = 0, sxy = 0;
  for (int d = 0; d < lat.ndir(); ++d) {
    const std::size_t q = std::size_t(lat.neighbour[p * lat.ndir() + d]);
    const double rx = lat.x[q] - lat.x[p], ry = lat.y[q] - lat.y[p];
    const double c = lat.coef[lat.bond_index(p, d)];
    sxx += c * rx * rx;
    syy += c * ry * ry;
    sxy += c * rx * ry;
  }
  const double volume = 2.0 * spec.l0_m * spec.l0_m * spec.t_m; // each bond seen from both ends
  return {sxx / volume, syy / volume, sxy / volume};
}

} // namespace

ElasticConstants measure_constants(const LatticeSpec& spec, const Material& m, double strain) {
  ElasticConstants c;
  const auto up = affine_stress(spec, m, strain, 0, 0, 0);
  const auto dn = affine_stress(spec, m, -strain, 0, 0, 0);
  c.C11_Pa = (up[0] - dn[0]) / (2 * strain);
  c.C12_Pa = (up[1] - dn[1]) / (2 * strain);
  // Pure shear: engineering shear strain gamma = 2 * strain.
  const auto sp = affine_stress(spec, m, 0, strain, strain, 0);
  const auto sn = affine_stress(spec, m, 0, -strain, -strain, 0);
  c.C44_Pa = (sp[2] - sn[2]) / (2 * 2 * strain);
  fill_engineering_constants(c, spec.plane);
  return c;
}

} // namespace msdm
