#include "msdm/relaxation.hpp"

#include "msdm/parallel.hpp"

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <limits>

namespace msdm {

double max_free_force(const Lattice& lat) {
  // A NaN would be skipped by the max (every comparison with it is false) and read as a small
  // residual, so a non-finite force counts as an infinite one.
  return deterministic_max(lat.size(), [&](std::size_t p) {
    const double ax = (lat.fix[p] & kFixX) ? 0.0 : std::abs(lat.fx[p]);
    const double ay = (lat.fix[p] & kFixY) ? 0.0 : std::abs(lat.fy[p]);
    if (!(ax <= INFINITY) || !(ay <= INFINITY))
      return std::numeric_limits<double>::infinity();
    return ax > ay ? ax : ay;
  });
}

std::string first_non_finite(const Lattice& lat) {
  const std::pair<const char*, const std::vector<double>*> fields[] = {
      {"x", &lat.x},   {"y", &lat.y},   {"vx", &lat.vx},
      {"vy", &lat.vy}, {"fx", &lat.fx}, {"fy", &lat.fy}};
  for (std::size_t p = 0; p < lat.size(); ++p)
    for (const auto& [name, v] : fields)
      if (!std::isfinite((*v)[p])) {
        const Body& b = lat.bodies[lat.body[p]];
        const std::size_t k = p - b.first_site;
        return fmt::format("{} = {} at site {} ({} site ({}, {}))", name, (*v)[p], p, b.name,
                           k % std::size_t(b.nx), k / std::size_t(b.nx));
      }
  return "";
}

RelaxationResult relax(Lattice& lat, ForceField& ff, const std::vector<PointLoad>& loads,
                       const RelaxationOptions& opt, const RelaxationProgress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  RelaxationResult res;
  for (const PointLoad& pl : loads)
    res.reference_force_N += std::hypot(pl.fx_N, pl.fy_N);
  const double scale = res.reference_force_N > 0.0 ? res.reference_force_N : 1.0;

  const StableStep limit = estimate_stable_step(lat, ff.has_contact());
  const double dt = opt.dt_s > 0.0 ? opt.dt_s : opt.dt_safety * limit.dt_critical_s;
  res.dt_s = dt;

  ForceStats stats = ff.evaluate(lat, loads);
  res.broken_bonds += stats.newly_broken;
  const std::size_t n = lat.size();
  double omega = 0.0;
  std::size_t it = 0;
  double residual = max_free_force(lat);
  for (; it < opt.max_iterations && residual > opt.tolerance * scale && std::isfinite(residual);
       ++it) {
    if (it % opt.damping_update_every == 0) {
      // u . F_int = u . F - u . F_ext over free DOFs.
      const double uF = deterministic_sum(n, [&](std::size_t p) {
        double s = 0.0;
        if (!(lat.fix[p] & kFixX))
          s += (lat.x[p] - lat.X[p]) * lat.fx[p];
        if (!(lat.fix[p] & kFixY))
          s += (lat.y[p] - lat.Y[p]) * lat.fy[p];
        return s;
      });
      double uFext = 0.0;
      for (const PointLoad& pl : loads) {
        if (!(lat.fix[pl.site] & kFixX))
          uFext += (lat.x[pl.site] - lat.X[pl.site]) * pl.fx_N;
        if (!(lat.fix[pl.site] & kFixY))
          uFext += (lat.y[pl.site] - lat.Y[pl.site]) * pl.fy_N;
      }
      const double uMu = deterministic_sum(n, [&](std::size_t p) {
        const double ux = (lat.fix[p] & kFixX) ? 0.0 : lat.x[p] - lat.X[p];
        const double uy = (lat.fix[p] & kFixY) ? 0.0 : lat.y[p] - lat.Y[p];
        return lat.mass[p] * (ux * ux + uy * uy);
      });
      const double w2 = uMu > 0.0 ? -(uF - uFext) / uMu : 0.0;
      omega = w2 > 0.0 ? std::sqrt(w2) : 0.0;
    }
    const double c = 2.0 * omega;
    const double a = (1.0 - 0.5 * c * dt) / (1.0 + 0.5 * c * dt);
    const double b = dt / (1.0 + 0.5 * c * dt);
    parallel_for(n, [&](std::size_t p) {
      const double inv_m = 1.0 / lat.mass[p];
      if (!(lat.fix[p] & kFixX)) {
        lat.vx[p] = a * lat.vx[p] + b * lat.fx[p] * inv_m;
        lat.x[p] += dt * lat.vx[p];
      }
      if (!(lat.fix[p] & kFixY)) {
        lat.vy[p] = a * lat.vy[p] + b * lat.fy[p] * inv_m;
        lat.y[p] += dt * lat.vy[p];
      }
    });
    stats = ff.evaluate(lat, loads);
    res.broken_bonds += stats.newly_broken;
    residual = max_free_force(lat);
    if (progress && (it + 1) % 1000 == 0)
      progress(it + 1, residual / scale);
  }
  res.iterations = it;
  res.residual_N = residual;
  res.relative_residual = residual / scale;
  res.converged = residual <= opt.tolerance * scale;
  if (!std::isfinite(residual))
    res.failure = "the state is not finite: " + first_non_finite(lat);
  res.contacts = stats.contacts;
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

} // namespace msdm
