#include "msdm/strain.hpp"

#include "msdm/parallel.hpp"

#include <cmath>
#include <limits>

namespace msdm {

SiteStrain site_volumetric_strain(const Lattice& lat) {
  const std::size_t n = lat.size();
  const int ndir = lat.ndir();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SiteStrain out;
  out.tr_eps.assign(n, nan);
  out.det_F_minus_1.assign(n, nan);
  parallel_for(n, [&](std::size_t p) {
    // A = sum u X^T with u = x - X (the displacement difference, so that no cancellation
    // spoils small strains), B = sum X X^T; then grad u = A B^-1 and F = I + grad u.
    double a11 = 0, a12 = 0, a21 = 0, a22 = 0, b11 = 0, b12 = 0, b22 = 0;
    for (int d = 0; d < ndir; ++d) {
      const std::int32_t q = lat.neighbour[p * ndir + d];
      if (q == kNoSite || !bond_is_live(lat.bond_flags[lat.bond_index(p, d)]))
        continue;
      const double Xx = (lat.X[q] + lat.seam_shift_x(p, d)) - lat.X[p], Xy = lat.Y[q] - lat.Y[p];
      const double xx = (lat.x[q] - lat.X[q]) - (lat.x[p] - lat.X[p]);
      const double xy = (lat.y[q] - lat.Y[q]) - (lat.y[p] - lat.Y[p]);
      a11 += xx * Xx;
      a12 += xx * Xy;
      a21 += xy * Xx;
      a22 += xy * Xy;
      b11 += Xx * Xx;
      b12 += Xx * Xy;
      b22 += Xy * Xy;
    }
    const double det_b = b11 * b22 - b12 * b12;
    if (!(det_b > 1e-12 * (b11 * b22)) || b11 * b22 == 0.0)
      return;
    const double i11 = b22 / det_b, i12 = -b12 / det_b, i22 = b11 / det_b;
    const double g11 = a11 * i11 + a12 * i12;
    const double g12 = a11 * i12 + a12 * i22;
    const double g21 = a21 * i11 + a22 * i12;
    const double g22 = a21 * i12 + a22 * i22;
    out.tr_eps[p] = g11 + g22;
    // det F - 1 without cancellation: (1+a)(1+d) - bc - 1 = a + d + ad - bc.
    out.det_F_minus_1[p] = g11 + g22 + g11 * g22 - g12 * g21;
  });
  return out;
}

CellStrain cell_volumetric_strain(const Lattice& lat) {
  CellStrain out;
  for (const Body& b : lat.bodies)
    for (int j = 0; j + 1 < b.ny; ++j)
      for (int i = 0; i + 1 < b.nx; ++i)
        out.corners.push_back(
            {b.site(i, j), b.site(i + 1, j), b.site(i + 1, j + 1), b.site(i, j + 1)});
  out.area_change.resize(out.corners.size());
  parallel_for(out.corners.size(), [&](std::size_t c) {
    const auto& k = out.corners[c];
    // Shoelace formula on displacements relative to corner 0 keeps precision for tiny strains.
    auto area = [&](const std::vector<double>& px, const std::vector<double>& py) {
      double s = 0.0;
      for (int e = 0; e < 4; ++e) {
        const std::size_t u = k[e], v = k[(e + 1) % 4];
        s += (px[u] - px[k[0]]) * (py[v] - py[k[0]]) - (px[v] - px[k[0]]) * (py[u] - py[k[0]]);
      }
      return 0.5 * s;
    };
    // A square with a failed or cut edge is no longer a piece of continuum: no area strain.
    const bool intact = lat.bond_flags[lat.bond_index(k[0], 0)] == kBondLive &&
                        lat.bond_flags[lat.bond_index(k[1], 2)] == kBondLive &&
                        lat.bond_flags[lat.bond_index(k[3], 0)] == kBondLive &&
                        lat.bond_flags[lat.bond_index(k[0], 2)] == kBondLive;
    const double a0 = area(lat.X, lat.Y);
    out.area_change[c] =
        intact ? area(lat.x, lat.y) / a0 - 1.0 : std::numeric_limits<double>::quiet_NaN();
  });
  return out;
}

} // namespace msdm
