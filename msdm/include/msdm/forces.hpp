#pragma once
// Force evaluation: bonds (with the bond law's state update), contact between bodies and
// external loads. Results land in Lattice::fx, fy.
//
// Bonds are done in two passes so that nothing is scattered (bond_kernels.hpp): pass 1 updates
// each owned bond and stores its force/length; pass 2 gathers, per site and in the fixed
// mirror-paired direction order, coef * (r_q - r_p). Contact is also gathered per site (each
// pair is evaluated from both ends, symmetrically). Any thread count gives the same bits.
//
// On a lattice periodic along x, contact takes every x distance to its nearest image: the other
// bodies (the grains) move on unwrapped, and meet the host (the specimen) across its seam.
//
// Contact uses a pair list with a skin (Verlet list): candidate pairs closer than l0 + skin
// are found with a cell list and kept until some site has moved more than skin/2 since; only
// pairs inside l0 act; the list and its staleness scan cover a region around the grains
// (set_contact_region_margin). Each site's candidates are sorted by partner index, so the forces do
// not depend on when the list was last rebuilt (a run resumed from a checkpoint, which
// rebuilds at once, stays bit-identical to an uninterrupted one).

#include "msdm/bond_kernels.hpp"
#include "msdm/lattice.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace msdm {

struct PointLoad {
  std::size_t site;
  double fx_N, fy_N;
};

// A uniform grid of cells of edge >= contact range over the contact-capable sites.
class CellList {
public:
  // Bins the active sites of contact-capable bodies.
  void build(const Lattice& lat, double cell_m);
  // Bins the given sites; at x_m[site] instead of lat.x when given (a periodic lattice's images).
  void build_from(const Lattice& lat, double cell_m, std::vector<std::uint32_t> sites,
                  const std::vector<double>* x_m = nullptr);
  // Calls visit(q) for every site in the 3x3 cells around (x, y).
  template <class Visit> void for_each_near(double x, double y, Visit&& visit) const;
  bool empty() const { return sites_.empty(); }

private:
  double x0_ = 0, y0_ = 0, h_ = 1;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> start_; // nx*ny + 1 offsets into sites_
  std::vector<std::uint32_t> sites_;
};

// The contact region's margin in spacings (set_contact_region_margin): wider keeps more of the
// specimen in the region, narrower rebuilds the region more often. At 2 spacings a 3-site grain's
// region holds about 10 x 8 host sites, and it lasts until the moves' sum reaches 1.15 spacings.
inline constexpr double kContactRegionMarginSpacings = 2.0;

struct ForceStats {
  std::size_t contacts = 0;     // contacting pairs (each counted once)
  std::size_t newly_broken = 0; // bonds that broke during this evaluation
};

class ForceField {
public:
  explicit ForceField(const Lattice& lat, BondKernel kernel = BondKernel::fast,
                      double skin_fraction = 0.3);
  // Updates bond states to the current positions and writes total forces (bonds + contact +
  // loads). Fixed degrees of freedom keep their force (a reaction), the integrator ignores it.
  ForceStats evaluate(Lattice& lat, const std::vector<PointLoad>& loads) {
    return evaluate(lat, loads, INFINITY);
  }
  // The same, for a caller that moved no site farther than 'largest_move_m' since the last
  // evaluation (the integrator knows it). The moves add up to a bound on how far any site has
  // gone since the contact list was built; while that bound is within half the skin no site
  // can have left it, so the scan over every contact site is skipped. Same decision, same
  // bits; the scan's cost then follows the list's rebuilds, not the steps.
  ForceStats evaluate(Lattice& lat, const std::vector<PointLoad>& loads, double largest_move_m);
  // The integrator's update and evaluate() in one sweep (move_and_update_bonds): the same bits
  // as move(0, n) followed by evaluate() with its largest move. Only where fuses_moves() says:
  // the fast kernel and, by default, at least kFuseMinSites sites (on any number of threads:
  // a large body's sweep is shared in bands of rows).
  enum class Fusion { automatic, always, never };
  bool fuses_moves(const Lattice& lat) const;
  ForceStats move_and_evaluate(Lattice& lat, const std::vector<PointLoad>& loads,
                               const SiteMove& move);
  // always / never: regardless of the lattice's size (the tests and the bench compare the two
  // paths); the fast kernel is still needed.
  void set_fusion(Fusion f) { fusion_ = f; }
  // Contact is only searched between different bodies, and only if there are several.
  bool has_contact() const { return contact_; }
  // Energy stored in contact overlaps, 1/2 k (l0 - r)^2 per pair (J).
  double contact_energy(const Lattice& lat);
  // Forces a rebuild of the contact pair list (and of its region) at the next evaluation: call
  // it after sites were removed or activated, or moved other than by the integrator.
  void invalidate_contacts() {
    list_valid_ = false;
    region_valid_ = false;
  }
  std::size_t contact_list_builds() const { return builds_; }
  // How often the staleness scan ran; tests and the bench compare it with the steps.
  std::size_t contact_list_scans() const { return scans_; }
  // Off: every evaluation scans, as if no caller knew its moves (for the tests' comparison).
  void use_move_bound(bool on) { use_move_bound_ = on; }
  // The contact region (issue 18): the sites the pair list is built from and the staleness scan
  // visits. The sites of every body but the largest (the specimen, the host), and the host's
  // sites within l0 + skin + margin of their bounding box. A host site left out was farther
  // than that from every other body's site, so it cannot come within contact range before the
  // sites together have moved margin + skin since; the moves' sum (the integrator's bound)
  // says when, and the region is then rebuilt: one pass over the specimen per rebuild of the
  // region, the pair list's rebuilds and scans over the region only. INFINITY: every contact
  // site is in the region (what an evaluation whose moves are unknown gets). The same pairs
  // within range, so the same bits, for any margin (tested).
  void set_contact_region_margin(double margin_m) { region_margin_m_ = margin_m; }
  std::size_t contact_region_builds() const { return region_builds_; }
  std::size_t contact_region_sites() const { return region_.size(); }
  // The contact bookkeeping's counts since this force field was made, for logs and tests.
  struct ContactCounts {
    std::size_t list_builds = 0, scans = 0, region_builds = 0;
    double mean_region_sites = 0.0; // over the region's builds
    std::size_t contact_sites = 0;  // of all contact-capable bodies
  };
  ContactCounts contact_counts() const {
    return {builds_, scans_, region_builds_,
            region_builds_ > 0 ? double(region_site_sum_) / double(region_builds_) : 0.0,
            contact_sites_.size()};
  }

private:
  void add_contact_and_loads(Lattice& lat, const std::vector<PointLoad>& loads,
                             double largest_move_m, ForceStats& stats);
  bool contact_list_stale(const Lattice& lat);
  void rebuild_contact_list(const Lattice& lat);
  void rebuild_contact_region(const Lattice& lat, double margin_m);

