// Effective constants of the lattice, measured by homogeneous strain tests on the engine's own
// force code, against the analytic central-force values C11 = (k1 + k2)/t, C12 = C44 = k2/t.

#include "msdm/calibration.hpp"

#include "support/test_materials.hpp"

#include <gtest/gtest.h>

namespace msdm {
namespace {

Material al() {
  return testing::al6061();
}

LatticeSpec spec_for(Stencil s, PlaneMode p) {
  LatticeSpec spec;
  spec.stencil = s;
  spec.plane = p;
  spec.l0_m = 1e-5;
  spec.t_m = 2e-5; // t != l0, so a slip between the two would show
  return spec;
}

TEST(EffectiveConstants, MooreMatchesAnalyticToOnePartPerMillion) {
  for (PlaneMode p : {PlaneMode::stress, PlaneMode::strain}) {
    const LatticeSpec spec = spec_for(Stencil::moore, p);
    const ElasticConstants a = analytic_constants(spec, al());
    const ElasticConstants m = measure_constants(spec, al());
    const double k1 = calibration(spec.stencil, p).nearest * al().E_Pa * spec.t_m;
    const double k2 = calibration(spec.stencil, p).diagonal * al().E_Pa * spec.t_m;
    EXPECT_NEAR(a.C11_Pa, (k1 + k2) / spec.t_m, 1e-6 * a.C11_Pa);
    EXPECT_NEAR(m.C11_Pa, a.C11_Pa, 1e-6 * a.C11_Pa);
    EXPECT_NEAR(m.C12_Pa, a.C12_Pa, 1e-6 * a.C11_Pa);
    EXPECT_NEAR(m.C44_Pa, a.C44_Pa, 1e-6 * a.C11_Pa);
    // Calibrated to the material: E recovered, isotropic, nu = 1/3 (stress) or 1/4 (strain).
    EXPECT_NEAR(m.E_Pa, al().E_Pa, 1e-6 * al().E_Pa);
    EXPECT_NEAR(m.nu, p == PlaneMode::stress ? 1.0 / 3.0 : 0.25, 1e-6);
    EXPECT_NEAR(m.isotropy_ratio(), 1.0, 1e-6);
  }
}

TEST(EffectiveConstants, VonNeumannHasNoShearStiffness) {
  const LatticeSpec spec = spec_for(Stencil::von_neumann, PlaneMode::stress);
  const ElasticConstants m = measure_constants(spec, al());
  EXPECT_NEAR(m.C11_Pa, al().E_Pa, 1e-6 * al().E_Pa);
  EXPECT_NEAR(m.C12_Pa, 0.0, 1e-6 * al().E_Pa);
  EXPECT_NEAR(m.C44_Pa, 0.0, 1e-6 * al().E_Pa);
  EXPECT_NEAR(m.nu, 0.0, 1e-6);
}

} // namespace
} // namespace msdm
