#include "msdm/integrator.hpp"

#include "msdm/input_error.hpp"
#include "msdm/parallel.hpp"

#include <algorithm>
#include <bit>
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
      if (!bond_is_live(lat.bond_flags[b]))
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

// a where 'mask' is all ones, b where it is zero. A bit blend, not a select: GCC turns
// 'free ? new : old' stored back to old's place into a masked store, which is slow on AMD
// cores (issue 18).
inline double pick(std::uint64_t mask, double a, double b) {
  return std::bit_cast<double>((std::bit_cast<std::uint64_t>(a) & mask) |
                               (std::bit_cast<std::uint64_t>(b) & ~mask));
}

// One block of sites whose byte-wide fix flags were widened to 64-bit masks (all ones: the
// degree of freedom is free), so that the loop holds no byte array and runs four or eight
// sites per vector (see bond_kernels.cpp). A fixed degree of freedom keeps its velocity and
// position bits exactly. Damped: the layer's decay factor on the new velocity. Returns the
// largest squared move of a site, from the positions as stored, for the contact's move bound.
template <bool Damped>
double kick_drift_block(std::size_t begin, std::size_t end, double dt, double* __restrict x,
                        double* __restrict y, double* __restrict vx, double* __restrict vy,
                        const double* __restrict fx, const double* __restrict fy,
                        const double* __restrict m, const std::uint64_t* __restrict free_x,
                        const std::uint64_t* __restrict free_y, const double* __restrict keep) {
  double largest = 0.0;
#pragma omp simd reduction(max : largest)
  for (std::size_t p = begin; p < end; ++p) {
    const std::size_t i = p - begin;
    const double inv_m = 1.0 / m[p];
    double vx1 = vx[p] + dt * fx[p] * inv_m;
    double vy1 = vy[p] + dt * fy[p] * inv_m;
    if constexpr (Damped) {
      vx1 *= keep[p];
      vy1 *= keep[p];
    }
    const double x1 = pick(free_x[i], x[p] + dt * vx1, x[p]);
    const double y1 = pick(free_y[i], y[p] + dt * vy1, y[p]);
    const double dx = x1 - x[p], dy = y1 - y[p];
    const double move2 = dx * dx + dy * dy;
    largest = move2 > largest ? move2 : largest;
    x[p] = x1;
    y[p] = y1;
    vx[p] = pick(free_x[i], vx1, vx[p]);
    vy[p] = pick(free_y[i], vy1, vy[p]);
  }
  return largest;
}

inline constexpr std::size_t kSiteBlock = 256;

template <bool Damped>
double kick_drift_chunk(std::size_t begin, std::size_t end, double dt, double* __restrict x,
                        double* __restrict y, double* __restrict vx, double* __restrict vy,
                        const double* __restrict fx, const double* __restrict fy,
                        const double* __restrict m, const std::uint8_t* __restrict fix,
                        const double* __restrict keep) {
  std::uint64_t free_x[kSiteBlock], free_y[kSiteBlock];
  double largest = 0.0;
  for (std::size_t b = begin; b < end; b += kSiteBlock) {
    const std::size_t e = end - b < kSiteBlock ? end : b + kSiteBlock;
    for (std::size_t p = b; p < e; ++p) {
      free_x[p - b] = (fix[p] & kFixX) ? 0 : ~std::uint64_t(0);
      free_y[p - b] = (fix[p] & kFixY) ? 0 : ~std::uint64_t(0);
    }
    largest = std::max(
        largest, kick_drift_block<Damped>(b, e, dt, x, y, vx, vy, fx, fy, m, free_x, free_y, keep));
  }
  return largest;
}
} // namespace

ForceStats SymplecticEuler::step(Lattice& lat, ForceField& ff,
                                 const std::vector<PointLoad>& loads) {
  const bool damped = !lat.damping_1_s.empty();
  if (damped && keep_.size() != lat.size()) {
    keep_.resize(lat.size());
    for (std::size_t p = 0; p < lat.size(); ++p)
      keep_[p] = std::exp(-lat.damping_1_s[p] * dt_);
  }
  // Moves sites [b, e); the largest squared move among them.
  auto move = [&](std::size_t b, std::size_t e) {
    return damped ? kick_drift_chunk<true>(b, e, dt_, lat.x.data(), lat.y.data(), lat.vx.data(),
                                           lat.vy.data(), lat.fx.data(), lat.fy.data(),
                                           lat.mass.data(), lat.fix.data(), keep_.data())
                  : kick_drift_chunk<false>(b, e, dt_, lat.x.data(), lat.y.data(), lat.vx.data(),
                                            lat.vy.data(), lat.fx.data(), lat.fy.data(),
                                            lat.mass.data(), lat.fix.data(), nullptr);
  };
  if (ff.fuses_moves(lat))
    return ff.move_and_evaluate(lat, loads, move);
  return ff.evaluate(lat, loads, std::sqrt(chunked_max(0, lat.size(), move)));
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
