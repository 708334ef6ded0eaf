#pragma once
// Bond force kernels: update every live bond to the current positions and gather the bond
// forces into Lattice::fx, fy (overwriting them). Two implementations of the same arithmetic:
// - reference: per site through the neighbour table and update_bond(); simple and general;
// - fast: per body and slot over contiguous sites with grid offsets, and for the default bond
//   law (return mapping or the thesis update, total-strain fracture, like and unlike bonds) a
//   branch-free (select) form that the compiler vectorizes.
// Both perform the same floating-point operations in the same order, so they agree to the
// bit (tested); the fast one is the default. Both leave a periodic body's seam bonds to one
// shared serial pass (Lattice::seam): updated after the grid's bonds, their forces added after
// the gather.

#include "msdm/lattice.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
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

// A body none of whose sites is active (a grain waiting for its pass, or one that has left)
// takes no part: its bonds are neither updated nor gathered, and its sites' forces are set to
// zero. Such a body's sites are fixed and ignored by contact, and its bonds are within itself,
// so skipping it changes no other site's force; its bond states stay as they were, which for a
// body at rest or with its bonds broken is what an update would leave (issue 18: a wear run
// keeps all of its grains as bodies, 240 of them in a long run, one of them active).
bool body_has_active_site(const Lattice& lat, const Body& b);

// Return the number of bonds that broke in this update.
std::size_t update_bonds_reference(Lattice& lat);
std::size_t update_bonds_fast(Lattice& lat, const BondClassTable& table);

// The integrator's update fused with the fast kernel (issue 18): per body, a sweep over strips
// of rows that moves a strip's sites (move(begin, end) advances sites [begin, end) and returns
// their largest squared move), then updates the bonds and gathers the forces of the sites whose
// neighbours have all moved. Each site and bond sees the operations of move() followed by
// update_bonds_fast() in the same order, so the bits are the same; a strip's data is used while
// it is in cache instead of being streamed three times per step. On several threads a body of
// at least 2 kFusedRowsPerPart rows is shared in bands of rows, each swept by one thread, the
// seams between bands finished after a barrier (same bits for any thread count). 'move' is
// then called from several threads at once on disjoint ranges. Needs the bodies to tile the
// sites in order (bodies_tile_sites) and no seam bonds (the seam's partners lie a row apart,
// beyond a strip's lag). Returns the bonds broken; 'largest_move2' gets the
// largest squared move of any site.
using SiteMove = std::function<double(std::size_t begin, std::size_t end)>;
bool bodies_tile_sites(const Lattice& lat);
std::size_t move_and_update_bonds(Lattice& lat, const BondClassTable& table, const SiteMove& move,
                                  double& largest_move2);
// Rows per strip of the fused sweep: a strip of a 109-wide specimen's rows and its bonds is
// about 150 kB, which stays in the second-level cache between the three uses. (2, 4 or 8 rows
// made no measurable difference at 2000 x 500.)
inline constexpr std::size_t kFusedStripRows = 8;
// Fewest rows of a body per thread when its fused sweep is shared: a seam's work reaches one
// row and a site to either side, so bands this deep never overlap at their seams.
inline constexpr std::size_t kFusedRowsPerPart = 8;
// Lattices with fewer sites keep the three passes: their state (about 212 B per site) stays in
// the last-level cache between passes, and there the fused sweep measured 9 % slower (200 x 50,
// one thread) while at 10^6 sites it was 1.16x faster (bench/README.md, issue 18). Between the
// two the crossing was not mapped; 2^17 sites is about 28 MB of state.
inline constexpr std::size_t kFuseMinSites = std::size_t(1) << 17;

} // namespace msdm
