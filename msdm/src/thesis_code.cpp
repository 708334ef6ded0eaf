// The thesis program's behaviour, section by section of shared/spec/thesis_code.md. Comments
// name the section a block implements; where the program does something odd, the comment says
// what and which switch changes it.
#include "msdm/thesis_code.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fmt/format.h>
#include <stdexcept>

namespace msdm {

// --- switches ---------------------------------------------------------------------------------

const std::vector<SwitchInfo>& thesis_code_switch_info() {
  static const std::vector<SwitchInfo> info = {
      {"Q1", "particle scope of contact and internal forces", {"local", "global"}},
      {"Q2", "metal sub-steps per sand step", {"per_particle", "once"}},
      {"Q3", "scratch slots 3 and 4 between bond copies", {"kept", "reset"}},
      {"Q4", "internal force of a surface site", {"in_y2_block", "after_block"}},
      {"Q5", "region of the wear count ed", {"literal", "whole", "intent"}},
      {"Q6", "deletion of sites risen above the surface", {"literal", "off", "threshold"}},
      {"Q7", "load outside the contact", {"nan", "clamp"}},
      {"Q8", "counter fg of isolated top-row sand sites", {"global", "per_particle"}},
      {"Q9",
       "sand bond oddities (broken copies repel, two special copies)",
       {"literal", "regular"}},
      {"Q10", "horizontal deviation velocity of the sand", {"live", "dead"}},
      {"Q11", "release of the sand particles", {"literal", "sequential"}},
      {"Q12", "contact search region", {"literal", "whole"}},
  };
  return info;
}

namespace {
template <class E> std::uint8_t& raw(E& e) {
  return reinterpret_cast<std::uint8_t&>(e);
}
std::uint8_t* switch_field(ThesisCodeSwitches& s, std::size_t k) {
  std::uint8_t* f[] = {&raw(s.q1), &raw(s.q2), &raw(s.q3), &raw(s.q4),  &raw(s.q5),  &raw(s.q6),
                       &raw(s.q7), &raw(s.q8), &raw(s.q9), &raw(s.q10), &raw(s.q11), &raw(s.q12)};
  return k < 12 ? f[k] : nullptr;
}
} // namespace

std::string switch_value(const ThesisCodeSwitches& s, std::size_t k) {
  ThesisCodeSwitches copy = s;
  return thesis_code_switch_info()[k].values[*switch_field(copy, k)];
}

bool set_switch(ThesisCodeSwitches& s, std::size_t k, const std::string& value) {
  const std::vector<const char*>& v = thesis_code_switch_info()[k].values;
  for (std::size_t a = 0; a < v.size(); ++a)
    if (value == v[a]) {
      *switch_field(s, k) = std::uint8_t(a);
      return true;
    }
  return false;
}

bool ThesisCodeSwitches::all_literal() const {
  ThesisCodeSwitches copy = *this;
  for (std::size_t k = 0; k < 12; ++k)
    if (*switch_field(copy, k) != 0)
      return false;
  return particles == 6;
}

// --- input (section 2) --------------------------------------------------------------------------

long round_half_away(double x) {
  return std::lround(x); // halfway cases away from zero, as Pascal's round
}

ThesisCodeInput thesis_code_input(double E_Pa, double sigma_y_Pa, double sigma_T_Pa, double eps_f,
                                  double rho_kg_m3) {
  constexpr double unit = 100e9; // the program's stress unit, 100 GPa
  const double eps_y = sigma_y_Pa / E_Pa;
  ThesisCodeInput in;
  in.text = fmt::format("{:.4f} {:.6f} {:.7f} {:.4f} {:.2f}", E_Pa / unit,
                        (sigma_T_Pa - sigma_y_Pa) / (eps_f - eps_y) / unit, 1.0 + eps_y,
                        1.0 + eps_f, rho_kg_m3 / 1000.0);
  // Parsed back as the program reads its input line: the decimal text, not the formulas' bits.
  const char* p = in.text.c_str();
  char* end = nullptr;
  double* fields[] = {&in.Eem, &in.Epm, &in.Km, &in.Kmf, &in.Ro};
  for (double* f : fields) {
    *f = std::strtod(p, &end);
    p = end;
  }
  return in;
}

// --- set-up (sections 3 and 4) ----------------------------------------------------------------

ThesisCodeReplica::ThesisCodeReplica(const ThesisCodeInput& in, double Fnn,
                                     const ThesisCodeSwitches& sw)
    : in_(in), Fnn_(Fnn), sw_(sw) {
  if (sw_.particles < 1 || sw_.particles > 1000)
    throw std::invalid_argument("the particle count must be in [1, 1000]");
  if (sw_.q11 == ThesisCodeSwitches::Release::sequential &&
      sw_.q1 == ThesisCodeSwitches::Scope::local)
    throw std::invalid_argument("Q11 = \"sequential\" needs Q1 = \"global\": with the literal "
                                "scope every pass would act through particle 1 only");
  dx_ = 2.0 / (3 - 1);
  dt_ = dx_ / 400;
  Mm_ = 0.07547 * in_.Ro;
  V_ = L0x_ * ks_;
  Msd_ = (2 * Ees_ * in_.Eem) / (Ees_ + in_.Eem);
  Lfm_ = dx_ * in_.Kmf;
  O_ = double(round_half_away(double(NXm) / 2));
  RX4_ = double(NXm) / 12;
  ad_ = double(round_half_away(29 * std::sqrt(Fnn_)));
  qq_ = int(round_half_away(O_ + ad_));
  qq1_ = int(round_half_away(O_ - ad_));
  Fm_ = -(1.2 * std::sqrt(Fnn_)) / 5;
  if (2 * ad_ > NXm)
    throw std::invalid_argument("this is an error, Please reduce the value of Cd");

  m_.assign(std::size_t(NXm + 2) * (NYm + 2), MetalSite{});
  for (int i = 1; i <= NXm; ++i)
    for (int j = 1; j <= NYm; ++j) {
      MetalSite& s = m_[mi(i, j)];
      s.R0 = {double(i), double(NYm + 1 - j)};
      for (BondCopy& b : s.copy) {
        b.flag = 1;
        b.L0 = L0x_;
        b.Ly = in_.Km * dx_;
        b.W = b.Ly - dx_;
      }
      if (i == NXm)
        s.copy[x1].flag = 0;
      if (j == NYm)
        s.copy[y2].flag = 0;
    }
  s_.assign(std::size_t(sw_.particles + 1) * (NXs + 2) * (NYs + 2), SandSite{});
  for (int p = 1; p <= sw_.particles; ++p)
    for (int i = 1; i <= NXs; ++i)
      for (int j = 1; j <= NYs; ++j)
        s_[si(p, i, j)].R0 = {double(qq_ + (i - 1)), double(NYm + NYs - (j - 1))};
}

bool ThesisCodeReplica::metal_live(const MetalSite& s) const {
  // The program's own liveness test is y <= NYm (false for NaN); without deletion it becomes
  // "not deleted".
  if (sw_.q6 == ThesisCodeSwitches::Deletion::literal)
    return s.R0.y <= NYm;
  return !(s.R0.y == kDeletedAt);
}

void ThesisCodeReplica::reset_slots(bool all) {
  F_[0] = {0.0, 0.0};
  F_[1] = {0.0, 0.0};
  if (all) {
    F_[2] = {0.0, 0.0};
    F_[3] = {0.0, 0.0};
  }
}

// --- the time loop (section 5) -------------------------------------------------------------------

bool ThesisCodeReplica::sand_step() {
  if (ended_)
    return false;
  const bool once = sw_.q2 == ThesisCodeSwitches::SubSteps::once;
  if (sw_.q11 == ThesisCodeSwitches::Release::sequential) {
    // One particle at a time, the metal once per step, each pass on the damaged specimen.
    const bool on = particle_iteration(pass_);
    if (on) {
      ++k_;
      t_ += dt_;
    }
    if (!on || s_[si(pass_, 1, 1)].R0.x <= 1) {
      if (++pass_ > sw_.particles) {
        pass_ = sw_.particles;
        ended_ = true;
        end_ = on ? "E2" : "E1";
        return false;
      }
    }
    ZZ_ = pass_;
    return true;
  }
  for (int g = 1; g <= ZZ_; ++g)
    if (!particle_iteration(g)) {
      ended_ = true;
      end_ = "E1";
      return false;
    }
  if (once) {
    transfer_metal_internal();
    metal_rest_of_substep();
  }
  if (EE_ == dt_ && ZZ_ < sw_.particles) {
    EE_ = 0;
    ZZ_ = ZZ_ + 1;
  }
  k_ = k_ + 1;
  EE_ = EE_ + dt_;
  t_ = t_ + dt_;
  if (e2()) {
    ended_ = true;
    end_ = "E2";
    return false;
  }
  return true;
}

bool ThesisCodeReplica::e2() const {
  return s_[si(last_particle(), 1, 1)].R0.x <= 1;
}

// --- the particle iteration (section 6) ---------------------------------------------------------

bool ThesisCodeReplica::particle_iteration(int p) {
  wheel_depth(p);                       // 6.2
  const double Fny = load_magnitude(p); // 6.3
  apply_load(p, Fny);                   // 6.4-6.6
  integrate_sand(p);                    // 6.7
  for (int i = 1; i <= NXs; ++i)        // 6.8
    for (int j = 1; j <= NYs; ++j) {
      SandSite& s = s_[si(p, i, j)];
      s.Fa = {0.0, 0.0};
      s.F = {0.0, 0.0};
    }
  // 6.9: E1 looks at the last particle (or, released one at a time, at the one passing).
  const int watched = sw_.q11 == ThesisCodeSwitches::Release::sequential ? p : last_particle();
  if (s_[si(watched, 2, 1)].R0.x < qq1_)
    return false;
  sand_bonds(p); // 6.10
  // 6.11: Q1 literal: a local loop variable hides the global one, so every sub-step acts
  // through particle 1.
  const int P = sw_.q1 == ThesisCodeSwitches::Scope::local ? 1 : p;
  contact(P);
  if (sw_.q2 == ThesisCodeSwitches::SubSteps::once &&
      sw_.q11 == ThesisCodeSwitches::Release::literal) {
    transfer_sand_internal(P); // the metal moves once the step's contacts are all in
    return true;
  }
  transfer_metal_internal();
  transfer_sand_internal(P);
  metal_rest_of_substep();
  return true;
}

void ThesisCodeReplica::wheel_depth(int p) {
  const double xa = s_[si(p, 1, 1)].R0.x;
  static constexpr int depth[6] = {8, 6, 4, 2, 1, 0};
  for (int k = 1; k <= 6; ++k) {
    bool in = false;
    if (k == 1)
      in = (xa >= O_ && xa <= O_ + RX4_) || (xa < O_ && xa >= O_ - RX4_);
    else
      in = (xa > O_ + ((k - 1) * RX4_) && xa <= O_ + (k * RX4_)) ||
           (xa < O_ - ((k - 1) * RX4_) && xa >= O_ - (k * RX4_));
    if (in)
      Yt_ = NYm - depth[k - 1]; // the last matching band wins; none: Yt keeps its value
  }
}

double ThesisCodeReplica::load_magnitude(int p) const {
  const double X = s_[si(p, 1, 3)].R0.x - O_;
  double arg = 1 - (X * X) / (ad_ * ad_);
  // Q7 literal: past the exit the root of a negative number is NaN (section 11).
  if (sw_.q7 == ThesisCodeSwitches::OutsideLoad::clamp && arg < 0)
    arg = 0;
  return (Fm_ * std::sqrt(arg)) * ((4.0 / 9.0) * (dx_ * dx_));
}

void ThesisCodeReplica::apply_load(int p, double Fny) {
  auto isolated = [&](int i, int row) {
    const SandSite& s = s_[si(p, i, row)];
    return s.flag[x1] == 0 && s.flag[x2] == 0 && s.flag[y1] == 0 && s.flag[y2] == 0;
  };
  // 6.4: fg counts isolated sites of the scanned row and is never reset (Q8 literal), so one
  // isolated top-row site raises it in every iteration of that particle.
  if (sw_.q8 == ThesisCodeSwitches::Fg::per_particle)
    fg_ = 0;
  sn_ = 1;
  bool skip = false;
restart:
  for (int i = 1; i <= NXs; ++i)
    if (isolated(i, sn_)) {
      fg_ = std::int16_t(fg_ + 1);
      if (fg_ == 3 && sn_ < 3) {
        fg_ = 0;
        sn_ = sn_ + 1;
        goto restart;
      } else if (sn_ == 3) {
        skip = true;
        break;
      }
    }
  // 6.5: Pascal's 'and' binds tighter than 'or': only the y2 term carries sn < 3.
  if (!skip)
    for (int i = 1; i <= NXs; ++i) {
      SandSite& s = s_[si(p, i, sn_)];
      const bool qualifies =
          s.flag[x1] == 1 || s.flag[x2] == 1 || s.flag[y1] == 1 || (s.flag[y2] == 1 && sn_ < 3);
      if (qualifies && s.R0.y > double(Yt_))
        s.Fa.y = s.Fa.y + Fny / double(3 - fg_);
    }
  sn_ = 1; // 6.6
}

void ThesisCodeReplica::integrate_sand(int p) {
  const bool live = sw_.q10 == ThesisCodeSwitches::Deviation::live;
  for (int i = 1; i <= NXs; ++i)
    for (int j = 1; j <= NYs; ++j) {
      SandSite& s = s_[si(p, i, j)];
      const double vx = live ? (s.Fa.x * dt_) / Ms_ + s.V0.x : s.V0.x;
      const double vy = (s.Fa.y * dt_) / Ms_ + s.V0.y;
      s.V0 = {vx, vy};
      s.RN.x = s.R0.x + (vx + Vax_) * dt_;
      s.RN.y = s.R0.y + (vy + Vay_) * dt_;
    }
}

// 6.10: sites in the order i outer, j inner; per site the absent copies' flags, then its copies
// in the listed order, each into its scratch slot.
namespace {
struct SandSiteBonds {
  int i, j;
  std::vector<ThesisCodeReplica::Copy> absent;
  std::vector<ThesisCodeReplica::Copy> copies; // copy k goes to slot k
};
const std::vector<SandSiteBonds>& sand_bond_table() {
  using R = ThesisCodeReplica;
  static const std::vector<SandSiteBonds> t = {
      {1, 1, {R::x2, R::y1}, {R::x1, R::y2}},   {1, 2, {R::x2}, {R::x1, R::y1, R::y2}},
      {1, 3, {R::y2, R::x2}, {R::x1, R::y1}},   {2, 1, {R::y1}, {R::x1, R::x2, R::y2}},
      {2, 2, {}, {R::x1, R::x2, R::y1, R::y2}}, {2, 3, {R::y2}, {R::x1, R::x2, R::y1}},
      {3, 1, {R::x1, R::y1}, {R::x2, R::y2}},   {3, 2, {R::x1}, {R::x2, R::y1, R::y2}},
      {3, 3, {R::x1, R::y2}, {R::x2, R::y1}},
  };
  return t;
}
// Neighbour of (i, j) along a copy: x1 (i+1, j), x2 (i-1, j), y1 (i, j-1), y2 (i, j+1).
constexpr int kDi[4] = {1, -1, 0, 0};
constexpr int kDj[4] = {0, 0, -1, 1};
constexpr ThesisCodeReplica::Copy kPartner[4] = {ThesisCodeReplica::x2, ThesisCodeReplica::x1,
                                                 ThesisCodeReplica::y2, ThesisCodeReplica::y1};
} // namespace

void ThesisCodeReplica::sand_bonds(int p) {
  const bool reset_all = sw_.q3 == ThesisCodeSwitches::Stale::reset;
  for (const SandSiteBonds& b : sand_bond_table()) {
    SandSite& s = s_[si(p, b.i, b.j)];
    for (Copy c : b.absent)
      s.flag[c] = 0;
    reset_slots(reset_all);
    for (std::size_t k = 0; k < b.copies.size(); ++k)
      sand_copy_update(p, b.i, b.j, b.copies[k], int(k));
    Vec f{F_[0].x + F_[1].x, F_[0].y + F_[1].y};
    for (std::size_t k = 2; k < b.copies.size(); ++k)
      f = {f.x + F_[k].x, f.y + F_[k].y};
    s.F = f;
    s.R0 = s.RN;
  }
}

void ThesisCodeReplica::sand_copy_update(int p, int i, int j, Copy c, int slot) {
  SandSite& s = s_[si(p, i, j)];
  SandSite& n = s_[si(p, i + kDi[c], j + kDj[c])];
  Vec& out = F_[std::size_t(slot)];
  const bool literal = sw_.q9 == ThesisCodeSwitches::SandBonds::literal;
  const double Lx = n.RN.x - s.RN.x;
  const double Ly = n.RN.y - s.RN.y;
  auto linear = [&](double L) {
    const double r = (L - 1) / L;
    out = {Ees_ * (Lx * r), Ees_ * (Ly * r)};
  };
  if (literal && i == 2 && j == 1 && c == x2) {
    // 8.3a: the tests see the leftover length 0, so only the compression branch runs, with the
    // length recomputed inside it: an unbreakable linear spring whatever its flag.
    linear(std::sqrt(Lx * Lx + Ly * Ly));
    return;
  }
  const double L = std::sqrt(Lx * Lx + Ly * Ly);
  if ((L >= 1 && L <= V_) && s.flag[c] == 1)
    linear(L);
  if (L > V_) {
    out = {0.0, 0.0};
    s.flag[c] = 0;
    n.flag[kPartner[c]] = 0; // a sand fracture breaks both copies
  }
  if (L < 1) {
    if (literal && i == 1 && j == 3 && c == y1) {
      if (s.flag[c] == 0) // 8.3b: compression only once broken
        linear(L);
    } else if (literal || s.flag[c] == 1) {
      linear(L); // 8.2c: a broken sand copy still repels (Q9 regular: only an intact one)
    }
  }
}

// --- the metal sub-step (section 7)
// ----------------------------------------------------------------

void ThesisCodeReplica::contact(int P) {
  const bool whole = sw_.q12 == ThesisCodeSwitches::ContactRegion::whole;
  if (!whole && !(s_[si(P, 3, 1)].R0.x >= qq1_))
    return;
  const int c0 = whole ? 1 : qq1_, c1 = whole ? NXm : qq_;
  const int r1 = whole ? NYm : NYm - 1;
  // The program loops sand sites outside, metal sites inside. Here the loops are swapped: each
  // force sum still receives its terms in the program's order (a sand site's over the metal
  // sites in (ii, jj) order, a metal site's over the sand sites in (i, j) order), nothing read
  // changes during the loop, so the sums are bit-identical, and a metal site outside the
  // grain's box (widened by the 1.5-spacing filter and a margin for rounding) is skipped with
  // four comparisons instead of nine distance tests.
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  for (int i = 1; i <= NXs; ++i)
    for (int j = 1; j <= NYs; ++j) {
      const Vec& r = s_[si(P, i, j)].R0;
      if (r.x < xlo)
        xlo = r.x;
      if (r.x > xhi)
        xhi = r.x;
      if (r.y < ylo)
        ylo = r.y;
      if (r.y > yhi)
        yhi = r.y;
    }
  constexpr double reach = 1.5 + 1e-6;
  xlo -= reach;
  xhi += reach;
  ylo -= reach;
  yhi += reach;
  for (int ii = c0; ii <= c1; ++ii)
    for (int jj = 1; jj <= r1; ++jj) {
      MetalSite& m = m_[mi(ii, jj)];
      if (!(m.R0.x >= xlo && m.R0.x <= xhi && m.R0.y >= ylo && m.R0.y <= yhi))
        continue; // also NaN, which fails every pair's filter below
      for (int i = 1; i <= NXs; ++i)
        for (int j = 1; j <= NYs; ++j) {
          SandSite& s = s_[si(P, i, j)];
          const double Lx = s.R0.x - m.R0.x;
          const double Ly = s.R0.y - m.R0.y;
          // Pairs further apart than 1.5 spacings cannot act (L <= 1 is false for them), and
          // skipping a pair that adds nothing leaves every sum's order as the program's. NaN
          // fails the filter as it fails the program's test.
          if (!(std::fabs(Lx) <= 1.5 && std::fabs(Ly) <= 1.5) || !metal_live(m))
            continue;
          const double L = std::sqrt(Lx * Lx + Ly * Ly);
          if (L <= 1) {
            const double dL = L - 1;
            const double fx = Msd_ * (Lx * (dL / L));
            const double fy = Msd_ * (Ly * (dL / L));
            s.Fa = {s.Fa.x - fx, s.Fa.y - fy};
            m.Fa = {m.Fa.x + fx, m.Fa.y + fy};
          }
        }
    }
}

void ThesisCodeReplica::transfer_metal_internal() {
  pending_transfer_ = true; // done site by site in metal_rest_of_substep, which follows
}

void ThesisCodeReplica::transfer_sand_internal(int P) {
  for (int i = 1; i <= NXs; ++i)
    for (int j = 1; j <= NYs; ++j) {
      SandSite& s = s_[si(P, i, j)];
      s.Fa = {s.Fa.x + s.F.x, s.Fa.y + s.F.y};
      s.F = {0.0, 0.0};
    }
}

// Flattened: the per-site and per-bond calls inlined, so the four bond copies of a site (their
// square roots and divisions independent) can overlap in the pipeline.
[[gnu::flatten]] void ThesisCodeReplica::metal_rest_of_substep() {
  ++substeps_;
  // 7.2-7.6 as one sweep over the columns. The program runs them as separate loops over every
  // site; here column i+1 is integrated (7.2-7.4) just before the bonds of column i are
  // evaluated (7.5), and column i-1 is checked for deletion (7.6) just after: each reads only
  // what the separate loops would have given it (the bonds of column i read positions of
  // columns i-1..i+1, all integrated, none deleted yet; deletion reads a site's own positions,
  // final once the next column's bonds are done), and the metal is streamed once instead of
  // three times.
  for (int j = 1; j <= NYm; ++j)
    integrate_site(1, j);
  for (int i = 1; i <= NXm; ++i) {
    if (i < NXm)
      for (int j = 1; j <= NYm; ++j)
        integrate_site(i + 1, j);
    for (int j = 1; j <= NYm; ++j)
      bond_site(i, j);
    if (i > 1)
      for (int j = 1; j <= NYm; ++j)
        delete_site(i - 1, j);
  }
  for (int j = 1; j <= NYm; ++j)
    delete_site(NXm, j);
  pending_transfer_ = false;
}

void ThesisCodeReplica::integrate_site(int i, int j) {
  MetalSite& m = m_[mi(i, j)];
  if (pending_transfer_) // 7.2
    m.Fa = {m.Fa.x + m.F.x, m.Fa.y + m.F.y};
  if (metal_live(m)) { // 7.3: fixed sites too; they are put back in 7.5
    const Vec v{(m.Fa.x * dt_) / Mm_ + m.V0.x, (m.Fa.y * dt_) / Mm_ + m.V0.y};
    m.V0 = v;
    m.RN = {m.R0.x + v.x * dt_, m.R0.y + v.y * dt_};
  }
  m.Fa = {0.0, 0.0}; // 7.4
  m.F = {0.0, 0.0};
}

bool ThesisCodeReplica::metal_copy_update(int i, int j, Copy c, int slot) {
  MetalSite& s = m_[mi(i, j)];
  const MetalSite& n = m_[mi(i + kDi[c], j + kDj[c])];
  BondCopy& b = s.copy[c];
  Vec& out = F_[std::size_t(slot)];
  if (b.L0 >= Lfm_) // 8.1 step 1
    b.flag = 0;
  if (!(b.flag == 1))
    return false; // the slot keeps whatever it held (section 8.4)
  const double Lx = n.RN.x - s.RN.x;
  const double Ly = n.RN.y - s.RN.y;
  const double L = std::sqrt(Lx * Lx + Ly * Ly);
  const double Eem = in_.Eem, Epm = in_.Epm;
  // a (elastic: L0 <= L <= Ly) and b (compression: L < L0, linear about the current rest
  // length, never yielding) assign the same formula, and with the flag 1 the rest length never
  // exceeds the yield length (it is below Lfm, step 1, and Ly >= min(L0 + W, Lfm)). So the two
  // together are L <= Ly, false for NaN as both are: one test instead of a branch on the sign
  // of the stretch, which no predictor can guess.
  if (L <= b.Ly) {
    const double dL = L - b.L0;
    out = {Eem * (Lx * (dL / L)), Eem * (Ly * (dL / L))};
  }
  if (L > Lfm_) { // c: fracture
    out = {0.0, 0.0};
    b.flag = 0;
  }
  if ((L > b.Ly && L <= Lfm_) && b.flag == 1) { // d: plastic, the program's crude update
    const double A = L - b.Ly;
    b.W = b.W + (Epm / Eem) * A;
    const double dL = L - b.L0;
    const double ux = Lx * (dL / L), uy = Ly * (dL / L);
    out = {(Eem * ((ux * b.W) / dL)) + (Epm * ((ux * A) / dL)),
           (Eem * ((uy * b.W) / dL)) + (Epm * ((uy * A) / dL))};
    b.L0 = b.L0 + A;
    b.Ly = b.L0 + b.W;
  }
  return true;
}

void ThesisCodeReplica::metal_bonds() {
  for (int i = 1; i <= NXm; ++i)
    for (int j = 1; j <= NYm; ++j)
      bond_site(i, j);
}

void ThesisCodeReplica::bond_site(int i, int j) {
  const bool reset_all = sw_.q3 == ThesisCodeSwitches::Stale::reset;
  const bool q4_literal = sw_.q4 == ThesisCodeSwitches::SurfaceForce::in_y2_block;
  MetalSite& m = m_[mi(i, j)];
  if (!metal_live(m))
    return;
  if (i == 1) {
    if (j == 1) {
      m.copy[x2].flag = 0;
      m.copy[y1].flag = 0;
      m.RN = m.R0;
    } else if (j < NYm) {
      m.copy[x2].flag = 0;
      m.RN = m.R0;
    } // (1, 57): no branch
  } else if (i == NXm) {
    m.copy[x1].flag = 0;
    if (j == 1)
      m.copy[y1].flag = 0;
    if (j == NYm)
      m.copy[y2].flag = 0;
    m.RN = m.R0;
  } else if (j == NYm) {
    m.copy[y2].flag = 0;
    m.RN = m.R0;
  } else if (j == 1) {
    m.copy[y1].flag = 0;
    reset_slots(reset_all);
    metal_copy_update(i, j, x1, 0);
    metal_copy_update(i, j, x2, 1);
    const bool y2_live = metal_copy_update(i, j, y2, 2);
    // Q4 literal: the sum is assigned inside the y2 copy's block, so a surface site whose
    // lower copy is broken gets no internal force at all.
    if (y2_live || !q4_literal)
      m.F = {(F_[0].x + F_[1].x) + F_[2].x, (F_[0].y + F_[1].y) + F_[2].y};
  } else {
    for (BondCopy& b : m.copy)
      if (b.Ly > Lfm_)
        b.Ly = Lfm_;
    reset_slots(reset_all);
    metal_copy_update(i, j, x1, 0);
    metal_copy_update(i, j, x2, 1);
    metal_copy_update(i, j, y1, 2);
    metal_copy_update(i, j, y2, 3);
    m.F = {((F_[0].x + F_[1].x) + F_[2].x) + F_[3].x, ((F_[0].y + F_[1].y) + F_[2].y) + F_[3].y};
  }
  m.R0 = m.RN;
}

void ThesisCodeReplica::delete_risen() {
  for (int i = 1; i <= NXm; ++i)
    for (int j = 1; j <= NYm; ++j)
      delete_site(i, j);
}

void ThesisCodeReplica::delete_site(int i, int j) {
  if (sw_.q6 == ThesisCodeSwitches::Deletion::off)
    return;
  const double top = sw_.q6 == ThesisCodeSwitches::Deletion::threshold
                         ? double(NYm) + sw_.q6_threshold
                         : double(NYm);
  MetalSite& m = m_[mi(i, j)];
  // Q6 literal: any upward excursion past the original surface, even 1e-9, deletes.
  if ((m.RN.y > top && m.R0.y != kDeletedAt) || m.RN.x < 1) {
    kk_ = kk_ + 1;
    m.R0 = m.RN = {kDeletedAt, kDeletedAt};
    m.copy[x1].flag = 0;
    m.copy[y2].flag = 0;
  }
}

void ThesisCodeReplica::metal_new_positions_from_current() {
  for (MetalSite& m : m_)
    m.RN = m.R0;
}
void ThesisCodeReplica::sand_new_positions_from_current(int p) {
  for (int i = 1; i <= NXs; ++i)
    for (int j = 1; j <= NYs; ++j)
      s_[si(p, i, j)].RN = s_[si(p, i, j)].R0;
}

// --- the wear count (section 9) ---------------------------------------------------------------

bool ThesisCodeReplica::in_wear_region(int i, int j) const {
  using W = ThesisCodeSwitches::WearRegion;
  if (sw_.q5 == W::whole)
    return true;
  static constexpr int T[6] = {NYm - 8, NYm - 6, NYm - 4, NYm - 2, NYm - 1, NYm};
  static constexpr int D[6] = {9, 7, 5, 3, 2, 1};
  const double x = double(i);
  for (int k = 1; k <= 6; ++k) {
    const bool R =
        k == 1 ? (x >= O_ && x <= O_ + RX4_) : (x > O_ + ((k - 1) * RX4_) && x <= O_ + (k * RX4_));
    const bool L = x < O_ - ((k - 1) * RX4_) && x >= O_ - (k * RX4_);
    // Literal: "right band OR (left band AND depth)", the depth tested on the row index.
    if (sw_.q5 == W::literal ? (R || (L && j >= T[k - 1])) : ((R || L) && j <= D[k - 1]))
      return true;
  }
  return false;
}

long ThesisCodeReplica::count_ed() const {
  long ed = 0;
  for (int i = 1; i <= NXm; ++i)
    for (int j = 1; j <= NYm; ++j) {
      const MetalSite& m = m_[mi(i, j)];
      const bool bare = m.copy[x1].flag == 0 && m.copy[x2].flag == 0 && m.copy[y1].flag == 0 &&
                        m.copy[y2].flag == 0;
      if (metal_live(m) && bare && in_wear_region(i, j))
        ed = ed + 1;
    }
  return ed;
}

ThesisCodeResult ThesisCodeReplica::result() const {
  ThesisCodeResult r;
  r.ed = count_ed();
  r.kk = kk_;
  r.sand_steps = k_ - 100;
  r.metal_substeps = substeps_;
  r.particles_released = ZZ_;
  r.t = t_;
  r.end = end_;
  // Beside ed: isolated sites anywhere, and whatever is cut off from the fixed boundary. A bond
  // joins two live sites while both of its copies are intact, so a site with its own four
  // copies broken (what ed counts) is cut off too: cluster_sites >= isolated_whole.
  std::vector<std::uint8_t> reached(m_.size(), 0);
  std::vector<std::pair<int, int>> stack;
  for (int i = 1; i <= NXm; ++i)
    for (int j = 1; j <= NYm; ++j) {
      const MetalSite& m = m_[mi(i, j)];
      if (!metal_live(m))
        continue;
      if (m.copy[x1].flag == 0 && m.copy[x2].flag == 0 && m.copy[y1].flag == 0 &&
          m.copy[y2].flag == 0)
        ++r.isolated_whole;
      if (i == 1 || i == NXm || j == NYm) {
        reached[mi(i, j)] = 1;
        stack.emplace_back(i, j);
      }
    }
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    for (int c = 0; c < 4; ++c) {
      const int ni = i + kDi[c], nj = j + kDj[c];
      if (ni < 1 || ni > NXm || nj < 1 || nj > NYm || reached[mi(ni, nj)])
        continue;
      const MetalSite& n = m_[mi(ni, nj)];
      const bool intact = m_[mi(i, j)].copy[c].flag == 1 && n.copy[kPartner[c]].flag == 1;
      if (!metal_live(n) || !intact)
        continue;
      reached[mi(ni, nj)] = 1;
      stack.emplace_back(ni, nj);
    }
  }
  for (int i = 1; i <= NXm; ++i)
    for (int j = 1; j <= NYm; ++j)
      if (metal_live(m_[mi(i, j)]) && !reached[mi(i, j)])
        ++r.cluster_sites;
  return r;
}

ThesisCodeResult ThesisCodeReplica::run(long max_steps) {
  while (sand_step())
    if (k_ - 100 >= max_steps) {
      end_ = "step limit";
      break;
    }
  return result();
}

} // namespace msdm
