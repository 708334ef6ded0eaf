#pragma once
// Time integration (model.md section 1, "Motion"): symplectic Euler, v += F/m dt; r += v dt,
// with the stable step estimated from the lattice instead of chosen by trial.

#include "msdm/forces.hpp"
#include "msdm/input_error.hpp"
#include "msdm/lattice.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace msdm {

struct StableStep {
  double omega_max_rad_s = 0.0; // Gershgorin bound on the highest lattice frequency
  double dt_critical_s = 0.0;   // 2 / omega_max: symplectic Euler is unstable above it
  std::size_t stiffest_site = 0;
};

// Refuses a lattice whose stable step is zero, subnormal, infinite or NaN (a material with an
// extreme E_Pa or rho_kg_m3 overflows the stiffness or underflows the mass): InputError at
// 'where' naming the phase of the stiffest site, so `check` says so instead of "dt 0 s".
void check_stable_step(const StableStep& limit, const struct Lattice& lat,
                       const InputLocation& where);

// Gershgorin bound of the largest eigenvalue of M^-1 K for the elastic bond stiffnesses,
// plus an allowance of two contacts per contact-capable site when bodies can touch. The
// bound is exact for a uniform chain and an upper bound otherwise, so dt_critical is safe.
StableStep estimate_stable_step(const Lattice& lat, bool with_contact);

// Advances positions and velocities by one step; forces must be current on entry and are
// current on exit. Fixed degrees of freedom do not move. Sites with a damping rate (an
// absorbing layer) have their new velocity multiplied by exp(-rate dt): the exact decay of the
// damping term over the step, stable for any rate.
class SymplecticEuler {
public:
  SymplecticEuler(double dt_s) : dt_(dt_s) {}
  ForceStats step(Lattice& lat, ForceField& ff, const std::vector<PointLoad>& loads);
  double dt() const { return dt_; }

private:
  double dt_;
  std::vector<double> keep_; // exp(-damping dt) per site, built on the first damped step
};

// Throws InputError naming 'key' when dt is not in (0, dt_critical].
void check_time_step(double dt_s, const StableStep& limit, const InputLocation& where,
                     const std::string& key);

} // namespace msdm
