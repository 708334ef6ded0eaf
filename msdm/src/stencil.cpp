#include "msdm/stencil.hpp"

namespace msdm {

std::string_view to_string(Stencil s) {
  return s == Stencil::moore ? "moore" : "von_neumann";
}
std::string_view to_string(PlaneMode p) {
  return p == PlaneMode::stress ? "stress" : "strain";
}

StencilCalibration calibration(Stencil s, PlaneMode p) {
  // von Neumann: C11 = k/t, so k = E t. Moore with k2 = k1/2: C11 = 3/2 k1/t, C12 = C44 =
  // 1/2 k1/t; plane stress E = C11 - C12^2/C11 = 4/3 k1/t, plane strain (nu = 1/4)
  // E = 2 C44 (1 + nu) = 5/4 k1/t.
  if (s == Stencil::von_neumann)
    return {1.0, 0.0};
  const double k1 = p == PlaneMode::stress ? 0.75 : 0.8;
  return {k1, 0.5 * k1};
}

} // namespace msdm
