#pragma once
// Lattice stencils (model.md section 1).
//
// Directions are listed in mirror pairs about the vertical axis: (+x,-x), (+y), (-y),
// (+x+y,-x+y), (+x-y,-x-y). Forces are summed pair by pair in this order, and floating-point
// addition is commutative, so a mirror-symmetric problem gets an exactly mirror-symmetric
// force field. Each bond is owned by one of its two sites: the one from which it points
// "forward" (dy > 0, or dy == 0 and dx > 0); the owner stores its state.

#include <array>
#include <cstdint>
#include <string_view>

namespace msdm {

enum class Stencil : std::uint8_t { von_neumann, moore };
enum class PlaneMode : std::uint8_t { stress, strain };

struct Direction {
  int di, dj;
  bool diagonal;
};

inline constexpr std::array<Direction, 8> kDirections{{{+1, 0, false},
                                                       {-1, 0, false},
                                                       {0, +1, false},
                                                       {0, -1, false},
                                                       {+1, +1, true},
                                                       {-1, +1, true},
                                                       {+1, -1, true},
                                                       {-1, -1, true}}};

// Slot (0..3) of the owned bond along direction d, and whether the site owns it.
inline constexpr std::array<int, 8> kOwnedSlot{0, 0, 1, 1, 2, 3, 3, 2};
inline constexpr std::array<bool, 8> kOwns{true, false, true, false, true, true, false, false};
// The direction of each owned slot as seen from its owner.
inline constexpr std::array<int, 4> kSlotDirection{0, 2, 4, 5};

inline constexpr int direction_count(Stencil s) {
  return s == Stencil::moore ? 8 : 4;
}
inline constexpr int owned_count(Stencil s) {
  return s == Stencil::moore ? 4 : 2;
}

std::string_view to_string(Stencil s);
std::string_view to_string(PlaneMode p);

// Calibration of bond stiffness to a material's Young's modulus (model.md section 1): a bond's
// stiffness is factor * slope * t, for the elastic and the plastic slope alike.
struct StencilCalibration {
  double nearest = 1.0;
  double diagonal = 0.0;
};
StencilCalibration calibration(Stencil s, PlaneMode p);

} // namespace msdm
