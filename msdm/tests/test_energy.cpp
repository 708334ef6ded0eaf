// Time integration: energy conservation of undamped symplectic Euler at half the stable step,
// the stable-step bound against the true highest frequency, and refusal of too large a step.

#include "msdm/input_error.hpp"
#include "msdm/integrator.hpp"

#include "support/leapfrog_energy.hpp"
#include "support/test_materials.hpp"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

namespace msdm {
namespace {

using testing::steel;

Lattice clamped_square(Stencil st, int n) {
  LatticeSpec spec;
  spec.stencil = st;
  spec.l0_m = 1e-5;
  spec.t_m = 1e-5;
  BodyLayout layout;
  layout.body = {"plate", n, n, 0, 0.0, 0.0, false};
  layout.phase.assign(std::size_t(n) * n, 0);
  Lattice lat = build_lattice(spec, {steel()}, {layout});
  const Body& b = lat.bodies[0];
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      if (i == 0 || j == 0 || i == n - 1 || j == n - 1)
        lat.fix[b.site(i, j)] = kFixXY;
  return lat;
}

TEST(Energy, UndampedRunAtHalfStableStepConservesEnergy) {
  Lattice lat = clamped_square(Stencil::moore, 30);
  const double L = 29 * lat.spec.l0_m;
  // Two low modes plus a little of everything (a site-wise pattern), all elastic.
  for (std::size_t s = 0; s < lat.size(); ++s) {
    if (lat.fix[s])
      continue;
    const double a = 1e-4 * lat.spec.l0_m;
    lat.x[s] += a * std::sin(M_PI * lat.X[s] / L) * std::sin(2 * M_PI * lat.Y[s] / L);
    lat.y[s] += a * std::sin(M_PI * lat.X[s] / L) * std::sin(M_PI * lat.Y[s] / L) +
                0.1 * a * (double((s * 7919) % 13) - 6.0) / 6.0;
  }
  ForceField ff(lat);
  ff.evaluate(lat, {});
  const StableStep limit = estimate_stable_step(lat, false);
  SymplecticEuler integ(0.5 * limit.dt_critical_s);
  auto step_energy = [&]() { return testing::leapfrog_step_energy(lat, ff, integ); };
  const double e0 = step_energy();
  double worst = 0.0, max_ke = 0.0;
  for (int k = 1; k < 10000; ++k) {
    worst = std::max(worst, std::abs(step_energy() - e0) / e0);
    max_ke = std::max(max_ke, kinetic_energy(lat));
  }
  std::printf("energy: largest relative deviation over 10^4 steps at 0.5 dt_c: %.3e\n", worst);
  RecordProperty("max_relative_energy_deviation", std::to_string(worst));
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(max_ke, 0.3 * e0); // the run really oscillated
}

// Highest eigenvalue of M^-1 K by power iteration on finite differences of the force.
double power_iteration_omega_max(Lattice lat) {
  ForceField ff(lat);
  ff.evaluate(lat, {});
  const std::vector<double> f0x = lat.fx, f0y = lat.fy;
  std::vector<double> vx(lat.size()), vy(lat.size());
  for (std::size_t s = 0; s < lat.size(); ++s) {
    vx[s] = lat.fix[s] ? 0.0 : std::sin(1.3 * double(s) + 0.2);
    vy[s] = lat.fix[s] ? 0.0 : std::cos(0.7 * double(s));
  }
  const double h = 1e-9 * lat.spec.l0_m;
  double lambda = 0.0;
  for (int it = 0; it < 2000; ++it) {
    double norm = 0.0;
    for (std::size_t s = 0; s < lat.size(); ++s)
      norm = std::max({norm, std::abs(vx[s]), std::abs(vy[s])});
    Lattice probe = lat;
    for (std::size_t s = 0; s < lat.size(); ++s) {
      probe.x[s] += h * vx[s] / norm;
      probe.y[s] += h * vy[s] / norm;
    }
    ForceField pf(probe);
    pf.evaluate(probe, {});
    double num = 0.0, den = 0.0;
    for (std::size_t s = 0; s < lat.size(); ++s) {
      const double ax = lat.fix[s] ? 0.0 : -(probe.fx[s] - f0x[s]) / h / lat.mass[s];
      const double ay = lat.fix[s] ? 0.0 : -(probe.fy[s] - f0y[s]) / h / lat.mass[s];
      num += ax * vx[s] / norm + ay * vy[s] / norm;
      den += (vx[s] * vx[s] + vy[s] * vy[s]) / (norm * norm);
      vx[s] = ax;
      vy[s] = ay;
    }
    lambda = num / den;
  }
  return std::sqrt(lambda);
}

TEST(StableStep, GershgorinBoundsTheHighestFrequencyTightly) {
  for (Stencil st : {Stencil::moore, Stencil::von_neumann}) {
    const Lattice lat = clamped_square(st, 12);
    const double bound = estimate_stable_step(lat, false).omega_max_rad_s;
    const double omega = power_iteration_omega_max(lat);
    EXPECT_GE(bound, omega * (1 - 1e-6)) << to_string(st);
    EXPECT_LE(bound, 1.5 * omega) << to_string(st);
  }
}

TEST(StableStep, StepAboveLimitIsRefused) {
  const Lattice lat = clamped_square(Stencil::moore, 8);
  const StableStep limit = estimate_stable_step(lat, false);
  EXPECT_NO_THROW(check_time_step(0.99 * limit.dt_critical_s, limit, {"case.toml", 3}, "dt_s"));
  try {
    check_time_step(1.01 * limit.dt_critical_s, limit, {"case.toml", 3}, "dt_s");
    FAIL() << "accepted a step above the stable limit";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("case.toml:3: key 'dt_s'"), std::string::npos);
  }
  EXPECT_THROW(check_time_step(0.0, limit, {}, "dt_s"), InputError);
}

TEST(StableStep, RunAboveTrueLimitBlowsUp) {
  // A 1D chain along x (von Neumann rows of one site do nothing in y): beyond 2/omega the
  // highest mode grows, which is why the limit is enforced.
  Lattice lat = clamped_square(Stencil::von_neumann, 16);
  const double omega = power_iteration_omega_max(lat);
  for (std::size_t s = 0; s < lat.size(); ++s)
    if (!lat.fix[s])
      lat.x[s] += 1e-9 * lat.spec.l0_m * ((s % 2) ? 1.0 : -1.0);
  ForceField ff(lat);
  ff.evaluate(lat, {});
  SymplecticEuler integ(1.05 * 2.0 / omega);
  const double e0 = bond_energy(lat);
  for (int k = 0; k < 2000; ++k)
    integ.step(lat, ff, {});
  EXPECT_GT(bond_energy(lat), 1e6 * e0);
}

} // namespace
} // namespace msdm
