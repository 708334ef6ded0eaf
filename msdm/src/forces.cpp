#include "msdm/forces.hpp"

#include "msdm/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace msdm {

void CellList::build(const Lattice& lat, double cell_m) {
  std::vector<std::uint32_t> sites;
  for (std::size_t s = 0; s < lat.size(); ++s)
    if (lat.bodies[lat.body[s]].contact && lat.active[s])
      sites.push_back(std::uint32_t(s));
  build_from(lat, cell_m, std::move(sites));
}

void CellList::build_from(const Lattice& lat, double cell_m, std::vector<std::uint32_t> sites,
                          const std::vector<double>* x_m) {
  sites_ = std::move(sites);
  const std::vector<double>& X = x_m ? *x_m : lat.x;
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (std::uint32_t s : sites_) {
    xmin = std::min(xmin, X[s]);
    xmax = std::max(xmax, X[s]);
    ymin = std::min(ymin, lat.y[s]);
    ymax = std::max(ymax, lat.y[s]);
  }
  if (sites_.empty()) {
    nx_ = ny_ = 0;
    start_.assign(1, 0);
    return;
  }
  // A stray fragment far away must not blow up the grid: grow the cell edge until the grid
  // has at most a few cells per site.
  h_ = cell_m;
  const double limit = 4.0 * double(sites_.size()) + 16.0;
  while (((xmax - xmin) / h_ + 1.0) * ((ymax - ymin) / h_ + 1.0) > limit)
    h_ *= 2.0;
  x0_ = xmin;
  y0_ = ymin;
  nx_ = int((xmax - xmin) / h_) + 1;
  ny_ = int((ymax - ymin) / h_) + 1;
  std::vector<std::uint32_t> cell_of(sites_.size());
  start_.assign(std::size_t(nx_) * ny_ + 1, 0);
  for (std::size_t k = 0; k < sites_.size(); ++k) {
    const std::size_t s = sites_[k];
    const int ci = std::min(nx_ - 1, int((X[s] - x0_) / h_));
    const int cj = std::min(ny_ - 1, int((lat.y[s] - y0_) / h_));
    cell_of[k] = std::uint32_t(std::size_t(cj) * nx_ + ci);
    ++start_[cell_of[k] + 1];
  }
  for (std::size_t c = 1; c < start_.size(); ++c)
    start_[c] += start_[c - 1];
  std::vector<std::uint32_t> sorted(sites_.size());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t k = 0; k < sites_.size(); ++k)
    sorted[fill[cell_of[k]]++] = sites_[k];
  sites_.swap(sorted);
}

ForceField::ForceField(const Lattice& lat, BondKernel kernel, double skin_fraction)
    : kernel_(kernel), classes_(lat), skin_m_(skin_fraction * lat.spec.l0_m),
      region_margin_m_(kContactRegionMarginSpacings * lat.spec.l0_m),
      tiles_(bodies_tile_sites(lat)), tiled_size_(lat.size()) {
  std::size_t contact_bodies = 0;
  for (const Body& b : lat.bodies)
    contact_bodies += b.contact ? 1 : 0;
  contact_ = contact_bodies >= 2;
  if (contact_)
    for (std::size_t s = 0; s < lat.size(); ++s)
      if (lat.bodies[lat.body[s]].contact)
        contact_sites_.push_back(std::uint32_t(s));
}

namespace {

// Sites of [0, n) that moved more than sqrt(limit2) from (x0, y0): contiguous arrays, so the
// scan vectorises.
std::size_t count_moved(std::size_t n, const double* __restrict x, const double* __restrict y,
                        const double* __restrict x0, const double* __restrict y0, double limit2) {
  std::size_t c = 0;
#pragma omp simd reduction(+ : c)
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - x0[i], dy = y[i] - y0[i];
    c += dx * dx + dy * dy > limit2 ? 1 : 0;
  }
  return c;
}

} // namespace

namespace {

// Whether a host site at x lies within 'reach' of [xmin, xmax] along x: directly, or on a
// periodic lattice by its nearest image to the box's middle. The box and its reach must then
// fit in half a period, so that the nearest image is the only one near.
auto near_in_x(const Lattice& lat, double xmin, double xmax, double reach) {
  const double P = lat.period_x_m;
  const double mid = 0.5 * (xmin + xmax), half = 0.5 * (xmax - xmin) + reach;
  if (P > 0.0 && std::isfinite(half) && half >= 0.5 * P)
    throw std::runtime_error(
        "contact: the bodies over the periodic specimen spread over more than half its period");
  return [=, &lat](double x) {
    if (P > 0.0)
      return std::abs(lat.nearest_image_dx(x - mid)) < half;
    return x > xmin - reach && x < xmax + reach;
  };
}

} // namespace