  BondKernel kernel_;
  BondClassTable classes_;
  bool contact_ = false;
  double skin_m_ = 0.0;
  CellList cells_;
  std::vector<std::uint32_t> contact_sites_; // sites of contact-capable bodies
  // The contact region (set_contact_region_margin): its active sites in order, and as runs of
  // consecutive sites ([first, last) starts at region_[k0]) for the staleness scan.
  std::vector<std::uint32_t> region_;
  struct SiteRun {
    std::size_t first, last, k0;
  };
  std::vector<SiteRun> region_runs_;
  double region_margin_m_ = 0.0; // the margin asked for
  double region_built_m_ = 0.0;  // the margin the region was built with
  double region_bound_m_ = 0.0;  // sum of the evaluations' largest moves since the region's build
  bool region_valid_ = false;
  bool last_move_known_ = true; // the last evaluation's caller knew its largest move
  std::size_t host_ = 0;        // the body with the most active sites at the region's build
  std::size_t region_builds_ = 0, region_site_sum_ = 0;
  // The pair list: sites with candidates, and their candidates (CSR, sorted by index).
  bool list_valid_ = false;
  std::size_t builds_ = 0, scans_ = 0;
  double moved_bound_m_ = 0.0; // sum of the evaluations' largest moves since the last build
  bool use_move_bound_ = true;
  Fusion fusion_ = Fusion::automatic;
  bool tiles_ = false;                    // the bodies tile the sites in order (bodies_tile_sites)
  std::size_t tiled_size_ = 0;            // the lattice's size when that was checked
  std::vector<double> built_x_, built_y_; // positions of region_ at the last build
  // Periodic along x (Lattice::period_x_m): the host sites' x images nearest the other bodies,
  // per site, for the pair search.
  std::vector<double> image_x_;
  std::vector<std::uint32_t> near_sites_, near_start_, near_q_;
  std::vector<std::uint64_t> pairs_;    // rebuild scratch
  std::vector<std::uint32_t> touching_; // contacts per listed site, per evaluation
};

// The sum of the forces on a body's sites as the last evaluation left them (N). Each bond within
// the body adds equal and opposite forces to its two ends, and bodies are bonded only within
// themselves (lattice.hpp), so the sum is what the other bodies' contact and the external loads
// do to the body. Fixed sites count with the force they keep, which leaves the supports'
// reactions out: for a supported body at rest the sum is minus the supports' total reaction.
struct NetForce {
  double fx_N = 0.0, fy_N = 0.0;
};
NetForce body_net_force(const Lattice& lat, std::size_t body);

// Elastic energy stored in live bonds, 1/2 k_e (l - l_r)^2 each (J).
// Over sites [first, first + count) (bonds by their owner), or over the whole lattice.
double bond_energy(const Lattice& lat, std::size_t first, std::size_t count);
double kinetic_energy(const Lattice& lat, std::size_t first, std::size_t count);
inline double bond_energy(const Lattice& lat) {
  return bond_energy(lat, 0, lat.size());
}
inline double kinetic_energy(const Lattice& lat) {
  return kinetic_energy(lat, 0, lat.size());
}

template <class Visit> void CellList::for_each_near(double x, double y, Visit&& visit) const {
  const int ci = int(std::floor((x - x0_) / h_));
  const int cj = int(std::floor((y - y0_) / h_));
  for (int j = cj - 1; j <= cj + 1; ++j) {
    if (j < 0 || j >= ny_)
      continue;
    for (int i = ci - 1; i <= ci + 1; ++i) {
      if (i < 0 || i >= nx_)
        continue;
      const std::size_t c = std::size_t(j) * nx_ + i;
      for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k)
        visit(sites_[k]);
    }
  }
}

} // namespace msdm
