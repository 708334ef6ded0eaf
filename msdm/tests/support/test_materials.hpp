#pragma once
// Materials for tests and benchmarks, written out so a test does not depend on the shipped
// table. Values: thesis Table 3-1 (Al 6061, HR steel) and a round-number steel.

#include "msdm/material.hpp"

namespace msdm::testing {

inline Material bilinear(const char* name, double E, double sy, double sT, double eps_f,
                         double rho) {
  Material m;
  m.name = name;
  m.E_Pa = E;
  m.sigma_y_Pa = sy;
  m.sigma_T_Pa = sT;
  m.eps_f = eps_f;
  m.eps_T = eps_f;
  m.rho_kg_m3 = rho;
  return m;
}
inline Material al6061() {
  return bilinear("Al6061", 66e9, 300e6, 349e6, 0.15, 2700);
}
inline Material hr_steel() {
  return bilinear("HR_steel", 211e9, 340e6, 418e6, 0.36, 7850);
}
inline Material steel() {
  return bilinear("steel", 200e9, 400e6, 500e6, 0.2, 7800);
}
// A brittle, stiff particle phase (SiC-like): with a metal, unlike bonds whose halves and
// interface can each fail first.
inline Material ceramic() {
  Material m = bilinear("ceramic", 430e9, 430e9 * 0.004, 430e9 * 0.004, 0.004, 3200);
  m.brittle = true;
  return m;
}

} // namespace msdm::testing
