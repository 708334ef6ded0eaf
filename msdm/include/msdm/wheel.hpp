#pragma once
// The rubber wheel's pressure on the sand (model.md section 3, thesis eq. 2.7-2.9): Hertz line
// contact of a cylinder of radius R and modulus E_R under a line load F = N / width,
//   a = sqrt(4 R F / (pi E_R)),  Pmax = 2 F / (pi a),  P(x) = Pmax sqrt(1 - x^2 / a^2).

#include <cmath>

namespace msdm {

struct HertzLineContact {
  double half_width_m = 0.0;
  double p_max_Pa = 0.0;
  // Pressure at distance x from the contact centre; zero outside the contact.
  double pressure_Pa(double x_m) const {
    const double s = x_m / half_width_m;
    return s * s < 1.0 ? p_max_Pa * std::sqrt(1.0 - s * s) : 0.0;
  }
};

inline HertzLineContact hertz_line_contact(double load_N, double width_m, double radius_m,
                                           double E_rubber_Pa) {
  constexpr double pi = 3.14159265358979323846;
  const double F = load_N / width_m; // line load, N/m
  HertzLineContact h;
  h.half_width_m = std::sqrt(4.0 * radius_m * F / (pi * E_rubber_Pa));
  h.p_max_Pa = 2.0 * F / (pi * h.half_width_m);
  return h;
}

} // namespace msdm
