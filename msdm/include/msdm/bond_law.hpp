#pragma once
// The one bond law of the engine (model.md section 1).
//
// Every bond, whatever its stencil direction or phases, is a 1D elastoplastic spring with
// linear isotropic hardening, updated by the exact 1D return mapping:
//   trial force f* = k_e (l - l_r);  yield force f_y = f_y0 + H alpha;
//   if |f*| > f_y (and yielding is allowed in that direction):
//       dgamma = (|f*| - f_y) / (k_e + H),  l_r += sign(f*) dgamma,  alpha += dgamma.
// With H = k_e k_p / (k_e - k_p) the loading branch has exactly the tangent k_p, so a bond
// follows the bilinear curve for any increment size, and unloads with k_e.
//
// An unlike bond (two phases, model.md eq. 2.10-2.12 and section 6.2.2) is two half-bonds in
// series: a stiff half 'c' that stays elastic and an elastoplastic half 'm'. Because the
// elastic half is linear, the series is again a 1D linear-hardening spring with elastic
// stiffness k_s = k_c k_m / (k_c + k_m), the m half's yield force and hardening modulus, and
// its plastic stretch is the m half's; only fracture needs the split of the stretch between
// the halves, which follows from the force: dl_c = f / k_c, dl_m = (l - L) - dl_c.
// So the same update serves both kinds; they differ in parameters and in the fracture test.

#include <cmath>
#include <cstdint>
#include <limits>

namespace msdm {

enum class Plasticity : std::uint8_t {
  return_mapping, // exact 1D return mapping (default)
  thesis          // the thesis code: rest length jumps by the whole excess stretch
};
enum class YieldMode : std::uint8_t { tension_only, symmetric };
enum class FractureCriterion : std::uint8_t { total_strain, plastic_strain };

struct BondLawOptions {
  Plasticity plasticity = Plasticity::return_mapping;
  YieldMode yield = YieldMode::tension_only;
  FractureCriterion fracture = FractureCriterion::total_strain;
};

inline constexpr double kNever = std::numeric_limits<double>::infinity();

struct BondParams {
  bool unlike = false;
  double L_m = 0.0;              // reference (lattice) length of the bond
  double k_e_N_m = 0.0;          // elastic stiffness (series stiffness for unlike bonds)
  double k_p_N_m = 0.0;          // loading tangent past yield
  double H_N_m = 0.0;            // isotropic hardening modulus per unit plastic stretch
  double inv_ke_plus_H = 0.0;    // 1 / (k_e + H), the return mapping divisor, precomputed
  double f_y0_N = kNever;        // initial yield force; kNever for brittle phases
  double thesis_hardening = 0.0; // k_p / k_e, the yield-window growth of the thesis update
  // Fracture. Like bonds: eps_f of the bond's material, against the bond strain (l - L)/L or
  // against the plastic strain alpha/L. Unlike bonds: eps_f is the m half's, eps_cf the c
  // half's; both are half-bond strains (stretch over L/2).
  double eps_f = kNever;
  double eps_cf = kNever;
  double k_c_N_m = 0.0;          // stiffness of the elastic half (unlike bonds)
  double f_interface_N = kNever; // interface cohesive strength (unlike bonds)
};

// Bond flags: a stencil slot may have no partner (lattice edge), and a bond breaks for good.
inline constexpr std::uint8_t kBondPresent = 1;
inline constexpr std::uint8_t kBondBroken = 2;
inline constexpr std::uint8_t kBondLive = kBondPresent; // present and not broken
inline constexpr std::uint8_t kBondRemoved = 4;         // cut because a worn piece was taken out
// Crosses the seam of a body periodic along x (lattice.hpp, Body::periodic_x): its partner is at
// the other end of the row, one period away. The grid-offset kernels never see such a bond as
// live (its flags are not kBondLive) and leave its force to the seam pass (Lattice::seam).
inline constexpr std::uint8_t kBondSeam = 8;
// Present and not broken, on the seam or not.
constexpr bool bond_is_live(std::uint8_t flags) {
  return (flags & std::uint8_t(~kBondSeam)) == kBondLive;
}

// Advances one bond to the current length l (m) and returns its tensile force (N, positive in
// tension). Updates the rest length, the accumulated plastic stretch and the broken flag.
// A bond that breaks in this call returns 0: a broken bond carries no force at all.
inline double update_bond(const BondParams& p, const BondLawOptions& opt, double l, double& rest_m,
                          double& alpha_m, std::uint8_t& flags) {
  double f = p.k_e_N_m * (l - rest_m);
  const bool may_yield = f > 0.0 || opt.yield == YieldMode::symmetric;
  if (may_yield && p.f_y0_N != kNever) {
    const double sign = f > 0.0 ? 1.0 : -1.0;
    const double abs_f = f * sign;
    if (opt.plasticity == Plasticity::return_mapping) {
      const double f_y = p.f_y0_N + p.H_N_m * alpha_m;
      if (abs_f > f_y) {
        const double dgamma = (abs_f - f_y) * p.inv_ke_plus_H;
        rest_m += sign * dgamma;
        alpha_m += dgamma;
        f -= sign * p.k_e_N_m * dgamma;
      }
    } else {
      // Thesis update: the yield window is f_y0/k_e + (k_p/k_e) * accumulated excess; any
      // excess stretch beyond it goes entirely into the rest length.
      const double u_y = p.f_y0_N / p.k_e_N_m + p.thesis_hardening * alpha_m;
      const double u = abs_f / p.k_e_N_m;
      if (u > u_y) {
        const double excess = u - u_y;
        rest_m += sign * excess;
        alpha_m += excess;
        f = p.k_e_N_m * (l - rest_m);
      }
    }
  }

  // Fracture: only tension breaks a bond (the thesis: compression never breaks one).
  bool breaks = false;
  if (!p.unlike) {
    if (opt.fracture == FractureCriterion::total_strain)
      breaks = (l - p.L_m) > p.eps_f * p.L_m;
    else
      breaks = alpha_m >= p.eps_f * p.L_m || (p.f_y0_N == kNever && (l - p.L_m) > p.eps_f * p.L_m);
  } else {
    const double half = 0.5 * p.L_m;
    const double dl_c = f / p.k_c_N_m;
    const double dl_m = (l - p.L_m) - dl_c;
    const bool m_fails = opt.fracture == FractureCriterion::total_strain
                             ? dl_m >= p.eps_f * half
                             : alpha_m >= p.eps_f * half;
    breaks = dl_c >= p.eps_cf * half || m_fails || f >= p.f_interface_N;
  }
  if (breaks) {
    flags |= kBondBroken;
    return 0.0;
  }
  return f;
}

} // namespace msdm
