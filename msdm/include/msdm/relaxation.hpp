#pragma once
// Quasi-static solves by dynamic relaxation (model.md section 1, "Quasi-static solves").
//
// Pseudo-time integration with mass-proportional viscous damping c = 2 omega, where omega is
// a running Rayleigh-quotient estimate of the lowest active frequency,
// omega^2 = (u . K u) / (u . M u) ~ -(u . F_int) / (u . M u), u = r - R: near critical
// damping of the mode that dominates the remaining error. It stops when the largest residual
// force on a free degree of freedom is below tolerance * (sum of |applied loads|).

#include "msdm/forces.hpp"
#include "msdm/integrator.hpp"

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace msdm {

struct RelaxationOptions {
  double tolerance = 1e-8; // on max |residual| / sum |applied loads|
  std::size_t max_iterations = 500000;
  double dt_s = 0.0; // 0: dt_safety * the stable limit
  double dt_safety = 0.8;
  std::size_t damping_update_every = 10;
};

struct RelaxationResult {
  std::size_t iterations = 0;
  double residual_N = 0.0;        // largest free-DOF force at the end
  double reference_force_N = 0.0; // sum of |applied loads|
  double relative_residual = 0.0;
  bool converged = false;
  double dt_s = 0.0;
  double seconds = 0.0;
  std::size_t contacts = 0;
  std::size_t broken_bonds = 0;
  std::string failure; // why it stopped unconverged, when not for the iteration limit
};

// The first non-finite position, velocity or force, named by site and body ("" if none).
std::string first_non_finite(const Lattice& lat);

using RelaxationProgress = std::function<void(std::size_t iteration, double relative_residual)>;

RelaxationResult relax(Lattice& lat, ForceField& ff, const std::vector<PointLoad>& loads,
                       const RelaxationOptions& opt, const RelaxationProgress& progress = {});

// Largest |force| over free degrees of freedom (N).
double max_free_force(const Lattice& lat);

} // namespace msdm
