#pragma once
// Bond force kernels: update every live bond to the current positions and gather the bond
// forces into Lattice::fx, fy (overwriting them). Two implementations of the same arithmetic:
// - reference: per site through the neighbour table and update_bond(); simple and general;
// - fast: per body and slot over contiguous sites with grid offsets, and for the default bond
//   law (return mapping or the thesis update, total-strain fracture, like and unlike bonds) a
//   branch-free (select) form that the compiler vectorizes.
// Both perform the same floating-point operations in the same order, so they agree to the
// bit (tested); the fast one is the default.

#include "msdm/lattice.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace msdm {

enum class BondKernel { fast, reference };

// A stretch of consecutive sites of one (body, slot) range whose present bonds all have class
// 'cls' (absent bonds match any class), or, with cls = -1, a mixed stretch. 'unlike': some bond
// of the stretch is an unlike-site bond.
// A mixed stretch's present bonds have at most kMaxLocalClasses classes in a composite (matrix,
// particle, their interface): 'local' lists them (nlocal of them) and the kernel picks a bond's
// parameters from those few with selects; an x86 gather per parameter costs several times more
// (issue 18). nlocal = 0: more classes than that, gathered per bond.
inline constexpr int kMaxLocalClasses = 4;
struct ClassRun {
  std::size_t begin = 0, end = 0;
  int cls = -1;
  bool unlike = false;
  int nlocal = 0;
  std::uint8_t local[kMaxLocalClasses] = {0, 0, 0, 0};
};

// Bond-class parameters as arrays, indexed by class, for the vectorized kernel.
struct BondClassTable {
  std::vector<double> k_e, H, f_y0, L, eps_f_L, inv_ke_plus_H, thesis_hardening;
  // Unlike classes' fracture test (placeholders for like classes).
  std::vector<std::uint8_t> unlike;
  std::vector<double> k_c, eps_cf_half, eps_f_half, f_interface;
  // Per (body, slot), index body * 4 + slot: the slot's site range cut into class runs, in
  // order (empty when the slot has no bonds). Bond classes never change after the lattice is
  // built, so the runs hold for the whole run.
  std::vector<std::vector<ClassRun>> runs;
  explicit BondClassTable(const Lattice& lat);
};

// Uniform stretches shorter than this are folded into mixed runs: a run costs a call and a
// vector epilogue, which short stretches do not repay.
inline constexpr std::size_t kMinUniformRun = 16;

// Return the number of bonds that broke in this update.
std::size_t update_bonds_reference(Lattice& lat);
std::size_t update_bonds_fast(Lattice& lat, const BondClassTable& table);

} // namespace msdm
