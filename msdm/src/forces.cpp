#include "msdm/forces.hpp"

#include "msdm/parallel.hpp"

#include <algorithm>
#include <cmath>

namespace msdm {

void CellList::build(const Lattice& lat, double cell_m) {
  sites_.clear();
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  const std::size_t n = lat.size();
  for (std::size_t s = 0; s < n; ++s) {
    if (!lat.bodies[lat.body[s]].contact)
      continue;
    xmin = std::min(xmin, lat.x[s]);
    xmax = std::max(xmax, lat.x[s]);
    ymin = std::min(ymin, lat.y[s]);
    ymax = std::max(ymax, lat.y[s]);
    sites_.push_back(std::uint32_t(s));
  }
  if (sites_.empty())
    return;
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
    const int ci = std::min(nx_ - 1, int((lat.x[s] - x0_) / h_));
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

ForceField::ForceField(const Lattice& lat, BondKernel kernel) : kernel_(kernel), classes_(lat) {
  std::size_t contact_bodies = 0;
  for (const Body& b : lat.bodies)
    contact_bodies += b.contact ? 1 : 0;
  contact_ = contact_bodies >= 2;
  if (contact_)
    for (std::size_t s = 0; s < lat.size(); ++s)
      if (lat.bodies[lat.body[s]].contact)
        contact_sites_.push_back(std::uint32_t(s));
}

ForceStats ForceField::evaluate(Lattice& lat, const std::vector<PointLoad>& loads) {
  ForceStats stats;
  stats.newly_broken =
      kernel_ == BondKernel::fast ? update_bonds_fast(lat, classes_) : update_bonds_reference(lat);

  if (contact_) {
    const double range = lat.spec.l0_m;
    cells_.build(lat, range);
    std::vector<std::uint32_t> touching(contact_sites_.size(), 0);
    parallel_for(contact_sites_.size(), [&](std::size_t k) {
      const std::size_t p = contact_sites_[k];
      double cx = 0.0, cy = 0.0;
      std::uint32_t count = 0;
      cells_.for_each_near(lat.x[p], lat.y[p], [&](std::uint32_t q) {
        if (lat.body[q] == lat.body[p])
          return;
        const double dx = lat.x[p] - lat.x[q];
        const double dy = lat.y[p] - lat.y[q];
        const double r2 = dx * dx + dy * dy;
        if (r2 >= range * range)
          return;
        const double r = std::sqrt(r2);
        const double f = lat.contact_k(p, q) * (range - r); // repulsive only
        cx += f * dx / r;
        cy += f * dy / r;
        ++count;
      });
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
  return stats;
}

double bond_energy(const Lattice& lat) {
  const int nown = lat.nown();
  const int ndir = lat.ndir();
  return deterministic_sum(lat.size(), [&](std::size_t p) {
    double e = 0.0;
    for (int slot = 0; slot < nown; ++slot) {
      const std::size_t b = lat.bond(p, slot);
      if (lat.bond_flags[b] != kBondLive)
        continue;
      const std::size_t q = std::size_t(lat.neighbour[p * ndir + kSlotDirection[slot]]);
      const double l = std::hypot(lat.x[q] - lat.x[p], lat.y[q] - lat.y[p]);
      const double u = l - lat.rest_m[b];
      e += 0.5 * lat.bond_classes[lat.bond_class[b]].k_e_N_m * u * u;
    }
    return e;
  });
}

double ForceField::contact_energy(const Lattice& lat) {
  if (!contact_)
    return 0.0;
  const double range = lat.spec.l0_m;
  cells_.build(lat, range);
  return deterministic_sum(contact_sites_.size(), [&](std::size_t k) {
    const std::size_t p = contact_sites_[k];
    double e = 0.0;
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

double kinetic_energy(const Lattice& lat) {
  return deterministic_sum(lat.size(), [&](std::size_t p) {
    return 0.5 * lat.mass[p] * (lat.vx[p] * lat.vx[p] + lat.vy[p] * lat.vy[p]);
  });
}

} // namespace msdm