bool ForceField::contact_list_stale(const Lattice& lat) {
  if (!list_valid_)
    return true;
  // A margin of 1e-9 on the bounds keeps rounding in the moves' sums from deciding.
  if (!region_valid_ || region_bound_m_ > 0.5 * (skin_m_ + region_built_m_) * (1.0 - 1e-9)) {
    region_valid_ = false; // a host site left out of the region may have come within range
    return true;
  }
  if (use_move_bound_ && moved_bound_m_ <= 0.5 * skin_m_ * (1.0 - 1e-9))
    return false;
  ++scans_;
  const double limit2 = 0.25 * skin_m_ * skin_m_;
  std::size_t moved = 0;
  for (const SiteRun& r : region_runs_)
    moved += chunked_count(r.first, r.last, [&](std::size_t b, std::size_t e) {
      const std::size_t k = r.k0 + (b - r.first);
      return count_moved(e - b, lat.x.data() + b, lat.y.data() + b, built_x_.data() + k,
                         built_y_.data() + k, limit2);
    });
  return moved > 0;
}

void ForceField::rebuild_contact_region(const Lattice& lat, double margin_m) {
  // The host is the body with the most active sites (the specimen): pairs are searched from
  // the other bodies' sites and mirrored into the host's lists, so the cost follows the grains.
  std::vector<std::size_t> body_sites(lat.bodies.size(), 0);
  for (std::uint32_t p : contact_sites_)
    body_sites[lat.body[p]] += lat.active[p];
  host_ = std::size_t(std::max_element(body_sites.begin(), body_sites.end()) - body_sites.begin());
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (std::uint32_t p : contact_sites_)
    if (lat.active[p] && lat.body[p] != host_) {
      xmin = std::min(xmin, lat.x[p]);
      xmax = std::max(xmax, lat.x[p]);
      ymin = std::min(ymin, lat.y[p]);
      ymax = std::max(ymax, lat.y[p]);
    }
  // With an infinite margin every active site is in (xmin - inf is -inf even with no other
  // body, and such a region is never stale by the bound).
  const double reach = lat.spec.l0_m + skin_m_ + margin_m;
  const bool all = std::isinf(margin_m);
  const auto near_x = near_in_x(lat, xmin, xmax, reach);
  region_.clear();
  region_runs_.clear();
  for (std::uint32_t p : contact_sites_)
    if (lat.active[p] &&
        (all || lat.body[p] != host_ ||
         (near_x(lat.x[p]) && lat.y[p] > ymin - reach && lat.y[p] < ymax + reach))) {
      if (region_runs_.empty() || region_runs_.back().last != p)
        region_runs_.push_back({p, p, region_.size()});
      ++region_runs_.back().last;
      region_.push_back(p);
    }
  region_built_m_ = margin_m;
  region_bound_m_ = 0.0;
  region_valid_ = true;
  ++region_builds_;
  region_site_sum_ += region_.size();
}

