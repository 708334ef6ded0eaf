#include "msdm/lattice.hpp"

#include <cmath>
#include <stdexcept>

namespace msdm {

std::string_view to_string(SurfaceRule r) {
  return r == SurfaceRule::node_based ? "node_based" : "uniform";
}

std::size_t Lattice::bond_index(std::size_t site, int dir) const {
  if (kOwns[dir])
    return bond(site, kOwnedSlot[dir]);
  const std::int32_t q = neighbour[site * ndir() + dir];
  return bond(std::size_t(q), kOwnedSlot[dir]);
}

double Lattice::seam_shift_x(std::size_t p, int dir) const {
  const Body& b = bodies[body[p]];
  if (!b.periodic_x)
    return 0.0;
  const int i = int((p - b.first_site) % std::size_t(b.nx)) + kDirections[dir].di;
  return i < 0 ? -period_x_m : i >= b.nx ? period_x_m : 0.0;
}

namespace {

// The isotropic hardening modulus that gives the loading tangent k_p after yield.
double hardening_modulus(double k_e, double k_p) {
  return k_e * k_p / (k_e - k_p);
}

} // namespace

double nearest_stiffness(const LatticeSpec& spec, const Material& a, const Material& b) {
  const double c = calibration(spec.stencil, spec.plane).nearest;
  const double E = 2.0 * a.E_Pa * b.E_Pa / (a.E_Pa + b.E_Pa);
  return c * E * spec.t_m;
}

BondParams make_bond_params(const LatticeSpec& spec, const Material& a, const Material& b,
                            bool same_phase, bool diagonal) {
  const StencilCalibration cal = calibration(spec.stencil, spec.plane);
  const double c = diagonal ? cal.diagonal : cal.nearest;
  const double t = spec.t_m;
  BondParams p;
  p.L_m = diagonal ? std::sqrt(2.0) * spec.l0_m : spec.l0_m;

  if (same_phase) {
    p.k_e_N_m = c * a.E_Pa * t;
    p.k_p_N_m = c * a.Ep_Pa() * t;
    p.eps_f = a.eps_f;
    if (!a.brittle) {
      p.f_y0_N = p.k_e_N_m * a.eps_y() * p.L_m;
      p.H_N_m = hardening_modulus(p.k_e_N_m, p.k_p_N_m);
      p.thesis_hardening = p.k_p_N_m / p.k_e_N_m;
      p.inv_ke_plus_H = 1.0 / (p.k_e_N_m + p.H_N_m);
    }
    return p;
  }

  // Unlike bond: the half of the phase that yields later (or never) stays elastic; the
  // other half is elastoplastic. Each half has length L/2, hence twice the stiffness.
  const bool a_is_c = a.brittle || (!b.brittle && a.sigma_y_Pa >= b.sigma_y_Pa);
  const Material& mc = a_is_c ? a : b;
  const Material& mm = a_is_c ? b : a;
  p.unlike = true;
  p.k_c_N_m = 2.0 * c * mc.E_Pa * t;
  const double k_m = 2.0 * c * mm.E_Pa * t;
  p.k_e_N_m = p.k_c_N_m * k_m / (p.k_c_N_m + k_m);
  p.eps_cf = mc.eps_f;
  p.eps_f = mm.eps_f;
  if (spec.interface_strength_Pa != kNever)
    p.f_interface_N = c * t * p.L_m * spec.interface_strength_Pa;
  if (!mm.brittle) {
    const double k_mp = 2.0 * c * mm.Ep_Pa() * t;
    p.f_y0_N = k_m * mm.eps_y() * 0.5 * p.L_m;
    p.H_N_m = hardening_modulus(k_m, k_mp);
    p.k_p_N_m = p.k_c_N_m * k_mp / (p.k_c_N_m + k_mp);
    p.thesis_hardening = p.k_p_N_m / p.k_e_N_m;
    p.inv_ke_plus_H = 1.0 / (p.k_e_N_m + p.H_N_m);
  }
  return p;
}

namespace {
// A bond that stands for half as much material: every stiffness and force halved, strains and
// lengths kept, so it yields and breaks at the same strains as a whole one.
BondParams halved(BondParams p) {
  p.k_e_N_m *= 0.5;
  p.k_p_N_m *= 0.5;
  p.H_N_m *= 0.5;
  p.k_c_N_m *= 0.5;
  if (p.inv_ke_plus_H != 0.0)
    p.inv_ke_plus_H *= 2.0;
  if (p.f_y0_N != kNever)
    p.f_y0_N *= 0.5;
  if (p.f_interface_N != kNever)
    p.f_interface_N *= 0.5;
  return p;
}
} // namespace

Lattice build_lattice(const LatticeSpec& spec, std::vector<Material> phases,
                      const std::vector<BodyLayout>& layouts) {
  if (phases.empty() || phases.size() > 255)
    throw std::invalid_argument("build_lattice: 1 to 255 phases");
  Lattice lat;
  lat.spec = spec;
  lat.phases = std::move(phases);
  const std::size_t nph = lat.phases.size();

  std::size_t n = 0;
  int periodic_bodies = 0;
  for (const BodyLayout& bl : layouts) {
    if (bl.phase.size() != bl.body.size())
      throw std::invalid_argument("build_lattice: phase map does not match body " + bl.body.name);
    if (bl.body.periodic_x && (++periodic_bodies > 1 || bl.body.nx < 3))
      throw std::invalid_argument("build_lattice: one periodic body of at least 3 columns");
    Body b = bl.body;
    b.first_site = n;
    lat.bodies.push_back(b);
    n += b.size();
  }
  const int ndir = lat.ndir();
  const int nown = lat.nown();
  lat.X.resize(n);
  lat.Y.resize(n);
  lat.phase.resize(n);
  lat.body.resize(n);
  lat.fix.assign(n, 0);
  lat.active.assign(n, 1);
  lat.mass.resize(n);
  lat.neighbour.assign(n * ndir, kNoSite);
  const double cell_volume = spec.l0_m * spec.l0_m * spec.t_m;

  for (std::size_t bi = 0; bi < lat.bodies.size(); ++bi) {
    const Body& b = lat.bodies[bi];
    for (int j = 0; j < b.ny; ++j)
      for (int i = 0; i < b.nx; ++i) {
        const std::size_t s = b.site(i, j);
        lat.X[s] = (i + b.i0) * spec.l0_m;
        lat.Y[s] = (j + b.j0) * spec.l0_m;
        lat.phase[s] = layouts[bi].phase[std::size_t(j) * b.nx + i];
        if (lat.phase[s] >= nph)
          throw std::invalid_argument("build_lattice: phase index out of range");
        lat.body[s] = std::uint8_t(bi);
        if (b.periodic_x)
          lat.period_x_m = b.nx * spec.l0_m;
        // node_based: the site's share of the cells around it (1, 1/2 on an edge, 1/4 at a
        // corner).
        double share = 1.0;
        if (spec.surface == SurfaceRule::node_based) {
          if (b.nx > 1 && !b.periodic_x && (i == 0 || i + 1 == b.nx))
            share *= 0.5;
          if (b.ny > 1 && (j == 0 || j + 1 == b.ny))
            share *= 0.5;
        }
        lat.mass[s] = share * lat.phases[lat.phase[s]].rho_kg_m3 * cell_volume * spec.mass_scale;
        for (int d = 0; d < ndir; ++d) {
          int qi = i + kDirections[d].di;
          const int qj = j + kDirections[d].dj;
          if (b.periodic_x)
            qi = (qi + b.nx) % b.nx;
          if (qi >= 0 && qi < b.nx && qj >= 0 && qj < b.ny)
            lat.neighbour[s * ndir + d] = std::int32_t(b.site(qi, qj));
        }
      }
  }
  lat.x = lat.X;
  lat.y = lat.Y;
  lat.vx.assign(n, 0.0);
  lat.vy.assign(n, 0.0);
  lat.fx.assign(n, 0.0);
  lat.fy.assign(n, 0.0);

  // Bond classes: one per (phase a, phase b, nearest/diagonal, along an edge or not).
  std::vector<int> class_of(nph * nph * 4, -1);
  lat.bond_class.assign(n * nown, 0);
  lat.bond_flags.assign(n * nown, 0);
  lat.rest_m.assign(n * nown, 0.0);
  lat.alpha_m.assign(n * nown, 0.0);
  lat.coef.assign(n * nown, 0.0);
  for (std::size_t s = 0; s < n; ++s)
    for (int slot = 0; slot < nown; ++slot) {
      const int d = kSlotDirection[slot];
      const std::int32_t q = lat.neighbour[s * ndir + d];
      if (q == kNoSite)
        continue;
      const bool diag = kDirections[d].diagonal;
      // Along an edge of its body: a horizontal bond in the bottom or top row, a vertical one
      // in the first or last column (both ends on that edge).
      bool edge = false;
      if (spec.surface == SurfaceRule::node_based && !diag) {
        const Body& b = lat.bodies[lat.body[s]];
        const std::size_t local = s - b.first_site;
        const int i = int(local % std::size_t(b.nx)), j = int(local / std::size_t(b.nx));
        edge = kDirections[d].dj == 0 ? (j == 0 || j + 1 == b.ny)
                                      : !b.periodic_x && (i == 0 || i + 1 == b.nx);
      }
      const std::size_t key =
          ((lat.phase[s] * nph + lat.phase[q]) * 2 + (diag ? 1 : 0)) * 2 + (edge ? 1 : 0);
      if (class_of[key] < 0) {
        class_of[key] = int(lat.bond_classes.size());
        const BondParams p =
            make_bond_params(spec, lat.phases[lat.phase[s]], lat.phases[lat.phase[q]],
                             lat.phase[s] == lat.phase[q], diag);
        lat.bond_classes.push_back(edge ? halved(p) : p);
      }
      const std::size_t bi = lat.bond(s, slot);
      lat.bond_class[bi] = std::uint8_t(class_of[key]);
      const double shift = lat.seam_shift_x(s, d);
      lat.bond_flags[bi] = shift != 0.0 ? kBondPresent | kBondSeam : kBondPresent;
      lat.rest_m[bi] = lat.bond_classes[class_of[key]].L_m;
      if (shift != 0.0)
        lat.seam.push_back({bi, s, std::size_t(q), shift});
    }
  lat.seam_coef.assign(lat.seam.size(), 0.0);
  if (lat.bond_classes.size() > 255)
    throw std::invalid_argument("build_lattice: too many bond classes");

  lat.contact_k_N_m.resize(nph * nph);
  for (std::size_t a = 0; a < nph; ++a)
    for (std::size_t b = 0; b < nph; ++b)
      lat.contact_k_N_m[a * nph + b] = nearest_stiffness(spec, lat.phases[a], lat.phases[b]);
  return lat;
}

double bytes_per_site(const Lattice& lat) {
  const double n = double(lat.size());
  if (n == 0)
    return 0.0;
  auto bytes = [](const auto& v) { return double(v.capacity() * sizeof(v[0])); };
  const double total = bytes(lat.X) + bytes(lat.Y) + bytes(lat.x) + bytes(lat.y) + bytes(lat.vx) +
                       bytes(lat.vy) + bytes(lat.fx) + bytes(lat.fy) + bytes(lat.mass) +
                       bytes(lat.phase) + bytes(lat.fix) + bytes(lat.body) + bytes(lat.active) +
                       bytes(lat.neighbour) + bytes(lat.bond_class) + bytes(lat.bond_flags) +
                       bytes(lat.rest_m) + bytes(lat.alpha_m) + bytes(lat.coef) +
                       bytes(lat.damping_1_s);
  return total / n;
}

} // namespace msdm
