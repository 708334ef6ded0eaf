// The absorbing layer against its purpose: a pulse launched at the free surface of a block
// that stands for a half-space leaves the block, and at most 2 % of the energy comes back into
// it after reflection (fixed boundaries without the layer keep all of it), for a pressure
// pulse (pushed normal to the surface) and a shear pulse (pushed along it).

#include "msdm/absorbing_layer.hpp"
#include "msdm/forces.hpp"
#include "msdm/integrator.hpp"

#include "support/test_materials.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <string>

namespace msdm {
namespace {

constexpr int kW = 120, kH = 60; // the block the pulse is measured in, sites

struct PulseRun {
  double energy_in_J = 0.0;   // interior energy when the pulse has been applied
  double energy_back_J = 0.0; // largest interior energy once the pulse has had time to leave
  double ratio() const { return energy_back_J / energy_in_J; }
};

// Energy of the sites (and bonds between sites) with i0 <= i < i0 + kW and j >= j0.
double interior_energy(const Lattice& lat, int i0, int j0) {
  const Body& b = lat.bodies[0];
  auto inside = [&](std::size_t s) {
    const int i = int((s - b.first_site) % std::size_t(b.nx));
    const int j = int((s - b.first_site) / std::size_t(b.nx));
    return i >= i0 && i < i0 + kW && j >= j0;
  };
  double e = 0.0;
  for (std::size_t p = 0; p < lat.size(); ++p) {
    if (!inside(p))
      continue;
    e += 0.5 * lat.mass[p] * (lat.vx[p] * lat.vx[p] + lat.vy[p] * lat.vy[p]);
    for (int slot = 0; slot < lat.nown(); ++slot) {
      const std::int32_t q = lat.neighbour[p * lat.ndir() + kSlotDirection[slot]];
      if (q == kNoSite || !inside(std::size_t(q)))
        continue;
      const std::size_t bi = lat.bond(p, slot);
      const double l = std::hypot(lat.x[q] - lat.x[p], lat.y[q] - lat.y[p]);
      const double k = lat.bond_classes[lat.bond_class[bi]].k_e_N_m;
      e += 0.5 * k * (l - lat.rest_m[bi]) * (l - lat.rest_m[bi]);
    }
  }
  return e;
}

// A block kW x kH (plus the layer, if any), fixed on its outer sides and bottom; a force wavelet
// (one sine period under a sin^2 window, no net impulse, 9 surface sites wide) at the middle
// of the top. A pulse with a net impulse has a zero-frequency part no finite layer absorbs.
PulseRun launch_pulse(bool normal, const AbsorbingLayerShape* layer, double period_l0_per_cs) {
  const int L = layer ? layer->sites : 0;
  LatticeSpec spec;
  spec.stencil = Stencil::moore;
  spec.plane = PlaneMode::strain;
  spec.l0_m = 1e-4;
  spec.t_m = 1e-4;
  spec.surface = SurfaceRule::node_based;
  BodyLayout layout;
  layout.body = {"block", kW + 2 * L, kH + L, 0, 0.0, 0.0, false};
  layout.phase.assign(layout.body.size(), 0);
  Lattice lat = build_lattice(spec, {testing::steel()}, {layout});
  const Body& b = lat.bodies[0];
  for (int j = 0; j < b.ny; ++j)
    for (int i = 0; i < b.nx; ++i)
      if (i == 0 || i == b.nx - 1 || j == 0)
        lat.fix[b.site(i, j)] = kFixXY;
  if (layer)
    add_absorbing_layer(lat, 0, *layer);

  const double c_p = lattice_p_wave_speed_m_s(lat, 0);
  const double c_s = c_p / std::sqrt(3.0); // moore, k2 = k1 / 2: lambda = mu
  const double l0 = spec.l0_m;
  const double pulse_s = period_l0_per_cs * l0 / c_s;
  const double F0 = 1e-6 * testing::steel().E_Pa * l0 * spec.t_m;
  const double dt = 0.5 * estimate_stable_step(lat, false).dt_critical_s;
  // The slowest wave (Rayleigh, about 0.92 c_s) from the middle of the surface reaches the
  // layer after kW/2 spacings; give it that and a margin, then watch for what comes back for
  // as long again.
  const double leave_s = pulse_s + 1.3 * (0.5 * kW * l0) / (0.92 * c_s);
  const double end_s = 2.0 * leave_s;
  ForceField ff(lat);
  std::vector<PointLoad> loads;
  ff.evaluate(lat, loads);
  SymplecticEuler integ(dt);
  PulseRun out;
  const int top = b.ny - 1, mid = b.nx / 2;
  int k = 0;
  for (double t = 0.0; t < end_s; t += dt, ++k) {
    loads.clear();
    if (t < pulse_s) {
      const double s = std::sin(M_PI * t / pulse_s);
      const double f = F0 * std::sin(2.0 * M_PI * t / pulse_s) * s * s;
      for (int i = mid - 4; i <= mid + 4; ++i)
        loads.push_back({b.site(i, top), normal ? 0.0 : f, normal ? -f : 0.0});
    }
    integ.step(lat, ff, loads);
    const bool sample = k % 20 == 0;
    if (t >= pulse_s && out.energy_in_J == 0.0)
      out.energy_in_J = interior_energy(lat, L, L);
    if (t >= leave_s && sample)
      out.energy_back_J = std::max(out.energy_back_J, interior_energy(lat, L, L));
  }
  return out;
}

// Two wavelets: periods of 12 and 24 l0 / c_s (S wavelengths 12 and 24 spacings, P about 21
// and 42). A finite layer absorbs long waves less well (24: about 1.8 %); shorter ones than 12
// are slowed by the lattice's own dispersion and are still inside the block when it is measured.
std::string fmt_key(bool normal, double period) {
  return std::string(normal ? "pressure" : "shear") + "_period" + std::to_string(int(period)) +
         "_back_pct";
}

TEST(AbsorbingLayer, PressureAndShearPulsesLeaveTheBlock) {
  const AbsorbingLayerShape shape;
  for (double period : {12.0, 24.0})
    for (bool normal : {true, false}) {
      const PulseRun fixed = launch_pulse(normal, nullptr, period);
      const PulseRun absorbing = launch_pulse(normal, &shape, period);
      std::printf("%s pulse, period %.0f l0/c_s: energy back into the block %.2f %% (fixed "
                  "boundaries %.1f %%)\n",
                  normal ? "pressure" : "shear", period, 100.0 * absorbing.ratio(),
                  100.0 * fixed.ratio());
      RecordProperty(fmt_key(normal, period), std::to_string(100.0 * absorbing.ratio()));
      EXPECT_LT(absorbing.ratio(), 0.02);
      EXPECT_GT(fixed.ratio(), 0.9); // the test can tell: without the layer the energy stays
    }
}

} // namespace
} // namespace msdm
