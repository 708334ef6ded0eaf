#include "msdm/wheel_load.hpp"

#include <cmath>
#include <numbers>

namespace msdm {

HertzLineContact wheel_contact(const G65Case& c) {
  if (c.preset != Preset::physical)
    return {};
  return hertz_line_contact(c.load_N, c.wheel_width_m, c.wheel_radius_m, c.rubber_E_Pa);
}

double grain_load_N(const G65Case& c, const HertzLineContact& h, double x_m) {
  const double l0 = c.lattice.l0_m;
  if (c.preset == Preset::thesis) {
    const double a = double(std::lround(29.0 * std::sqrt(c.relative_load)));
    const double s = x_m / l0 / a;
    if (s * s >= 1.0)
      return 0.0;
    return 1.2 * std::sqrt(c.relative_load) / 5.0 * std::sqrt(1.0 - s * s) * (4.0 / 9.0);
  }
  return h.pressure_Pa(x_m) * (c.grain_n * l0) * c.lattice.t_m * c.load_sharing;
}

double entry_ramp_factor(double travel_m, double ramp_m) {
  if (!(ramp_m > 0.0) || travel_m >= ramp_m)
    return 1.0;
  if (travel_m <= 0.0)
    return 0.0;
  return 0.5 * (1.0 - std::cos(std::numbers::pi * travel_m / ramp_m));
}

int contact_spanning_nx(const G65Case& c) {
  const double a_sites = wheel_contact(c).half_width_m / c.lattice.l0_m;
  // The grain's first column starts over specimen column 1, its centre (grain_n - 1) / 2 further
  // on, plus up to one spacing of jitter: that centre must be at least a from the middle column.
  const double half = a_sites + 2.0 + 0.5 * double(c.grain_n - 1);
  return 2 * int(std::ceil(half - 1e-9)) + 1;
}

} // namespace msdm
