// One bond driven through load, yield, unload, reload and fracture, against the bilinear
// curve written out by hand; and the unlike-site (series half-bond) law against the thesis's
// closed-form split (model.md section 1).

#include "msdm/calibration.hpp"
#include "msdm/lattice.hpp"

#include "support/test_materials.hpp"

#include <gtest/gtest.h>

namespace msdm {
namespace {

// eps_y = 0.002, Ep = 100e6 / 0.048.
Material metal() {
  return testing::bilinear("metal", 100e9, 200e6, 300e6, 0.05, 8000);
}

LatticeSpec unit_spec(BondLawOptions law = {}) {
  LatticeSpec s;
  s.stencil = Stencil::von_neumann;
  s.l0_m = 1.0;
  s.t_m = 1.0;
  s.law = law;
  return s;
}

struct BondDriver {
  BondParams p;
  BondLawOptions opt;
  double rest, alpha = 0.0;
  std::uint8_t flags = kBondPresent;
  BondDriver(const BondParams& params, BondLawOptions o) : p(params), opt(o), rest(params.L_m) {}
  double at(double l) { return update_bond(p, opt, l, rest, alpha, flags); }
  bool broken() const { return flags & kBondBroken; }
};

// The bilinear curve of model.md for a monotone stretch to strain e.
double bilinear_force(const Material& m, double e) {
  const double ey = m.eps_y();
  return e <= ey ? m.E_Pa * e : m.sigma_y_Pa + m.Ep_Pa() * (e - ey);
}

TEST(BondLaw, LoadYieldUnloadReloadFractureFollowsBilinearCurve) {
  const Material m = metal();
  BondDriver b(make_bond_params(unit_spec(), m, m, true, false), {});
  const double tol = 1e-9 * m.sigma_T_Pa;
  // Loading through yield: exact at every point, whatever the increment.
  for (double e : {0.0005, 0.001, 0.002, 0.0035, 0.01, 0.02}) {
    EXPECT_NEAR(b.at(1.0 + e), bilinear_force(m, e), tol) << "strain " << e;
  }
  const double f_max = bilinear_force(m, 0.02);
  const double plastic = 0.02 - f_max / m.E_Pa;
  EXPECT_NEAR(b.alpha, plastic, 1e-12);
  EXPECT_NEAR(b.rest, 1.0 + plastic, 1e-12);
  // Unloading is elastic with slope E, into compression without yield (tension-only).
  for (double e : {0.015, 0.01, 0.0}) {
    EXPECT_NEAR(b.at(1.0 + e), f_max - m.E_Pa * (0.02 - e), tol) << "strain " << e;
    EXPECT_NEAR(b.alpha, plastic, 1e-12);
  }
  // Reloading: elastic up to the previous maximum, then back on the hardening line.
  EXPECT_NEAR(b.at(1.0 + 0.02), f_max, tol);
  EXPECT_NEAR(b.at(1.0 + 0.03), bilinear_force(m, 0.03), tol);
  EXPECT_FALSE(b.broken());
  // Fracture by total strain just beyond eps_f; then no force at all, even in compression.
  EXPECT_GT(b.at(1.0 + 0.0499), 0.0);
  EXPECT_FALSE(b.broken());
  EXPECT_EQ(b.at(1.0 + 0.0501), 0.0);
  EXPECT_TRUE(b.broken());
}

TEST(BondLaw, PlasticStrainCriterionBreaksWhenAccumulatedPlasticStrainReachesEpsF) {
  const Material m = metal();
  BondLawOptions opt;
  opt.fracture = FractureCriterion::plastic_strain;
  BondDriver b(make_bond_params(unit_spec(opt), m, m, true, false), opt);
  // Total strain beyond eps_f does not break it while plastic strain is below eps_f.
  const double e_total = 0.052;
  b.at(1.0 + e_total);
  EXPECT_FALSE(b.broken());
  EXPECT_LT(b.alpha, m.eps_f);
  // Plastic strain at e: e - f(e)/E; solve for the strain where it reaches eps_f.
  double lo = e_total, hi = 0.2;
  for (int k = 0; k < 100; ++k) {
    const double mid = 0.5 * (lo + hi);
    (mid - bilinear_force(m, mid) / m.E_Pa < m.eps_f ? lo : hi) = mid;
  }
  b.at(1.0 + lo - 1e-9);
  EXPECT_FALSE(b.broken());
  EXPECT_EQ(b.at(1.0 + hi + 1e-9), 0.0);
  EXPECT_TRUE(b.broken());
}

TEST(BondLaw, CompressionYieldsOnlyWithSymmetricYield) {
  const Material m = metal();
  BondDriver tension_only(make_bond_params(unit_spec(), m, m, true, false), {});
  EXPECT_NEAR(tension_only.at(1.0 - 0.01), -m.E_Pa * 0.01, 1e-6);
  EXPECT_EQ(tension_only.alpha, 0.0);
  BondLawOptions sym;
  sym.yield = YieldMode::symmetric;
  BondDriver both(make_bond_params(unit_spec(sym), m, m, true, false), sym);
  EXPECT_NEAR(both.at(1.0 - 0.01), -bilinear_force(m, 0.01), 1e-6);
  EXPECT_GT(both.alpha, 0.0);
  EXPECT_LT(both.rest, 1.0);
  EXPECT_FALSE(both.broken()); // compression never breaks a bond
}

TEST(BondLaw, ThesisUpdateMovesRestLengthByWholeExcess) {
  const Material m = metal();
  BondLawOptions opt;
  opt.plasticity = Plasticity::thesis;
  BondDriver b(make_bond_params(unit_spec(opt), m, m, true, false), opt);
  const double ey = m.eps_y();
  const double f = b.at(1.0 + ey + 0.001);
  // The excess 0.001 goes into the rest length; the force falls back to the yield force.
  EXPECT_NEAR(b.rest, 1.0 + 0.001, 1e-12);
  EXPECT_NEAR(f, m.sigma_y_Pa, 1e-3);
  // The yield window grew by Ep/Ee times the excess.
  const double window = ey + m.Ep_Pa() / m.E_Pa * 0.001;
  EXPECT_NEAR(b.at(1.0 + 0.001 + window - 1e-7), m.E_Pa * (window - 1e-7), 1e-2);
  EXPECT_NEAR(b.rest, 1.0 + 0.001, 1e-12);
}

TEST(BondLaw, DiagonalBondYieldsAtTheSameStrain) {
  const Material m = metal();
  LatticeSpec spec = unit_spec();
  spec.stencil = Stencil::moore;
  const BondParams p = make_bond_params(spec, m, m, true, true);
  EXPECT_DOUBLE_EQ(p.L_m, std::sqrt(2.0));
  BondDriver b(p, {});
  const double k = p.k_e_N_m;
  EXPECT_NEAR(b.at(p.L_m * (1 + 0.5 * m.eps_y())), k * 0.5 * m.eps_y() * p.L_m, 1e-3);
  EXPECT_EQ(b.alpha, 0.0);
  b.at(p.L_m * (1 + 2 * m.eps_y()));
  EXPECT_GT(b.alpha, 0.0);
}

// Unlike-site bond of model.md eq. 2.10-2.12 with l0 = t = 1: ceramic half c elastic, metal
// half m elastoplastic.
struct UnlikePair {
  Material c, m;
  UnlikePair() {
    c.name = "ceramic";
    c.E_Pa = 400e9;
    c.eps_f = 0.01;
    c.brittle = true;
    c.sigma_y_Pa = c.E_Pa * c.eps_f;
    c.rho_kg_m3 = 3000;
    m = metal();
  }
};

TEST(UnlikeBondLaw, ElasticBranchSplitsStretchLikeSeriesSprings) {
  UnlikePair u;
  const BondParams p = make_bond_params(unit_spec(), u.c, u.m, false, false);
  EXPECT_TRUE(p.unlike);
  const double Ec = u.c.E_Pa, Em = u.m.E_Pa;
  EXPECT_NEAR(p.k_e_N_m, 2 * Ec * Em / (Ec + Em), 1e-3); // section 6.2.2
  BondDriver b(p, {});
  const double dl = 0.001; // metal half strain 2 dl_m = 0.0016 < eps_y
  const double f = b.at(1.0 + dl);
  const double dl_c = dl / (1 + Ec / Em), dl_m = dl / (1 + Em / Ec);
  EXPECT_NEAR(f / (2 * Ec), dl_c, 1e-15);
  EXPECT_NEAR(f / (2 * Em), dl_m, 1e-15);
  EXPECT_EQ(b.alpha, 0.0);
}

TEST(UnlikeBondLaw, PlasticBranchMatchesClosedForm) {
  UnlikePair u;
  const BondParams p = make_bond_params(unit_spec(), u.c, u.m, false, false);
  BondDriver b(p, {});
  const double Ec = u.c.E_Pa, Eme = u.m.E_Pa, Emp = u.m.Ep_Pa();
  const double dl_my = 0.5 * u.m.eps_y(); // the metal half's yield stretch
  for (double dl : {0.002, 0.004, 0.008}) {
    const double f = b.at(1.0 + dl);
    const double dl_c = (dl - (1 - Eme / Emp) * dl_my) / (1 + Ec / Emp);
    EXPECT_NEAR(f, 2 * Ec * dl_c, 1e-6 * f) << "dl " << dl;
  }
  EXPECT_GT(b.alpha, 0.0);
  // Unloading is elastic with the series stiffness.
  const double f_top = b.at(1.0 + 0.008);
  EXPECT_NEAR(b.at(1.0 + 0.007), f_top - p.k_e_N_m * 0.001, 1e-6 * f_top);
}

TEST(UnlikeBondLaw, BreaksOnWhicheverHalfFailsFirstOrOnInterfaceStrength) {
  UnlikePair u;
  // Metal half fails: its total half-bond strain 2 dl_m reaches eps_f = 0.05.
  BondDriver b(make_bond_params(unit_spec(), u.c, u.m, false, false), {});
  b.at(1.0 + 0.0245);
  EXPECT_FALSE(b.broken());
  b.at(1.0 + 0.0255);
  EXPECT_TRUE(b.broken());
  // Ceramic half fails first when it is the weaker: eps_cf small.
  UnlikePair weak;
  weak.c.eps_f = 0.0004; // 2 dl_c = 0.0004 at f = 0.0002 * 2 Ec = 160 MPa < sigma_y
  BondDriver c(make_bond_params(unit_spec(), weak.c, weak.m, false, false), {});
  const double dl_break = 0.0002 * (1 + weak.c.E_Pa / weak.m.E_Pa);
  c.at(1.0 + 0.99 * dl_break);
  EXPECT_FALSE(c.broken());
  c.at(1.0 + 1.01 * dl_break);
  EXPECT_TRUE(c.broken());
  // Interface strength.
  BondParams p = make_bond_params(unit_spec(), u.c, u.m, false, false);
  p.f_interface_N = 50e6;
  BondDriver i(p, {});
  i.at(1.0 + 0.9 * 50e6 / p.k_e_N_m);
  EXPECT_FALSE(i.broken());
  i.at(1.0 + 1.1 * 50e6 / p.k_e_N_m);
  EXPECT_TRUE(i.broken());
}

TEST(UnlikeBondLaw, InterfaceStrengthOfTheCaseBecomesAForceOfCTLSigmaI) {
  UnlikePair u;
  LatticeSpec spec = unit_spec();
  spec.stencil = Stencil::moore; // has diagonal bonds
  EXPECT_EQ(make_bond_params(spec, u.c, u.m, false, false).f_interface_N, kNever);
  spec.interface_strength_Pa = 120e6;
  const StencilCalibration cal = calibration(spec.stencil, spec.plane);
  const BondParams near = make_bond_params(spec, u.c, u.m, false, false);
  EXPECT_NEAR(near.f_interface_N, cal.nearest * spec.t_m * spec.l0_m * 120e6, 1e-6);
  const BondParams diag = make_bond_params(spec, u.c, u.m, false, true);
  EXPECT_NEAR(diag.f_interface_N, cal.diagonal * spec.t_m * std::sqrt(2.0) * spec.l0_m * 120e6,
              1e-6);
  // Like bonds never get an interface criterion.
  EXPECT_EQ(make_bond_params(spec, u.m, u.m, true, false).f_interface_N, kNever);
  // Breaks between 0.99 and 1.01 of that force (elastic branch: f = k_e dl).
  BondDriver b(near, {});
  b.at(1.0 + 0.99 * near.f_interface_N / near.k_e_N_m);
  EXPECT_FALSE(b.broken());
  b.at(1.0 + 1.01 * near.f_interface_N / near.k_e_N_m);
  EXPECT_TRUE(b.broken());
}

} // namespace
} // namespace msdm