void ForceField::rebuild_contact_list(const Lattice& lat) {
  // A region built for a caller that did not know its moves (every site in) is narrowed again
  // at the first rebuild for one that does.
  if (!region_valid_ || (std::isinf(region_built_m_) && last_move_known_))
    rebuild_contact_region(lat, last_move_known_ ? region_margin_m_ : INFINITY);
  const double reach = lat.spec.l0_m + skin_m_;
  const std::size_t nc = region_.size();
  built_x_.resize(nc);
  built_y_.resize(nc);
  for (std::size_t k = 0; k < nc; ++k) {
    built_x_[k] = lat.x[region_[k]];
    built_y_[k] = lat.y[region_[k]];
  }
  // Only the host's sites within reach of the others' bounding box can be partners.
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (std::uint32_t p : region_)
    if (lat.body[p] != host_) {
      xmin = std::min(xmin, lat.x[p]);
      xmax = std::max(xmax, lat.x[p]);
      ymin = std::min(ymin, lat.y[p]);
      ymax = std::max(ymax, lat.y[p]);
    }
  std::vector<std::uint32_t> binned;
  const auto near_x = near_in_x(lat, xmin, xmax, reach);
  for (std::uint32_t p : region_)
    if (lat.body[p] != host_ ||
        (near_x(lat.x[p]) && lat.y[p] > ymin - reach && lat.y[p] < ymax + reach))
      binned.push_back(p);
  const bool periodic = lat.period_x_m > 0.0;
  if (periodic) {
    // The host's sites at their images nearest the middle of the other bodies' box.
    image_x_.resize(lat.size());
    const double mid = 0.5 * (xmin + xmax);
    for (std::uint32_t p : binned)
      image_x_[p] = lat.body[p] == host_ ? mid + lat.nearest_image_dx(lat.x[p] - mid) : lat.x[p];
  }
  const std::vector<double>& X = periodic ? image_x_ : lat.x;
  cells_.build_from(lat, reach, std::move(binned), periodic ? &image_x_ : nullptr);
  // Pairs as (site << 32 | partner), sorted: the lists come out per site, in site order, each
  // sorted by partner, without a container per site.
  pairs_.clear();
  for (std::uint32_t p : region_) {
    if (lat.body[p] == host_)
      continue;
    cells_.for_each_near(X[p], lat.y[p], [&](std::uint32_t q) {
      if (lat.body[q] == lat.body[p])
        return;
      const double dx = X[p] - X[q], dy = lat.y[p] - lat.y[q];
      if (dx * dx + dy * dy >= reach * reach)
        return;
      pairs_.push_back(std::uint64_t(p) << 32 | q);
      if (lat.body[q] == host_)
        pairs_.push_back(std::uint64_t(q) << 32 | p);
    });
  }
  std::sort(pairs_.begin(), pairs_.end());
  near_sites_.clear();
  near_start_.assign(1, 0);
  near_q_.clear();
  for (std::size_t i = 0; i < pairs_.size(); ++i) {
    const std::uint32_t p = std::uint32_t(pairs_[i] >> 32);
    if (i > 0 && std::uint32_t(pairs_[i - 1] >> 32) != p)
      near_start_.push_back(std::uint32_t(near_q_.size()));
    if (i == 0 || std::uint32_t(pairs_[i - 1] >> 32) != p)
      near_sites_.push_back(p);
    near_q_.push_back(std::uint32_t(pairs_[i] & 0xffffffffu));
  }
  if (!pairs_.empty())
    near_start_.push_back(std::uint32_t(near_q_.size()));
  list_valid_ = true;
  moved_bound_m_ = 0.0;
  ++builds_;
}

ForceStats ForceField::evaluate(Lattice& lat, const std::vector<PointLoad>& loads,
                                double largest_move_m) {
  ForceStats stats;
  stats.newly_broken =
      kernel_ == BondKernel::fast ? update_bonds_fast(lat, classes_) : update_bonds_reference(lat);
  add_contact_and_loads(lat, loads, largest_move_m, stats);
  return stats;
}

bool ForceField::fuses_moves(const Lattice& lat) const {
  if (fusion_ == Fusion::never || kernel_ != BondKernel::fast || !tiles_ ||
      lat.size() != tiled_size_ || !lat.seam.empty())
    return false;
  return fusion_ == Fusion::always || lat.size() >= kFuseMinSites;
}

ForceStats ForceField::move_and_evaluate(Lattice& lat, const std::vector<PointLoad>& loads,
                                         const SiteMove& move) {
  ForceStats stats;
  double largest_move2 = 0.0;
  stats.newly_broken = move_and_update_bonds(lat, classes_, move, largest_move2);
  add_contact_and_loads(lat, loads, std::sqrt(largest_move2), stats);
  return stats;
}

