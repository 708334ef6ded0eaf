#pragma once
// Constitutive laws of the FEM reference (small strain, 2D).
//
// J2 plasticity with linear isotropic hardening is done once, in 3D: radial return and its
// consistent tangent (de Souza Neto et al., box 7.3-7.4). Plane strain embeds the in-plane
// strain with eps_zz = 0; plane stress iterates eps_zz until sigma_zz = 0 (a local Newton on
// one scalar, exact in one step while elastic) and condenses the tangent statically,
// C2 = C - C(:,zz) C(zz,:) / C(zz,zz). The hardening modulus H comes from the same bilinear
// curve as MSDM's bonds: uniaxial tangent Ep = E H / (E + H), so H = E Ep / (E - Ep).
//
// For verification the lattice is compared with an elastic 2D continuum given the lattice's own
// constants C11, C12, C44 (cubic symmetry), without any plane reduction: those constants are
// already the 2D ones.

#include <deal.II/base/symmetric_tensor.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace msdm::fem {

using dealii::SymmetricTensor;

enum class Plane { stress, strain };

// History of one quadrature point (the last converged state).
struct PointState {
  SymmetricTensor<2, 3> eps_p; // plastic strain
  double alpha = 0.0;          // equivalent plastic strain
  double eps_zz = 0.0;         // out-of-plane strain (plane stress), warm start for the iteration
};

struct PointResponse {
  SymmetricTensor<2, 2> stress;
  SymmetricTensor<4, 2> tangent;
  PointState state; // the state this strain leads to (commit it once the step converges)
  bool plastic = false;
};

struct ElasticPlasticMaterial {
  // Isotropic J2 (validation) ...
  double E_Pa = 0, nu = 0;
  double sigma_y_Pa = std::numeric_limits<double>::infinity(); // infinity: elastic
  double H_Pa = 0;
  // ... or cubic 2D elasticity with the lattice's constants (verification).
  bool lattice_constants = false;
  double C11_Pa = 0, C12_Pa = 0, C44_Pa = 0;

  static ElasticPlasticMaterial j2(double E, double nu, double sigma_y, double Ep) {
    ElasticPlasticMaterial m;
    m.E_Pa = E;
    m.nu = nu;
    m.sigma_y_Pa = sigma_y;
    if (!(Ep < E))
      throw std::invalid_argument("hardening slope must be below E");
    m.H_Pa = E * Ep / (E - Ep);
    return m;
  }
  static ElasticPlasticMaterial elastic(double E, double nu) { return j2(E, nu, INFINITY, 0.0); }
  static ElasticPlasticMaterial cubic(double C11, double C12, double C44) {
    ElasticPlasticMaterial m;
    m.lattice_constants = true;
    m.C11_Pa = C11;
    m.C12_Pa = C12;
    m.C44_Pa = C44;
    return m;
  }
};

namespace detail {

inline SymmetricTensor<2, 3> embed(const SymmetricTensor<2, 2>& e, double eps_zz) {
  SymmetricTensor<2, 3> e3;
  e3[0][0] = e[0][0];
  e3[1][1] = e[1][1];
  e3[0][1] = e[0][1];
  e3[2][2] = eps_zz;
  return e3;
}

struct Response3D {
  SymmetricTensor<2, 3> stress;
  SymmetricTensor<4, 3> tangent;
  PointState state;
  bool plastic = false;
};

inline Response3D j2_return(const ElasticPlasticMaterial& m, const SymmetricTensor<2, 3>& eps,
                            const PointState& old) {
  using namespace dealii;
  const double mu = m.E_Pa / (2 * (1 + m.nu));
  const double kappa = m.E_Pa / (3 * (1 - 2 * m.nu));
  const SymmetricTensor<4, 3> I_dev = deviator_tensor<3>();
  const SymmetricTensor<4, 3> IxI =
      outer_product(unit_symmetric_tensor<3>(), unit_symmetric_tensor<3>());
  Response3D r;
  r.state = old;
  const SymmetricTensor<2, 3> eps_e = eps - old.eps_p;
  const SymmetricTensor<2, 3> s_trial = 2 * mu * deviator(eps_e);
  const double p = kappa * trace(eps_e);
  const double norm_s = s_trial.norm();
  const double q_trial = std::sqrt(1.5) * norm_s;
  const double f = q_trial - (m.sigma_y_Pa + m.H_Pa * old.alpha);
  if (!(f > 0.0)) {
    r.stress = s_trial + p * unit_symmetric_tensor<3>();
    r.tangent = kappa * IxI + 2 * mu * I_dev;
    return r;
  }
  const double dgamma = f / (3 * mu + m.H_Pa);
  const SymmetricTensor<2, 3> n = s_trial / norm_s;
  r.plastic = true;
  r.stress = (1 - 3 * mu * dgamma / q_trial) * s_trial + p * unit_symmetric_tensor<3>();
  r.state.eps_p = old.eps_p + std::sqrt(1.5) * dgamma * n;
  r.state.alpha = old.alpha + dgamma;
  r.tangent = kappa * IxI + 2 * mu * (1 - 3 * mu * dgamma / q_trial) * I_dev +
              6 * mu * mu * (dgamma / q_trial - 1 / (3 * mu + m.H_Pa)) * outer_product(n, n);
  return r;
}

inline SymmetricTensor<4, 2> in_plane(const SymmetricTensor<4, 3>& C, bool condense) {
  SymmetricTensor<4, 2> C2;
  for (unsigned i = 0; i < 2; ++i)
    for (unsigned j = i; j < 2; ++j)
      for (unsigned k = 0; k < 2; ++k)
        for (unsigned l = k; l < 2; ++l)
          C2[i][j][k][l] =
              C[i][j][k][l] - (condense ? C[i][j][2][2] * C[2][2][k][l] / C[2][2][2][2] : 0.0);
  return C2;
}

} // namespace detail

inline PointResponse respond(const ElasticPlasticMaterial& m, Plane plane,
                             const SymmetricTensor<2, 2>& eps, const PointState& old) {
  PointResponse out;
  if (m.lattice_constants) {
    SymmetricTensor<4, 2> C;
    C[0][0][0][0] = C[1][1][1][1] = m.C11_Pa;
    // SymmetricTensor<4> has the minor symmetries only: set both C_xxyy and C_yyxx.
    C[0][0][1][1] = C[1][1][0][0] = m.C12_Pa;
    C[0][1][0][1] = m.C44_Pa;
    out.tangent = C;
    out.stress = C * eps;
    out.state = old;
    return out;
  }
  double eps_zz = plane == Plane::strain ? 0.0 : old.eps_zz;
  detail::Response3D r = detail::j2_return(m, detail::embed(eps, eps_zz), old);
  if (plane == Plane::stress) {
    // sigma_zz(eps_zz) is piecewise smooth and monotone; Newton converges in a few steps.
    const double scale = m.E_Pa * (std::abs(eps[0][0]) + std::abs(eps[1][1]) + 1e-30);
    for (int it = 0; it < 50 && std::abs(r.stress[2][2]) > 1e-13 * scale; ++it) {
      eps_zz -= r.stress[2][2] / r.tangent[2][2][2][2];
      r = detail::j2_return(m, detail::embed(eps, eps_zz), old);
    }
    r.state.eps_zz = eps_zz;
  }
  for (unsigned i = 0; i < 2; ++i)
    for (unsigned j = i; j < 2; ++j)
      out.stress[i][j] = r.stress[i][j];
  out.tangent = detail::in_plane(r.tangent, plane == Plane::stress);
  out.state = r.state;
  out.plastic = r.plastic;
  return out;
}

} // namespace msdm::fem
