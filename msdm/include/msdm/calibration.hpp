#pragma once
// Effective elastic constants of a lattice (model.md section 1): analytic values of the
// central-force lattice and values measured from homogeneous strain tests on the engine's own
// force code (virial stress of an interior site under an affine displacement, central
// differences in +-strain so geometric nonlinearity cancels to second order).

#include "msdm/lattice.hpp"

namespace msdm {

struct ElasticConstants {
  double C11_Pa = 0, C12_Pa = 0, C44_Pa = 0;
  double E_Pa = 0; // plane stress: 2D Young's modulus; plane strain: the 3D one
  double nu = 0;
  // 2 C44 / (C11 - C12): 1 for an isotropic lattice.
  double isotropy_ratio() const { return C11_Pa > C12_Pa ? 2 * C44_Pa / (C11_Pa - C12_Pa) : 0; }
};

ElasticConstants analytic_constants(const LatticeSpec& spec, const Material& m);
ElasticConstants measure_constants(const LatticeSpec& spec, const Material& m,
                                   double strain = 1e-6);
// E and nu of a 2D stiffness under the spec's plane assumption.
void fill_engineering_constants(ElasticConstants& c, PlaneMode plane);

} // namespace msdm
