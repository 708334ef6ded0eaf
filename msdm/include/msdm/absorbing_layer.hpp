#pragma once
// A non-reflecting boundary for a lattice body that stands for a piece of a half-space
// (docs/decisions.md, "Absorbing boundary"): a layer of extra sites along its fixed sides and
// bottom with mass-proportional viscous damping that grows smoothly from zero at the layer's
// inner edge to its largest value at the fixed boundary. A wave entering the layer decays on
// its way to the boundary and again on its way back; because the rate grows slowly over many
// wavelengths, the layer itself reflects little. Damping acts on velocity only, so the static
// response (the fixed boundary still carries the load) is the same as without it.

#include "msdm/lattice.hpp"

#include <cstddef>

namespace msdm {

// The layer's shape: thickness L in sites and the damping rate at the fixed boundary in units
// of c_p / (L l0) (the P-wave speed of the site's material over the layer's thickness), so a
// refined lattice with a layer of as many metres absorbs alike. In the slowly varying limit the
// round trip through the layer attenuates a wave of speed c by exp(-peak / (power + 1) c_p / c)
// in amplitude. The defaults were chosen with the pulse test in msdm/tests/test_absorbing.cpp
// (docs/decisions.md gives the scan and the measured reflections).
struct AbsorbingLayerShape {
  int sites = 16;
  double peak_rate_cp_per_thickness = 8.0;
  double power = 2.0; // rate ~ (depth into the layer / thickness)^power
  bool sides = true;  // false: the bottom only (a body periodic along x has no sides)
};

// P-wave speed of a like-site moore or von Neumann lattice of 'm' (m/s), from the same lumped
// mass and bond stiffnesses the lattice uses: sqrt(k1 + 2 k2) / m)) l0 for waves along a
// lattice axis, the speed the layer's rate is scaled with.
double lattice_p_wave_speed_m_s(const Lattice& lat, std::size_t phase);

// Sets lat.damping_1_s for the sites of body 'body' that lie within shape.sites of its left,
// right (unless shape.sides is false) or bottom edge (the top is the free surface, where the
// layer's top is free too).
void add_absorbing_layer(Lattice& lat, std::size_t body, const AbsorbingLayerShape& shape);

} // namespace msdm