void ForceField::add_contact_and_loads(Lattice& lat, const std::vector<PointLoad>& loads,
                                       double largest_move_m, ForceStats& stats) {
  moved_bound_m_ += largest_move_m;
  region_bound_m_ += largest_move_m;
  last_move_known_ = std::isfinite(largest_move_m);
  if (contact_) {
    if (contact_list_stale(lat))
      rebuild_contact_list(lat);
    const double range = lat.spec.l0_m;
    touching_.assign(near_sites_.size(), 0);
    std::vector<std::uint32_t>& touching = touching_;
    parallel_for(near_sites_.size(), [&](std::size_t k) {
      const std::size_t p = near_sites_[k];
      double cx = 0.0, cy = 0.0;
      std::uint32_t count = 0;
      for (std::uint32_t c = near_start_[k]; c < near_start_[k + 1]; ++c) {
        const std::size_t q = near_q_[c];
        const double dx = lat.nearest_image_dx(lat.x[p] - lat.x[q]);
        const double dy = lat.y[p] - lat.y[q];
        const double r2 = dx * dx + dy * dy;
        if (r2 >= range * range)
          continue;
        const double r = std::sqrt(r2);
        const double f = lat.contact_k(p, q) * (range - r); // repulsive only
        cx += f * dx / r;
        cy += f * dy / r;
        ++count;
      }
      lat.fx[p] += cx;
      lat.fy[p] += cy;
      touching[k] = count;
    });
    std::size_t total = 0;
    for (std::uint32_t c : touching)
      total += c;
    stats.contacts = total / 2;
  }

  for (const PointLoad& pl : loads) {
    lat.fx[pl.site] += pl.fx_N;
    lat.fy[pl.site] += pl.fy_N;
  }
}

NetForce body_net_force(const Lattice& lat, std::size_t body) {
  const Body& b = lat.bodies[body];
  NetForce f;
  for (std::size_t s = b.first_site; s < b.first_site + b.size(); ++s) {
    f.fx_N += lat.fx[s];
    f.fy_N += lat.fy[s];
  }
  return f;
}

double bond_energy(const Lattice& lat, std::size_t first, std::size_t count) {
  const int nown = lat.nown();
  const int ndir = lat.ndir();
  return deterministic_sum(count, [&](std::size_t k) {
    const std::size_t p = first + k;
    double e = 0.0;
    for (int slot = 0; slot < nown; ++slot) {
      const std::size_t b = lat.bond(p, slot);
      if (!bond_is_live(lat.bond_flags[b]))
        continue;
      const int d = kSlotDirection[slot];
      const std::size_t q = std::size_t(lat.neighbour[p * ndir + d]);
      const double l =
          std::hypot((lat.x[q] + lat.seam_shift_x(p, d)) - lat.x[p], lat.y[q] - lat.y[p]);
      const double u = l - lat.rest_m[b];
      e += 0.5 * lat.bond_classes[lat.bond_class[b]].k_e_N_m * u * u;
    }
    return e;
  });
}

double kinetic_energy(const Lattice& lat, std::size_t first, std::size_t count) {
  return deterministic_sum(count, [&](std::size_t k) {
    const std::size_t p = first + k;
    return 0.5 * lat.mass[p] * (lat.vx[p] * lat.vx[p] + lat.vy[p] * lat.vy[p]);
  });
}

double ForceField::contact_energy(const Lattice& lat) {
  if (!contact_)
    return 0.0;
  const double range = lat.spec.l0_m;
  if (lat.period_x_m > 0.0) {
    // Every pair of contact sites of different bodies, at their nearest images (a diagnostic:
    // its cost does not matter, and a cell list would need the images).
    return deterministic_sum(contact_sites_.size(), [&](std::size_t k) {
      const std::size_t p = contact_sites_[k];
      double e = 0.0;
      if (!lat.active[p])
        return e;
      for (std::uint32_t q : contact_sites_) {
        if (lat.body[q] == lat.body[p] || !lat.active[q])
          continue;
        const double r = std::hypot(lat.nearest_image_dx(lat.x[p] - lat.x[q]), lat.y[p] - lat.y[q]);
        if (r < range)
          e += 0.25 * lat.contact_k(p, q) * (range - r) * (range - r);
      }
      return e;
    });
  }
  cells_.build(lat, range);
  return deterministic_sum(contact_sites_.size(), [&](std::size_t k) {
    const std::size_t p = contact_sites_[k];
    double e = 0.0;
    if (!lat.active[p])
      return e;
    cells_.for_each_near(lat.x[p], lat.y[p], [&](std::uint32_t q) {
      if (lat.body[q] == lat.body[p])
        return;
      const double r = std::hypot(lat.x[p] - lat.x[q], lat.y[p] - lat.y[q]);
      if (r < range)
        e += 0.25 * lat.contact_k(p, q) * (range - r) * (range - r); // half of each pair
    });
    return e;
  });
}

} // namespace msdm
