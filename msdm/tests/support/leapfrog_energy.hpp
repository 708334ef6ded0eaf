#pragma once
// The energy symplectic Euler (leapfrog) conserves, for the energy-conservation tests: the bond
// energy at x_n plus 1/2 m v_{n-1/2} . v_{n+1/2}. Takes one step to measure it.

#include "msdm/forces.hpp"
#include "msdm/integrator.hpp"

#include <vector>

namespace msdm::testing {

inline double leapfrog_step_energy(Lattice& lat, ForceField& ff, SymplecticEuler& integ) {
  const std::vector<double> vx = lat.vx, vy = lat.vy;
  const double pe = bond_energy(lat);
  integ.step(lat, ff, {});
  double ke = 0.0;
  for (std::size_t s = 0; s < lat.size(); ++s)
    ke += 0.5 * lat.mass[s] * (vx[s] * lat.vx[s] + vy[s] * lat.vy[s]);
  return pe + ke;
}

} // namespace msdm::testing
