#include "msdm/wear.hpp"

#include <cmath>

namespace msdm {

namespace {
bool live_link(const Lattice& lat, std::size_t p, int d, std::size_t& q) {
  const std::int32_t n = lat.neighbour[p * lat.ndir() + d];
  if (n == kNoSite || !lat.active[std::size_t(n)])
    return false;
  q = std::size_t(n);
  return bond_is_live(lat.bond_flags[lat.bond_index(p, d)]);
}
} // namespace

std::vector<std::int32_t> label_components(const Lattice& lat, std::size_t b, std::size_t& count) {
  const Body& body = lat.bodies[b];
  const std::size_t first = body.first_site, n = body.size();
  std::vector<std::int32_t> label(n, -1);
  std::vector<std::size_t> stack;
  count = 0;
  const int ndir = lat.ndir();
  for (std::size_t k = 0; k < n; ++k) {
    if (label[k] >= 0 || !lat.active[first + k])
      continue;
    const std::int32_t id = std::int32_t(count++);
    label[k] = id;
    stack.assign(1, first + k);
    while (!stack.empty()) {
      const std::size_t p = stack.back();
      stack.pop_back();
      for (int d = 0; d < ndir; ++d) {
        std::size_t q;
        if (live_link(lat, p, d, q) && label[q - first] < 0) {
          label[q - first] = id;
          stack.push_back(q);
        }
      }
    }
  }
  return label;
}

std::vector<std::size_t> detached_from_anchors(const Lattice& lat, std::size_t b) {
  std::size_t count = 0;
  const std::vector<std::int32_t> label = label_components(lat, b, count);
  const Body& body = lat.bodies[b];
  std::vector<std::uint8_t> anchored(count, 0);
  for (std::size_t k = 0; k < label.size(); ++k)
    if (label[k] >= 0 && lat.fix[body.first_site + k])
      anchored[std::size_t(label[k])] = 1;
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < label.size(); ++k)
    if (label[k] >= 0 && !anchored[std::size_t(label[k])])
      out.push_back(body.first_site + k);
  return out;
}

std::vector<std::size_t> isolated_sites(const Lattice& lat, std::size_t b) {
  const Body& body = lat.bodies[b];
  std::vector<std::size_t> out;
  for (std::size_t p = body.first_site; p < body.first_site + body.size(); ++p) {
    if (!lat.active[p] || lat.fix[p])
      continue;
    bool any = false;
    for (int d = 0; d < lat.ndir() && !any; ++d) {
      std::size_t q;
      any = live_link(lat, p, d, q);
    }
    if (!any)
      out.push_back(p);
  }
  return out;
}

void remove_sites(Lattice& lat, const std::vector<std::size_t>& sites) {
  const int ndir = lat.ndir();
  for (std::size_t p : sites) {
    for (int d = 0; d < ndir; ++d)
      if (lat.neighbour[p * ndir + d] != kNoSite) {
        const std::size_t bi = lat.bond_index(p, d);
        if (bond_is_live(lat.bond_flags[bi]))
          lat.bond_flags[bi] |= kBondBroken | kBondRemoved;
        lat.coef[bi] = 0.0;
      }
    lat.active[p] = 0;
    lat.fix[p] = kFixXY;
    lat.vx[p] = lat.vy[p] = 0.0;
  }
}

double worn_surface_y(const Lattice& lat, std::size_t b, int i_first, int i_last, double x_m,
                      double half_width_m) {
  const Body& body = lat.bodies[b];
  const double l0 = lat.spec.l0_m;
  double sum = 0.0;
  int n = 0;
  int nearest = i_first;
  double nearest_d = INFINITY;
  auto column_top = [&](int i) {
    for (int j = body.ny - 1; j > 0; --j)
      if (lat.active[body.site(i, j)])
        return lat.Y[body.site(i, j)];
    return lat.Y[body.site(i, 0)];
  };
  for (int i = i_first; i <= i_last; ++i) {
    // Periodic: the nearest image (lat.period_x_m is that body's period).
    const double dx = (i + body.i0) * l0 - x_m;
    const double d = std::abs(body.periodic_x ? lat.nearest_image_dx(dx) : dx);
    if (d < nearest_d) {
      nearest_d = d;
      nearest = i;
    }
    if (d <= half_width_m) {
      sum += column_top(i);
      ++n;
    }
  }
  return n > 0 ? sum / double(n) : column_top(nearest);
}

} // namespace msdm
