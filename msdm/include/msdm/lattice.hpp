#pragma once
// The lattice state: sites in structure-of-arrays form and bonds per owning site in stencil
// slot order (architecture.md, "The engine"). Plain data; the physics lives in forces.hpp,
// integrator.hpp and relaxation.hpp.

#include "msdm/bond_law.hpp"
#include "msdm/material.hpp"
#include "msdm/stencil.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace msdm {

inline constexpr std::int32_t kNoSite = -1;

// Fixed-site boundary conditions, per degree of freedom.
inline constexpr std::uint8_t kFixX = 1;
inline constexpr std::uint8_t kFixY = 2;
inline constexpr std::uint8_t kFixXY = kFixX | kFixY;

// A body is a rectangular grid of sites; sites of different bodies are never bonded and
// interact only by contact.
struct Body {
  std::string name;
  int nx = 0, ny = 0;
  std::size_t first_site = 0;
  // Reference position of site (i, j) is ((i + i0) l0, (j + j0) l0). Offsets in sites, not
  // metres, so that a body centred on x = 0 (i0 = -(nx-1)/2) is mirror-exact in floating point.
  double i0 = 0.0, j0 = 0.0;
  bool contact = true; // takes part in contact with other bodies
  // Periodic along x (docs/decisions.md, "A window periodic along the sliding direction"): the
  // last column is bonded to the first as if the row went on, one period nx l0 away, so the
  // body has no left or right edge. At most one body of a lattice; needs nx >= 3.
  bool periodic_x = false;
  std::size_t site(int i, int j) const { return first_site + std::size_t(j) * nx + i; }
  std::size_t size() const { return std::size_t(nx) * ny; }
};

// How the lattice treats its boundary (docs/decisions.md). uniform: every bond has the full
// stiffness of its direction and every site the mass of a whole cell (the thesis). node_based:
// the lattice read as bilinear cells whose corners are the sites, so a nearest bond lying along
// a body's edge belongs to one cell, not two, and has half the stiffness (its yield and
// interface forces halved too, so every strain criterion is unchanged), and an edge site has
// half, a corner site a quarter of a cell's mass. Applied to the bodies' initial edges.
enum class SurfaceRule : std::uint8_t { uniform, node_based };
std::string_view to_string(SurfaceRule r);

struct LatticeSpec {
  Stencil stencil = Stencil::moore;
  PlaneMode plane = PlaneMode::stress;
  double l0_m = 0.0;
  double t_m = 0.0;
  double mass_scale = 1.0; // factor on every site mass (time compression, model.md section 1)
  BondLawOptions law;
  // Interface cohesive strength sigma_i of unlike (matrix-particle) bonds: such a bond also
  // breaks once its force reaches c t L sigma_i, the force it carries when its own axial stress
  // is sigma_i (c: the direction's calibration constant). kNever: no interface criterion.
  double interface_strength_Pa = kNever;
  SurfaceRule surface = SurfaceRule::uniform;
};

// A bond across a periodic body's seam: the owner's partner lies one period away, so its
// length is computed from x[partner] + shift_x_m - x[owner] (bond_index 'bond').
struct SeamBond {
  std::size_t bond = 0, owner = 0, partner = 0;
  double shift_x_m = 0.0;
};

struct Lattice {
  LatticeSpec spec;
  std::vector<Material> phases; // phase index -> material
  std::vector<Body> bodies;

  // Sites.
  std::vector<double> X, Y;   // reference positions (m)
  std::vector<double> x, y;   // current positions (m)
  std::vector<double> vx, vy; // velocities (m/s)
  std::vector<double> fx, fy; // total force of the last evaluation (N)
  std::vector<double> mass;   // kg
  std::vector<std::uint8_t> phase, fix, body;
  // 1 while a site takes part in the simulation; 0 once it is removed (a worn chip or a lost
  // piece of sand). A removed site is fixed, has no live bonds and is ignored by contact.
  std::vector<std::uint8_t> active;
  std::vector<std::int32_t> neighbour; // site * ndir + direction -> site or kNoSite
  // Mass-proportional viscous damping rate per site (1/s): the force -rate m v. Empty (the
  // default) for none; an absorbing layer (absorbing_layer.hpp) sets it.
  std::vector<double> damping_1_s;

  // Owned bonds, slot-major: index slot * size() + site (see bond()), so that the force
  // kernel's per-slot loops over sites read contiguous memory.
  std::vector<BondParams> bond_classes;
  std::vector<std::uint8_t> bond_class, bond_flags;
  std::vector<double> rest_m, alpha_m;
  std::vector<double> coef; // force / length of the last evaluation (N/m), 0 when broken

  // Contact stiffness per ordered phase pair, phases.size()^2 entries.
  std::vector<double> contact_k_N_m;

  // The period along x of the periodic body (0: none). Contact measures x distances between any
  // two sites by their nearest images, so a grain meets the specimen across the seam.
  double period_x_m = 0.0;
  // The seam's bonds, in owner order, and their force / length of the last evaluation (N/m, 0
  // when broken); their coef entries stay 0 so that the grid kernels add nothing for them.
  std::vector<SeamBond> seam;
  std::vector<double> seam_coef;

  int ndir() const { return direction_count(spec.stencil); }
  int nown() const { return owned_count(spec.stencil); }
  std::size_t size() const { return X.size(); }
  // Index of the bond in owned slot 'slot' of 'site'.
  std::size_t bond(std::size_t site, int slot) const { return std::size_t(slot) * size() + site; }
  // Index of the bond from 'site' along stencil direction 'dir' (owned by it or by the
  // neighbour); the neighbour must exist.
  std::size_t bond_index(std::size_t site, int dir) const;
  // The shift (m) to add to the partner's x along direction 'dir' of site p: +-period_x_m for a
  // bond across a periodic body's seam, 0 otherwise.
  double seam_shift_x(std::size_t p, int dir) const;
  // dx reduced to its nearest image along a periodic x (unchanged without a period).
  double nearest_image_dx(double dx) const {
    return period_x_m > 0.0 ? dx - period_x_m * std::nearbyint(dx / period_x_m) : dx;
  }
  double contact_k(std::size_t p, std::size_t q) const {
    return contact_k_N_m[phase[p] * phases.size() + phase[q]];
  }
};

// Builds a lattice from bodies with a per-site phase (an index into 'phases'); sets masses,
// bonds (calibrated to the phases' moduli) and contact stiffnesses.
struct BodyLayout {
  Body body;
  std::vector<std::uint8_t> phase; // nx * ny entries, row-major from (0, 0)
};
Lattice build_lattice(const LatticeSpec& spec, std::vector<Material> phases,
                      const std::vector<BodyLayout>& layouts);

// Parameters of a bond between phases a and b along a nearest or diagonal direction.
// same_phase selects the like law; otherwise the unlike (series half-bond) law.
BondParams make_bond_params(const LatticeSpec& spec, const Material& a, const Material& b,
                            bool same_phase, bool diagonal);

// Nearest-direction elastic stiffness between materials a and b (N/m): c E t with the
// harmonic-mean modulus 2 Ea Eb / (Ea + Eb), which is E for a like pair. Contact uses it.
double nearest_stiffness(const LatticeSpec& spec, const Material& a, const Material& b);

// Bytes of state the lattice holds per site (benchmarks and the memory target).
double bytes_per_site(const Lattice& lat);

} // namespace msdm
