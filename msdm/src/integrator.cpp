#include "msdm/integrator.hpp"

#include "msdm/input_error.hpp"
#include "msdm/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace msdm {

StableStep estimate_stable_step(const Lattice& lat, bool with_contact) {
  const std::size_t n = lat.size();
  const int ndir = lat.ndir();
  const std::size_t nph = lat.phases.size();
  StableStep out;
  double worst = 0.0;
  for (std::size_t p = 0; p < n; ++p) {
    // Row sums of |K| for the x and y rows of site p: each bond contributes
    // 2 k (n_i^2 + |n_x n_y|) (diagonal block plus the neighbour's block).
    double row_x = 0.0, row_y = 0.0;
    for (int d = 0; d < ndir; ++d) {
      if (lat.neighbour[p * ndir + d] == kNoSite)
        continue;
      const std::size_t b = lat.bond_index(p, d);
      if (lat.bond_flags[b] != kBondLive)
        continue;
      const double k = lat.bond_classes[lat.bond_class[b]].k_e_N_m;
      const double nx = kDirections[d].di, ny = kDirections[d].dj;
      const double nn = nx * nx + ny * ny;
      row_x += 2.0 * k * (nx * nx + std::abs(nx * ny)) / nn;
      row_y += 2.0 * k * (ny * ny + std::abs(nx * ny)) / nn;
    }
    if (with_contact && lat.bodies[lat.body[p]].contact) {
      double kc = 0.0;
      for (std::size_t b = 0; b < nph; ++b)
        kc = std::max(kc, lat.contact_k_N_m[lat.phase[p] * nph + b]);
      row_x += 2.0 * 2.0 * kc;
      row_y += 2.0 * 2.0 * kc;
    }
    const double w2 = std::max(row_x, row_y) / lat.mass[p];
    if (w2 > worst) {
      worst = w2;
      out.stiffest_site = p;
    }
  }
  out.omega_max_rad_s = std::sqrt(worst);
  out.dt_critical_s = worst > 0.0 ? 2.0 / out.omega_max_rad_s : INFINITY;
  return out;
}

namespace {
// Branch-free so that it vectorizes; a fixed degree of freedom keeps its velocity and
// position bits exactly (the selects pick the old values).
void kick_drift_chunk(std::size_t begin, std::size_t end, double dt, double* __restrict x,
                      double* __restrict y, double* __restrict vx, double* __restrict vy,
                      const double* __restrict fx, const double* __restrict fy,
                      const double* __restrict m, const std::uint8_t* __restrict fix) {
#pragma omp simd
  for (std::size_t p = begin; p < end; ++p) {
    const double inv_m = 1.0 / m[p];
    const double vx1 = vx[p] + dt * fx[p] * inv_m;
    const double vy1 = vy[p] + dt * fy[p] * inv_m;
    const bool free_x = !(fix[p] & kFixX), free_y = !(fix[p] & kFixY);
    vx[p] = free_x ? vx1 : vx[p];
    vy[p] = free_y ? vy1 : vy[p];
    x[p] = free_x ? x[p] + dt * vx1 : x[p];
    y[p] = free_y ? y[p] + dt * vy1 : y[p];
  }
}

// The same with the damping's decay factor on the new velocity.
void damped_kick_drift_chunk(std::size_t begin, std::size_t end, double dt, double* __restrict x,
                             double* __restrict y, double* __restrict vx, double* __restrict vy,
                             const double* __restrict fx, const double* __restrict fy,
                             const double* __restrict m, const std::uint8_t* __restrict fix,
                             const double* __restrict keep) {
#pragma omp simd
  for (std::size_t p = begin; p < end; ++p) {
    const double inv_m = 1.0 / m[p];
    const double vx1 = (vx[p] + dt * fx[p] * inv_m) * keep[p];
    const double vy1 = (vy[p] + dt * fy[p] * inv_m) * keep[p];
    const bool free_x = !(fix[p] & kFixX), free_y = !(fix[p] & kFixY);
    vx[p] = free_x ? vx1 : vx[p];
    vy[p] = free_y ? vy1 : vy[p];
    x[p] = free_x ? x[p] + dt * vx1 : x[p];
    y[p] = free_y ? y[p] + dt * vy1 : y[p];
  }
}
} // namespace

ForceStats SymplecticEuler::step(Lattice& lat, ForceField& ff,
                                 const std::vector<PointLoad>& loads) {
  if (lat.damping_1_s.empty()) {
    chunked_for(0, lat.size(), [&](std::size_t b, std::size_t e) {
      kick_drift_chunk(b, e, dt_, lat.x.data(), lat.y.data(), lat.vx.data(), lat.vy.data(),
                       lat.fx.data(), lat.fy.data(), lat.mass.data(), lat.fix.data());
    });
  } else {
    if (keep_.size() != lat.size()) {
      keep_.resize(lat.size());
      for (std::size_t p = 0; p < lat.size(); ++p)
        keep_[p] = std::exp(-lat.damping_1_s[p] * dt_);
    }
    chunked_for(0, lat.size(), [&](std::size_t b, std::size_t e) {
      damped_kick_drift_chunk(b, e, dt_, lat.x.data(), lat.y.data(), lat.vx.data(), lat.vy.data(),
                              lat.fx.data(), lat.fy.data(), lat.mass.data(), lat.fix.data(),
                              keep_.data());
    });
  }
  return ff.evaluate(lat, loads);
}

void check_stable_step(const StableStep& limit, const Lattice& lat, const InputLocation& where) {
  if (std::isnormal(limit.dt_critical_s) && std::isfinite(limit.dt_critical_s))
    return;
  const std::size_t p = limit.stiffest_site < lat.size() ? limit.stiffest_site : 0;
  const Material& m = lat.phases.empty() ? Material{} : lat.phases[lat.phase[p]];
  throw InputError(where, "materials." + m.name + ".E_Pa / rho_kg_m3",
                   fmt::format("E_Pa = {:g}, rho_kg_m3 = {:g}", m.E_Pa, m.rho_kg_m3),
                   fmt::format("the stable time step of this lattice is {:g} s (omega_max = {:g} "
                               "rad/s): a modulus or density so extreme that the bond stiffness "
                               "or the site mass over- or underflows; give physical values",
                               limit.dt_critical_s, limit.omega_max_rad_s));
}

void check_time_step(double dt_s, const StableStep& limit, const InputLocation& where,
                     const std::string& key) {
  if (!(dt_s > 0.0) || dt_s > limit.dt_critical_s)
    throw InputError(where, key, fmt::format("{:.6g}", dt_s),
                     fmt::format("must be in (0, {:.6g}] s, the stable limit 2/omega_max of this "
                                 "lattice (omega_max = {:.6g} rad/s)",
                                 limit.dt_critical_s, limit.omega_max_rad_s));
}

} // namespace msdm
