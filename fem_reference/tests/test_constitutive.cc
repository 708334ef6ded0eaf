// The FEM's material point (a single element under homogeneous strain): J2 with linear
// isotropic hardening reproduces the bilinear curve and elastic unloading exactly, and the
// consistent tangent is the derivative of the stress update.

#include "msdm_fem/constitutive.hpp"

#include <gtest/gtest.h>

namespace msdm::fem {
namespace {

const double E = 200e9, nu = 0.3, sy = 400e6, Ep = 5e9;

// Uniaxial stress in plane stress: drive eps_xx, find eps_yy with sigma_yy = 0 (Newton on the
// material's own tangent), return sigma_xx.
struct UniaxialStress {
  ElasticPlasticMaterial m = ElasticPlasticMaterial::j2(E, nu, sy, Ep);
  PointState state;
  double eps_yy = 0.0;
  double load(double eps_xx) {
    PointResponse r;
    for (int it = 0; it < 50; ++it) {
      SymmetricTensor<2, 2> e;
      e[0][0] = eps_xx;
      e[1][1] = eps_yy;
      r = respond(m, Plane::stress, e, state);
      if (std::abs(r.stress[1][1]) < 1e-6)
        break;
      eps_yy -= r.stress[1][1] / r.tangent[1][1][1][1];
    }
    state = r.state;
    return r.stress[0][0];
  }
};

TEST(J2Material, UniaxialStressFollowsBilinearCurveAndUnloadsElastically) {
  UniaxialStress u;
  const double ey = sy / E;
  auto bilinear = [&](double e) { return e <= ey ? E * e : sy + Ep * (e - ey); };
  for (double e : {0.5 * ey, ey, 1.5 * ey, 3 * ey, 10 * ey})
    EXPECT_NEAR(u.load(e), bilinear(e), 1e-9 * sy) << e / ey;
  const double top = bilinear(10 * ey);
  // Unloading with slope E, then reloading back onto the hardening line.
  EXPECT_NEAR(u.load(9 * ey), top - E * ey, 1e-9 * sy);
  EXPECT_NEAR(u.load(10 * ey), top, 1e-9 * sy);
  EXPECT_NEAR(u.load(12 * ey), bilinear(12 * ey), 1e-9 * sy);
  EXPECT_NEAR(u.state.alpha, 12 * ey - bilinear(12 * ey) / E, 1e-12);
}

TEST(J2Material, UniaxialStrainInPlaneStrainMatchesClosedForm) {
  const ElasticPlasticMaterial m = ElasticPlasticMaterial::j2(E, nu, sy, Ep);
  const double mu = E / (2 * (1 + nu)), lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
  const double kappa = lambda + 2 * mu / 3, H = m.H_Pa;
  const double e_y = sy / (2 * mu); // q = 2 mu eps under uniaxial strain
  for (double e : {0.5 * e_y, 2 * e_y, 5 * e_y}) {
    SymmetricTensor<2, 2> eps;
    eps[0][0] = e;
    const PointResponse r = respond(m, Plane::strain, eps, PointState{});
    const double expected =
        e <= e_y ? (lambda + 2 * mu) * e
                 : kappa * e + 2.0 / 3.0 * (sy + H * (2 * mu * e - sy) / (3 * mu + H));
    EXPECT_NEAR(r.stress[0][0], expected, 1e-9 * sy) << e / e_y;
    EXPECT_EQ(r.plastic, e > e_y);
  }
}

TEST(J2Material, ConsistentTangentIsTheDerivativeOfTheStressUpdate) {
  const ElasticPlasticMaterial m = ElasticPlasticMaterial::j2(E, nu, sy, Ep);
  for (Plane plane : {Plane::strain, Plane::stress}) {
    SymmetricTensor<2, 2> eps;
    eps[0][0] = 4e-3;
    eps[1][1] = -1e-3;
    eps[0][1] = 1.5e-3;
    const PointResponse r = respond(m, plane, eps, PointState{});
    ASSERT_TRUE(r.plastic);
    const double h = 1e-9;
    for (unsigned k = 0; k < 2; ++k)
      for (unsigned l = k; l < 2; ++l) {
        SymmetricTensor<2, 2> ep = eps, em = eps;
        ep[k][l] += h;
        em[k][l] -= h;
        const SymmetricTensor<2, 2> ds = (respond(m, plane, ep, PointState{}).stress -
                                          respond(m, plane, em, PointState{}).stress) /
                                         (2 * h);
        for (unsigned i = 0; i < 2; ++i)
          for (unsigned j = i; j < 2; ++j) {
            // A symmetric perturbation of eps_kl (k != l) changes both eps_kl and eps_lk.
            const double analytic = r.tangent[i][j][k][l] * (k == l ? 1.0 : 2.0);
            EXPECT_NEAR(ds[i][j], analytic, 1e-5 * E) << i << j << k << l;
          }
      }
  }
}

TEST(LatticeElasticity, CubicConstantsAreMajorSymmetric) {
  const ElasticPlasticMaterial m = ElasticPlasticMaterial::cubic(10, 3, 2);
  SymmetricTensor<2, 2> exx, eyy;
  exx[0][0] = 1;
  eyy[1][1] = 1;
  const PointResponse rx = respond(m, Plane::stress, exx, PointState{});
  const PointResponse ry = respond(m, Plane::stress, eyy, PointState{});
  EXPECT_EQ(rx.stress[1][1], 3.0);
  EXPECT_EQ(ry.stress[0][0], 3.0);
  EXPECT_EQ(rx.stress[0][0], 10.0);
}

} // namespace
} // namespace msdm::fem
