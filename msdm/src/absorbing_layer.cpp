#include "msdm/absorbing_layer.hpp"

#include <algorithm>
#include <cmath>

namespace msdm {

double lattice_p_wave_speed_m_s(const Lattice& lat, std::size_t phase) {
  // Long-wave limit of a longitudinal wave along x: m omega^2 / kappa^2 = sum over the stencil's
  // directions of k_d n_x^2 dx_d^2 / 2 (each neighbour pulls along its bond's axis).
  const Material& m = lat.phases[phase];
  const double l0 = lat.spec.l0_m;
  const double site_mass = m.rho_kg_m3 * l0 * l0 * lat.spec.t_m * lat.spec.mass_scale;
  double sum = 0.0;
  for (int d = 0; d < lat.ndir(); ++d) {
    const double di = kDirections[d].di, dj = kDirections[d].dj;
    const bool diagonal = di != 0 && dj != 0;
    const double k = make_bond_params(lat.spec, m, m, true, diagonal).k_e_N_m;
    const double nx2 = di * di / (di * di + dj * dj);
    sum += 0.5 * k * nx2 * (di * l0) * (di * l0);
  }
  return std::sqrt(sum / site_mass);
}

void add_absorbing_layer(Lattice& lat, std::size_t body, const AbsorbingLayerShape& shape) {
  const Body& b = lat.bodies[body];
  const double L = double(shape.sites);
  if (lat.damping_1_s.empty())
    lat.damping_1_s.assign(lat.size(), 0.0);
  for (int j = 0; j < b.ny; ++j)
    for (int i = 0; i < b.nx; ++i) {
      // Depth into the layer in sites: L at the fixed edge, 0 at the layer's inner edge.
      const int to_edge = shape.sides ? std::min({i, b.nx - 1 - i, j}) : j;
      const double depth = L - double(to_edge);
      if (depth <= 0.0)
        continue;
      const std::size_t s = b.site(i, j);
      const double c_p = lattice_p_wave_speed_m_s(lat, lat.phase[s]);
      const double peak = shape.peak_rate_cp_per_thickness * c_p / (L * lat.spec.l0_m);
      lat.damping_1_s[s] = peak * std::pow(depth / L, shape.power);
    }
}

} // namespace msdm
