#include "msdm/bond_kernels.hpp"

#include "msdm/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <omp.h>
#include <type_traits>
#include <vector>

namespace msdm {

namespace {

// The sites of a body whose bond in 'slot' (+x, +y, +x+y, -x+y) can have its partner inside the
// body, the partner at site + off; outside the range the slot's bond is absent and its coef
// stays 0. Empty (lo == hi) when the slot has no such site.
struct SlotRange {
  std::size_t lo = 0, hi = 0, off = 0;
};

SlotRange slot_range(const Body& b, int slot, int nown) {
  const std::size_t first = b.first_site, last = b.first_site + b.size();
  const std::size_t nx = std::size_t(b.nx);
  const std::size_t off[4] = {1, nx, nx + 1, nx - 1};
  const std::size_t lo[4] = {first, first, first, first + 1};
  if (slot >= nown || last < off[slot] || last - off[slot] <= lo[slot] || (slot == 3 && nx < 2))
    return {};
  return {lo[slot], last - off[slot], off[slot]};
}

} // namespace

BondClassTable::BondClassTable(const Lattice& lat) {
  for (const BondParams& p : lat.bond_classes) {
    k_e.push_back(p.k_e_N_m);
    H.push_back(p.H_N_m);
    f_y0.push_back(p.f_y0_N);
    inv_ke_plus_H.push_back(p.inv_ke_plus_H);
    L.push_back(p.L_m);
    thesis_hardening.push_back(p.thesis_hardening);
    // Fracture thresholds that never fire (kNever) where a test does not apply, so one test
    // serves both kinds without a select: like bonds compare (l - L) with eps_f L; unlike
    // bonds the split of the stretch between their halves and the force (bond_law.hpp), with
    // the products formed exactly as update_bond() forms them.
    const double half = 0.5 * p.L_m;
    eps_f_L.push_back(p.unlike ? kNever : p.eps_f * p.L_m);
    k_c.push_back(p.unlike ? p.k_c_N_m : 1.0);
    eps_cf_half.push_back(p.unlike ? p.eps_cf * half : kNever);
    eps_f_half.push_back(p.unlike ? p.eps_f * half : kNever);
    f_interface.push_back(p.unlike ? p.f_interface_N : kNever);
    unlike.push_back(p.unlike ? 1 : 0);
  }
  const std::size_t n = lat.size();
  for (const Body& b : lat.bodies)
    for (int slot = 0; slot < 4; ++slot) {
      std::vector<ClassRun> cut;
      const SlotRange r = slot_range(b, slot, lat.nown());
      for (std::size_t s = r.lo; s < r.hi; ++s) {
        const std::size_t k = std::size_t(slot) * n + s;
        const bool present = (lat.bond_flags[k] & kBondPresent) != 0;
        const int c = lat.bond_class[k];
        if (!cut.empty() && (!present || cut.back().cls == c)) {
          cut.back().end = s + 1;
          continue;
        }
        cut.push_back({s, s + 1, present ? c : -1, present && unlike[std::size_t(c)] != 0});
      }
      // Absent bonds at the start joined no class: give them the next run's.
      if (cut.size() > 1 && cut.front().cls < 0) {
        cut[1].begin = cut.front().begin;
        cut.erase(cut.begin());
      }
      // Fold short stretches into mixed runs, merging neighbouring mixed runs.
      std::vector<ClassRun> merged;
      for (ClassRun run : cut) {
        if (run.end - run.begin < kMinUniformRun)
          run.cls = -1;
        if (!merged.empty() && merged.back().cls < 0 && run.cls < 0) {
          merged.back().end = run.end;
          merged.back().unlike = merged.back().unlike || run.unlike;
        } else
          merged.push_back(run);
      }
      // A mixed run's classes, when they are few.
      for (ClassRun& run : merged) {
        if (run.cls >= 0)
          continue;
        for (std::size_t p = run.begin; p < run.end && run.nlocal >= 0; ++p) {
          const std::size_t k = std::size_t(slot) * n + p;
          if (!(lat.bond_flags[k] & kBondPresent))
            continue;
          const std::uint8_t c = lat.bond_class[k];
          if (std::find(run.local, run.local + std::max(run.nlocal, 0), c) !=
              run.local + std::max(run.nlocal, 0))
            continue;
          if (run.nlocal == kMaxLocalClasses)
            run.nlocal = -1; // too many: gathered
          else
            run.local[run.nlocal++] = c;
        }
        run.nlocal = std::max(run.nlocal, 0);
      }
      runs.push_back(std::move(merged));
    }
}

namespace {

// Sum of the gathered components in mirror pairs (see stencil.hpp): the order matters for the
// exact mirror symmetry and must be the same in both kernels.
inline double pair_sum(const double* g, int ndir) {
  double s = (g[0] + g[1]) + g[2] + g[3];
  if (ndir == 8)
    s += (g[4] + g[5]) + (g[6] + g[7]);
  return s;
}

// Gather for one site through the neighbour table (reference kernel; also the fast kernel's
// path for the first and last row of a body, where grid offsets would leave the body).
inline void gather_site(Lattice& lat, std::size_t p) {
  const int ndir = lat.ndir();
  double gx[8] = {0, 0, 0, 0, 0, 0, 0, 0}, gy[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  for (int d = 0; d < ndir; ++d) {
    const std::int32_t q = lat.neighbour[p * ndir + d];
    if (q == kNoSite)
      continue;
    const double c = lat.coef[lat.bond_index(p, d)];
    gx[d] = c * (lat.x[q] - lat.x[p]);
    gy[d] = c * (lat.y[q] - lat.y[p]);
  }
  lat.fx[p] = pair_sum(gx, ndir);
  lat.fy[p] = pair_sum(gy, ndir);
}

// Updates the bond in 'slot' of site p, whose partner is q, with update_bond(); stores its
// force/length and returns 1 when it broke now. Shared by the reference kernel and the fast
// kernel's general-law path.
inline std::size_t update_one_bond(Lattice& lat, const BondLawOptions& law, std::size_t p, int slot,
                                   std::size_t q) {
  const std::size_t b = lat.bond(p, slot);
  if (lat.bond_flags[b] != kBondLive) {
    lat.coef[b] = 0.0;
    return 0;
  }
  const double dx = lat.x[q] - lat.x[p];
  const double dy = lat.y[q] - lat.y[p];
  const double l = std::sqrt(dx * dx + dy * dy);
  const double f = update_bond(lat.bond_classes[lat.bond_class[b]], law, l, lat.rest_m[b],
                               lat.alpha_m[b], lat.bond_flags[b]);
  lat.coef[b] = f / l;
  return (lat.bond_flags[b] & kBondBroken) ? 1 : 0;
}

// The seam's bonds (Lattice::seam) with update_bond(), their partner one period away: a short
// serial loop in a fixed order after the grid pass, which left them alone (kBondSeam). Their
// force / length goes to seam_coef, never to coef, so the grid gather adds nothing for them.
std::size_t update_seam_bonds(Lattice& lat) {
  if (lat.seam.empty() || !body_has_active_site(lat, lat.bodies[lat.body[lat.seam[0].owner]]))
    return 0;
  const BondLawOptions law = lat.spec.law;
  std::size_t broken = 0;
  for (std::size_t k = 0; k < lat.seam.size(); ++k) {
    const SeamBond& sb = lat.seam[k];
    std::uint8_t& flags = lat.bond_flags[sb.bond];
    if (!bond_is_live(flags)) {
      lat.seam_coef[k] = 0.0;
      continue;
    }
    const double dx = (lat.x[sb.partner] + sb.shift_x_m) - lat.x[sb.owner];
    const double dy = lat.y[sb.partner] - lat.y[sb.owner];
    const double l = std::sqrt(dx * dx + dy * dy);
    const double f = update_bond(lat.bond_classes[lat.bond_class[sb.bond]], law, l,
                                 lat.rest_m[sb.bond], lat.alpha_m[sb.bond], flags);
    lat.seam_coef[k] = f / l;
    broken += (flags & kBondBroken) ? 1 : 0;
  }
  return broken;
}

// Adds the seam bonds' forces to both ends, after the gather has written fx, fy.
void add_seam_forces(Lattice& lat) {
  if (lat.seam.empty() || !body_has_active_site(lat, lat.bodies[lat.body[lat.seam[0].owner]]))
    return;
  for (std::size_t k = 0; k < lat.seam.size(); ++k) {
    const double c = lat.seam_coef[k];
    if (c == 0.0)
      continue;
    const SeamBond& sb = lat.seam[k];
    const double gx = c * ((lat.x[sb.partner] + sb.shift_x_m) - lat.x[sb.owner]);
    const double gy = c * (lat.y[sb.partner] - lat.y[sb.owner]);
    lat.fx[sb.owner] += gx;
    lat.fy[sb.owner] += gy;
    lat.fx[sb.partner] -= gx;
    lat.fy[sb.partner] -= gy;
  }
}

} // namespace

bool body_has_active_site(const Lattice& lat, const Body& b) {
  const std::uint8_t* a = lat.active.data() + b.first_site;
  return std::find(a, a + b.size(), std::uint8_t(1)) != a + b.size();
}

namespace {

// Per site: 1 when its body takes part in the force evaluation (body_has_active_site).
std::vector<std::uint8_t> site_takes_part(const Lattice& lat) {
  std::vector<std::uint8_t> part(lat.size(), 1);
  for (const Body& b : lat.bodies)
    if (!body_has_active_site(lat, b))
      std::fill_n(part.begin() + std::ptrdiff_t(b.first_site), b.size(), std::uint8_t(0));
  return part;
}

void zero_forces(Lattice& lat, std::size_t lo, std::size_t hi) {
  std::fill(lat.fx.begin() + std::ptrdiff_t(lo), lat.fx.begin() + std::ptrdiff_t(hi), 0.0);
  std::fill(lat.fy.begin() + std::ptrdiff_t(lo), lat.fy.begin() + std::ptrdiff_t(hi), 0.0);
}

} // namespace

std::size_t update_bonds_reference(Lattice& lat) {
  const std::size_t n = lat.size();
  const int nown = lat.nown();
  const int ndir = lat.ndir();
  const BondLawOptions law = lat.spec.law;
  const std::vector<std::uint8_t> part = site_takes_part(lat);
  auto site = [&](std::size_t p) {
    std::size_t b = 0;
    if (!part[p])
      return b;
    for (int slot = 0; slot < nown; ++slot) {
      // An absent bond has no partner: its flags are not live, so q is not used.
      const std::int32_t q = lat.neighbour[p * ndir + kSlotDirection[slot]];
      b += update_one_bond(lat, law, p, slot, q == kNoSite ? p : std::size_t(q));
    }
    return b;
  };
  std::size_t broken = 0;
  if (!share_loop(n, kParallelMin)) {
    for (std::size_t p = 0; p < n; ++p)
      broken += site(p);
  } else {
#pragma omp parallel for schedule(static) reduction(+ : broken)
    for (std::size_t p = 0; p < n; ++p)
      broken += site(p);
  }
  broken += update_seam_bonds(lat);
  parallel_for(n, [&](std::size_t p) {
    if (part[p])
      gather_site(lat, p);
    else
      lat.fx[p] = lat.fy[p] = 0.0;
  });
  add_seam_forces(lat);
  return broken;
}

namespace {

// The bond loop proper works on one block of at most kBondBlock bonds whose byte-wide flags and
// classes have been widened to 64 bits: a loop that touches a uint8 array is vectorised with 32
// (AVX2) or 64 (AVX-512) lanes, eight registers per double, and spills (issue 18). With only
// doubles and 64-bit integers in it the loop runs four (or eight) bonds per vector.
inline constexpr std::size_t kBondBlock = 256;

// A mixed run's parameters, one entry per class it holds (ClassRun::local), in the order of
// BondClassTable's arrays.
struct LocalClasses {
  double ke[kMaxLocalClasses], H[kMaxLocalClasses], fy0[kMaxLocalClasses], L[kMaxLocalClasses],
      efL[kMaxLocalClasses], inv[kMaxLocalClasses], th[kMaxLocalClasses], kc[kMaxLocalClasses],
      ecf[kMaxLocalClasses], efh[kMaxLocalClasses], fi[kMaxLocalClasses];
};

LocalClasses local_classes(const BondClassTable& t, const ClassRun& run) {
  LocalClasses l{};
  for (int k = 0; k < kMaxLocalClasses; ++k) {
    // Unused entries repeat the first class: a select never picks them.
    const std::size_t c = run.local[k < run.nlocal ? k : 0];
    l.ke[k] = t.k_e[c];
    l.H[k] = t.H[c];
    l.fy0[k] = t.f_y0[c];
    l.L[k] = t.L[c];
    l.efL[k] = t.eps_f_L[c];
    l.inv[k] = t.inv_ke_plus_H[c];
    l.th[k] = t.thesis_hardening[c];
    l.kc[k] = t.k_c[c];
    l.ecf[k] = t.eps_cf_half[c];
    l.efh[k] = t.eps_f_half[c];
    l.fi[k] = t.f_interface[c];
  }
  return l;
}

// A bond's parameter: the uniform run's constant (NL = 1), one of a mixed run's NL classes by
// selects on its local index (NL = 2..4), or gathered from the table by its class (NL = 0). The
// value is the same double either way.
template <int NL>
inline double param(double uniform, const double* __restrict table, const double* local,
                    std::int64_t c) {
  if constexpr (NL == 1)
    return uniform;
  else if constexpr (NL == 0)
    return table[c];
  else {
    double v = local[0];
    v = c == 1 ? local[1] : v;
    if constexpr (NL > 2)
      v = c == 2 ? local[2] : v;
    if constexpr (NL > 3)
      v = c == 3 ? local[3] : v;
    return v;
  }
}

template <bool Symmetric, int NL, bool Thesis, bool Unlike>
void bond_block(std::size_t begin, std::size_t end, std::size_t off, const double* __restrict x,
                const double* __restrict y, double* __restrict rest, double* __restrict alpha,
                double* __restrict coef, const std::int64_t* __restrict live_b,
                const std::int64_t* __restrict cls_b, std::int64_t* __restrict breaks_b,
                const BondClassTable& t, int uc, const LocalClasses& local) {
  constexpr bool Uniform = NL == 1;
  LocalClasses
      lc; // on this frame, so the loop's loads cannot alias its stores; only NL >= 2 reads it
  if constexpr (NL >= 2)
    lc = local;
  const double* __restrict ke_t = t.k_e.data();
  const double* __restrict H_t = t.H.data();
  const double* __restrict fy0_t = t.f_y0.data();
  const double* __restrict L_t = t.L.data();
  const double* __restrict efL_t = t.eps_f_L.data();
  const double* __restrict inv_t = t.inv_ke_plus_H.data();
  const double* __restrict th_t = t.thesis_hardening.data();
  const double* __restrict kc_t = t.k_c.data();
  const double* __restrict ecf_t = t.eps_cf_half.data();
  const double* __restrict efh_t = t.eps_f_half.data();
  const double* __restrict fi_t = t.f_interface.data();
  // Loop constants for a uniform range (loaded once: the vectorizer will not hoist them).
  const int u = Uniform ? uc : 0;
  const double ke_u = ke_t[u], H_u = H_t[u], fy0_u = fy0_t[u], L_u = L_t[u], efL_u = efL_t[u],
               inv_u = inv_t[u], th_u = th_t[u], kc_u = kc_t[u], ecf_u = ecf_t[u], efh_u = efh_t[u],
               fi_u = fi_t[u];
#pragma omp simd
  for (std::size_t p = begin; p < end; ++p) {
    const std::size_t i = p - begin;
    const std::size_t q = p + off;
    const double dx = x[q] - x[p];
    const double dy = y[q] - y[p];
    const double l = std::sqrt(dx * dx + dy * dy);
    const std::int64_t c = Uniform ? 0 : cls_b[i];
    const double ke = param<NL>(ke_u, ke_t, lc.ke, c);
    const double H = param<NL>(H_u, H_t, lc.H, c);
    const double fy0 = param<NL>(fy0_u, fy0_t, lc.fy0, c);
    const double L = param<NL>(L_u, L_t, lc.L, c);
    const double efL = param<NL>(efL_u, efL_t, lc.efL, c);
    const double inv = param<NL>(inv_u, inv_t, lc.inv, c);
    const double th = param<NL>(th_u, th_t, lc.th, c);
    const double r0 = rest[p], a0 = alpha[p];
    const bool live = live_b[i] != 0;
    double f = ke * (l - r0);
    const double sign = f > 0.0 ? 1.0 : -1.0;
    const double abs_f = f * sign;
    double r1, a1;
    if constexpr (Thesis) {
      const double u_y = fy0 / ke + th * a0;
      const double uu = abs_f / ke;
      const bool over = live & (Symmetric | (f > 0.0)) & (uu > u_y);
      const double excess = over ? uu - u_y : 0.0;
      r1 = r0 + sign * excess;
      a1 = a0 + excess;
      f = over ? ke * (l - r1) : f;
    } else {
      const double f_y = fy0 + H * a0;
      const bool over = live & (Symmetric | (f > 0.0)) & (abs_f > f_y);
      const double dgamma = over ? (abs_f - f_y) * inv : 0.0;
      r1 = r0 + sign * dgamma;
      a1 = a0 + dgamma;
      f -= sign * ke * dgamma;
      (void)th;
    }
    bool breaks = (l - L) > efL;
    if constexpr (Unlike) {
      // Unlike bond: the split of the stretch between the elastic half c and the half m
      // follows from the force (bond_law.hpp); either half or the interface may fail.
      const double kc = param<NL>(kc_u, kc_t, lc.kc, c);
      const double ecf = param<NL>(ecf_u, ecf_t, lc.ecf, c);
      const double efh = param<NL>(efh_u, efh_t, lc.efh, c);
      const double fi = param<NL>(fi_u, fi_t, lc.fi, c);
      const double dl_c = f / kc;
      const double dl_m = (l - L) - dl_c;
      breaks = breaks | (dl_c >= ecf) | (dl_m >= efh) | (f >= fi);
    }
    // A bond that is not live takes no plastic step, so r1 = r0 + (+-0) and a1 = a0 + 0 are r0
    // and a0 to the bit (both are positive or +0): the stores need no select, which GCC would
    // make a masked store (slow on AMD cores) or a branch.
    rest[p] = r1;
    alpha[p] = a1;
    // Divide unconditionally: a division under a condition may trap, so GCC would not
    // if-convert (and vectorize) the loop.
    const double f_over_l = f / l;
    coef[p] = (live & !breaks) ? f_over_l : 0.0;
    breaks_b[i] = std::int64_t(live & breaks);
  }
}

// Pass 1 for one slot of one body over sites [begin, end), neighbour at p + off.
// Default law (return mapping, total-strain fracture, like bonds): branch-free form of
// update_bond(). With dgamma = 0 the updates add exact zeros, so the values are the same bits
// as update_bond's branches produce.
// NL = 1: every bond of the range has class 'uc', so its parameters are loop constants
// instead of gathers; NL = 2..4: the run's few classes (run.local) picked by selects; NL = 0:
// gathered per bond.
// Thesis: the thesis code's update (Plasticity::thesis) instead of the return mapping.
template <bool Symmetric, int NL, bool Thesis, bool Unlike>
std::size_t slot_chunk_default(std::size_t begin, std::size_t end, std::size_t off,
                               const double* __restrict x, const double* __restrict y,
                               double* __restrict rest, double* __restrict alpha,
                               double* __restrict coef, std::uint8_t* __restrict flags,
                               const std::uint8_t* __restrict cls, const BondClassTable& t,
                               const ClassRun& run) {
  LocalClasses lc; // only NL >= 2 reads it
  if constexpr (NL >= 2)
    lc = local_classes(t, run);
  const std::uint8_t l1 = run.local[1], l2 = run.local[2], l3 = run.local[3];
  std::int64_t live_b[kBondBlock], cls_b[kBondBlock], breaks_b[kBondBlock];
  std::size_t broken = 0;
  for (std::size_t b = begin; b < end; b += kBondBlock) {
    const std::size_t e = end - b < kBondBlock ? end : b + kBondBlock;
    for (std::size_t p = b; p < e; ++p) {
      live_b[p - b] = flags[p] == kBondLive;
      if constexpr (NL == 0)
        cls_b[p - b] = cls[p];
      else if constexpr (NL >= 2) // the local index; an absent bond's (any) takes entry 0
        cls_b[p - b] = std::int64_t(cls[p] == l1) + (NL > 2 ? 2 * std::int64_t(cls[p] == l2) : 0) +
                       (NL > 3 ? 3 * std::int64_t(cls[p] == l3) : 0);
    }
    bond_block<Symmetric, NL, Thesis, Unlike>(b, e, off, x, y, rest, alpha, coef, live_b, cls_b,
                                              breaks_b, t, run.cls, lc);
    for (std::size_t p = b; p < e; ++p) {
      // Arithmetic, not a select: GCC turns 'c ? f | broken : f' into a conditional byte
      // store, which AVX2 cannot mask, and then leaves the loop scalar.
      flags[p] = std::uint8_t(flags[p] | std::uint8_t(breaks_b[p - b] * kBondBroken));
      broken += std::size_t(breaks_b[p - b]);
    }
  }
  return broken;
}

// Pass 1 for one slot of one body with the default law: each chunk of the slot's range is cut
// at its class runs, and each piece runs the kernel for its kind (one class or mixed, with or
// without unlike bonds). The pieces write disjoint bonds, so the cuts do not change any value.
template <bool Symmetric, bool Thesis>
std::size_t slot_pass_default(Lattice& lat, const BondClassTable& t, int slot,
                              const std::vector<ClassRun>& runs, const SlotRange& r) {
  const std::size_t n = lat.size();
  const std::size_t o = std::size_t(slot) * n;
  double* rest = lat.rest_m.data() + o;
  double* alpha = lat.alpha_m.data() + o;
  double* coef = lat.coef.data() + o;
  std::uint8_t* flags = lat.bond_flags.data() + o;
  const std::uint8_t* cls = lat.bond_class.data() + o;
  const double* x = lat.x.data();
  const double* y = lat.y.data();
  return chunked_count(r.lo, r.hi, [&](std::size_t b, std::size_t e) {
    std::size_t count = 0;
    auto it = std::upper_bound(runs.begin(), runs.end(), b,
                               [](std::size_t p, const ClassRun& run) { return p < run.end; });
    for (; it != runs.end() && it->begin < e; ++it) {
      const std::size_t pb = std::max(b, it->begin), pe = std::min(e, it->end);
      auto piece = [&](auto nl, auto unlike) {
        constexpr int NL = decltype(nl)::value;
        constexpr bool Un = decltype(unlike)::value;
        return slot_chunk_default<Symmetric, NL, Thesis, Un>(pb, pe, r.off, x, y, rest, alpha, coef,
                                                             flags, cls, t, *it);
      };
      auto kind = [&](auto unlike) {
        if (it->cls >= 0)
          return piece(std::integral_constant<int, 1>{}, unlike);
        // A short mixed run (a grain's row) does not repay setting up the selects.
        switch (it->end - it->begin < kBondBlock / 4 ? 0 : it->nlocal) {
        case 1: // one class in a short run: the two-class select, both entries alike
        case 2:
          return piece(std::integral_constant<int, 2>{}, unlike);
        case 3:
          return piece(std::integral_constant<int, 3>{}, unlike);
        case 4:
          return piece(std::integral_constant<int, 4>{}, unlike);
        default:
          return piece(std::integral_constant<int, 0>{}, unlike);
        }
      };
      count += it->unlike ? kind(std::true_type{}) : kind(std::false_type{});
    }
    return count;
  });
}

// Pass 1 for any law: update_bond() itself, with grid offsets instead of the neighbour table.
std::size_t slot_pass_general(Lattice& lat, int slot, std::size_t begin, std::size_t end,
                              std::size_t off) {
  const BondLawOptions law = lat.spec.law;
  std::size_t broken = 0;
  const std::size_t n = end > begin ? end - begin : 0;
  if (!share_loop(n, kParallelMin)) {
    for (std::size_t p = begin; p < end; ++p)
      broken += update_one_bond(lat, law, p, slot, p + off);
    return broken;
  }
#pragma omp parallel for schedule(static) reduction(+ : broken)
  for (std::size_t p = begin; p < end; ++p)
    broken += update_one_bond(lat, law, p, slot, p + off);
  return broken;
}

// Pass 2 over sites [begin, end) of a body whose 8 (or 4) neighbours all lie inside the body
// at grid offsets; edge columns wrap to sites of the neighbouring row, whose bond there is
// absent (coef 0), so they contribute exact zeros.
template <int NDIR>
void gather_chunk(std::size_t begin, std::size_t end, std::size_t nx, std::size_t n,
                  const double* __restrict x, const double* __restrict y,
                  const double* __restrict c0, double* __restrict fx, double* __restrict fy) {
  const double* c1 = c0 + n;
  const double* c2 = c0 + 2 * n;
  const double* c3 = c0 + 3 * n;
#pragma omp simd
  for (std::size_t p = begin; p < end; ++p) {
    const double xp = x[p], yp = y[p];
    // Directions in kDirections order: +x, -x, +y, -y, +x+y, -x+y, +x-y, -x-y.
    const double k0 = c0[p], k1 = c0[p - 1], k2 = c1[p], k3 = c1[p - nx];
    double sx = (k0 * (x[p + 1] - xp) + k1 * (x[p - 1] - xp)) + k2 * (x[p + nx] - xp) +
                k3 * (x[p - nx] - xp);
    double sy = (k0 * (y[p + 1] - yp) + k1 * (y[p - 1] - yp)) + k2 * (y[p + nx] - yp) +
                k3 * (y[p - nx] - yp);
    if constexpr (NDIR == 8) {
      const double k4 = c2[p], k5 = c3[p], k6 = c3[p - nx + 1], k7 = c2[p - nx - 1];
      sx += (k4 * (x[p + nx + 1] - xp) + k5 * (x[p + nx - 1] - xp)) +
            (k6 * (x[p - nx + 1] - xp) + k7 * (x[p - nx - 1] - xp));
      sy += (k4 * (y[p + nx + 1] - yp) + k5 * (y[p + nx - 1] - yp)) +
            (k6 * (y[p - nx + 1] - yp) + k7 * (y[p - nx - 1] - yp));
    }
    fx[p] = sx;
    fy[p] = sy;
  }
}

// Pass 2 over sites [begin, end) of a body whose 8 (or 4) neighbours all lie inside the body
// at grid offsets; edge columns wrap to sites of the neighbouring row, whose bond there is
// absent (coef 0), so they contribute exact zeros.
template <int NDIR>
void gather_interior(Lattice& lat, std::size_t begin, std::size_t end, std::size_t nx) {
  const std::size_t n = lat.size();
  const double* x = lat.x.data();
  const double* y = lat.y.data();
  const double* c0 = lat.coef.data();
  double* fx = lat.fx.data();
  double* fy = lat.fy.data();
  chunked_for(begin, end, [&](std::size_t b, std::size_t e) {
    gather_chunk<NDIR>(b, e, nx, n, x, y, c0, fx, fy);
  });
}

} // namespace

namespace {

// Pass 1 for the bonds owned by sites [lo, hi) of body 'bi': each slot's range clipped to it.
std::size_t update_body_bonds(Lattice& lat, const BondClassTable& table, std::size_t bi,
                              std::size_t lo, std::size_t hi) {
  const int nown = lat.nown();
  const bool default_law = lat.spec.law.fracture == FractureCriterion::total_strain;
  const bool thesis = lat.spec.law.plasticity == Plasticity::thesis;
  const bool symmetric = lat.spec.law.yield == YieldMode::symmetric;
  std::size_t broken = 0;
  for (int slot = 0; slot < nown; ++slot) {
    SlotRange r = slot_range(lat.bodies[bi], slot, nown);
    r.lo = std::max(r.lo, lo);
    r.hi = std::min(r.hi, hi);
    if (r.lo >= r.hi)
      continue;
    if (!default_law) {
      broken += slot_pass_general(lat, slot, r.lo, r.hi, r.off);
      continue;
    }
    const std::vector<ClassRun>& runs = table.runs[bi * 4 + std::size_t(slot)];
    if (thesis)
      broken += symmetric ? slot_pass_default<true, true>(lat, table, slot, runs, r)
                          : slot_pass_default<false, true>(lat, table, slot, runs, r);
    else
      broken += symmetric ? slot_pass_default<true, false>(lat, table, slot, runs, r)
                          : slot_pass_default<false, false>(lat, table, slot, runs, r);
  }
  return broken;
}

// Pass 2 for sites [lo, hi) through the neighbour table: the fast kernel's path for a body's
// first and last nx + 1 sites. The same sums as gather_site() (absent bonds add exact +0), but
// with the direction loop unrolled and the arrays read through local pointers: gather_site()'s
// out-of-line bond_index() call and partial-store reloads made these few rows cost more than
// the whole vectorised interior of a wear specimen (16 % of a run against 11 %).
template <int NDIR> void gather_edge_sites(Lattice& lat, std::size_t lo, std::size_t hi) {
  const std::size_t n = lat.size();
  const double* __restrict x = lat.x.data();
  const double* __restrict y = lat.y.data();
  const double* __restrict coef = lat.coef.data();
  const std::int32_t* __restrict nb = lat.neighbour.data();
  double* __restrict fx = lat.fx.data();
  double* __restrict fy = lat.fy.data();
  for (std::size_t p = lo; p < hi; ++p) {
    const double xp = x[p], yp = y[p];
    double gx[NDIR], gy[NDIR];
#pragma GCC unroll 8
    for (int d = 0; d < NDIR; ++d) {
      const std::int32_t q = nb[p * NDIR + std::size_t(d)];
      // An absent neighbour reads the site's own entries; the product is then replaced by 0.
      const std::size_t qs = q == kNoSite ? p : std::size_t(q);
      const std::size_t owner = kOwns[std::size_t(d)] ? p : qs;
      const double c = coef[std::size_t(kOwnedSlot[std::size_t(d)]) * n + owner];
      gx[d] = q == kNoSite ? 0.0 : c * (x[qs] - xp);
      gy[d] = q == kNoSite ? 0.0 : c * (y[qs] - yp);
    }
    fx[p] = pair_sum(gx, NDIR);
    fy[p] = pair_sum(gy, NDIR);
  }
}

void gather_edge_sites(Lattice& lat, std::size_t lo, std::size_t hi) {
  if (lo >= hi)
    return;
  if (lat.ndir() == 8)
    gather_edge_sites<8>(lat, lo, hi);
  else
    gather_edge_sites<4>(lat, lo, hi);
}

// Pass 2 for sites [lo, hi) of body b: interior sites by grid offsets, the first and last
// nx + 1 sites of the body through the neighbour table.
void gather_body(Lattice& lat, const Body& b, std::size_t lo, std::size_t hi) {
  const std::size_t first = b.first_site, last = b.first_site + b.size();
  const std::size_t nx = std::size_t(b.nx);
  std::size_t inner_lo = first + nx + 1;
  std::size_t inner_hi = last > nx + 1 ? last - nx - 1 : first;
  if (!(b.ny >= 3 && b.nx >= 2 && inner_lo < inner_hi))
    inner_lo = inner_hi = last;
  const std::size_t a = std::clamp(inner_lo, lo, hi), e = std::clamp(inner_hi, lo, hi);
  gather_edge_sites(lat, lo, a);
  if (a < e) {
    if (lat.ndir() == 8)
      gather_interior<8>(lat, a, e, nx);
    else
      gather_interior<4>(lat, a, e, nx);
  }
  gather_edge_sites(lat, std::max(a, e), hi);
}

} // namespace

std::size_t update_bonds_fast(Lattice& lat, const BondClassTable& table) {
  std::size_t broken = 0;
  // The check is a few byte reads per body (it stops at the first active site).
  for (std::size_t bi = 0; bi < lat.bodies.size(); ++bi) {
    const Body& b = lat.bodies[bi];
    if (body_has_active_site(lat, b))
      broken += update_body_bonds(lat, table, bi, b.first_site, b.first_site + b.size());
  }
  broken += update_seam_bonds(lat);
  for (const Body& b : lat.bodies) {
    if (body_has_active_site(lat, b))
      gather_body(lat, b, b.first_site, b.first_site + b.size());
    else
      zero_forces(lat, b.first_site, b.first_site + b.size());
  }
  add_seam_forces(lat);
  return broken;
}

bool bodies_tile_sites(const Lattice& lat) {
  std::size_t next = 0;
  for (const Body& b : lat.bodies) {
    if (b.first_site != next)
      return false;
    next += b.size();
  }
  return next == lat.size();
}

namespace {

// One thread's share of a body's fused sweep: moves sites [lo, hi) strip by strip, updates the
// bonds of [lo, update_hi) and gathers the forces of [gather_lo, update_hi), each as soon as
// every site it reads has moved (a bond's partner is at most nx + 1 sites past its owner; a
// site's gather reads positions as far and coefficients of owners up to itself). The whole
// body on one thread is lo = gather_lo = first, hi = update_hi = last.
std::size_t fused_sweep(Lattice& lat, const BondClassTable& table, std::size_t bi, std::size_t lo,
                        std::size_t hi, std::size_t update_hi, std::size_t gather_lo,
                        const SiteMove& move, double& largest_move2) {
  const Body& b = lat.bodies[bi];
  const std::size_t lag = std::size_t(b.nx) + 1;
  const std::size_t strip = std::max<std::size_t>(kFusedStripRows * std::size_t(b.nx), 2 * lag);
  std::size_t broken = 0, done = lo;
  for (std::size_t a = lo; a < hi;) {
    const std::size_t e = std::min(hi, a + strip);
    largest_move2 = std::max(largest_move2, move(a, e));
    const std::size_t ready =
        e == hi ? update_hi : std::min(update_hi, e - lo > lag ? e - lag : lo);
    if (ready > done) {
      broken += update_body_bonds(lat, table, bi, done, ready);
      const std::size_t g = std::max(done, gather_lo);
      if (ready > g)
        gather_body(lat, b, g, ready);
      done = ready;
    }
    a = e;
  }
  return broken;
}

// The parts a body's fused sweep is shared in: whole rows, at least kFusedRowsPerPart each, so
// that the seams' work (two lags of sites around each) never overlaps; 1 = on this thread.
std::size_t fused_parts(const Body& b) {
  if (in_parallel())
    return 1;
  return std::max<std::size_t>(
      1, std::min(std::size_t(max_threads()), std::size_t(b.ny) / kFusedRowsPerPart));
}

// The body's sweep shared among 'parts' threads, each taking a band of rows. A band's last lag
// sites cannot update their bonds, nor its first lag sites gather, until the next and the
// previous band have moved; after a barrier each seam's thread finishes them: the bonds of the
// lag sites below the seam, then the gather of the lag sites on either side of it. Every site
// and bond still sees the same operations on the same values, so the bits are those of the
// serial sweep for any number of threads.
std::size_t fused_sweep_shared(Lattice& lat, const BondClassTable& table, std::size_t bi,
                               std::size_t parts, const SiteMove& move, double& largest_move2) {
  const Body& b = lat.bodies[bi];
  const std::size_t nx = std::size_t(b.nx), first = b.first_site, last = first + b.size();
  const std::size_t lag = nx + 1;
  auto seam = [&](std::size_t k) { // the first site of part k; seam(parts) = last
    return first + nx * ((std::size_t(b.ny) * k) / parts);
  };
  std::vector<std::size_t> broken(parts, 0);
  std::vector<double> largest(parts, 0.0);
#pragma omp parallel num_threads(int(parts))
  {
    // The team may be smaller than asked (OMP_DYNAMIC, a thread limit): a thread then takes
    // several bands, in turn, in either phase.
    const std::size_t team = std::size_t(omp_get_num_threads());
    const std::size_t me = std::size_t(omp_get_thread_num());
    for (std::size_t k = me; k < parts; k += team) {
      const std::size_t lo = seam(k), hi = seam(k + 1);
      const bool top = k + 1 == parts;
      broken[k] = fused_sweep(lat, table, bi, lo, hi, top ? last : hi - lag,
                              k == 0 ? first : lo + lag, move, largest[k]);
    }
#pragma omp barrier
    for (std::size_t k = me; k + 1 < parts; k += team) {
      const std::size_t s = seam(k + 1);
      broken[k] += update_body_bonds(lat, table, bi, s - lag, s);
      gather_body(lat, b, s - lag, s + lag);
    }
  }
  std::size_t total = 0;
  for (std::size_t k = 0; k < parts; ++k) {
    total += broken[k];
    largest_move2 = std::max(largest_move2, largest[k]);
  }
  return total;
}

} // namespace

std::size_t move_and_update_bonds(Lattice& lat, const BondClassTable& table, const SiteMove& move,
                                  double& largest_move2) {
  std::size_t broken = 0;
  largest_move2 = 0.0;
  for (std::size_t bi = 0; bi < lat.bodies.size(); ++bi) {
    const Body& b = lat.bodies[bi];
    const std::size_t first = b.first_site, last = b.first_site + b.size();
    if (!body_has_active_site(lat, b)) {
      largest_move2 = std::max(largest_move2, move(first, last));
      zero_forces(lat, first, last);
      continue;
    }
    const std::size_t parts = fused_parts(b);
    broken += parts > 1
                  ? fused_sweep_shared(lat, table, bi, parts, move, largest_move2)
                  : fused_sweep(lat, table, bi, first, last, last, first, move, largest_move2);
  }
  return broken;
}

} // namespace msdm
