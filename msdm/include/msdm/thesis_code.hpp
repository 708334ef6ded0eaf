#pragma once
// A replica of the thesis's own program `wear_1` (Elalem 2000, appendix), as specified in
// shared/spec/thesis_code.md: its units, set-up, update order, bond copies, global scratch
// slots, load, contact, wear count and end of run, each quirk behind a switch Q1-Q12 whose
// literal value is what the program does.
//
// This is a reference implementation of another program, not the engine's physics: it keeps
// its own per-site bond copies and sub-step order because the program's results depend on them
// (a bond stored twice with two states, forces left over in shared scratch variables). Every
// formula is evaluated in the order the specification writes it, with no contraction, and every
// test is written as the program writes it, so that a NaN makes it false.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace msdm {

// The switches of thesis_code.md section 12; the first value of each is the literal one.
struct ThesisCodeSwitches {
  enum class Scope : std::uint8_t { local, global };                   // Q1
  enum class SubSteps : std::uint8_t { per_particle, once };           // Q2
  enum class Stale : std::uint8_t { kept, reset };                     // Q3
  enum class SurfaceForce : std::uint8_t { in_y2_block, after_block }; // Q4
  enum class WearRegion : std::uint8_t { literal, whole, intent };     // Q5
  enum class Deletion : std::uint8_t { literal, off, threshold };      // Q6
  enum class OutsideLoad : std::uint8_t { nan, clamp };                // Q7
  enum class Fg : std::uint8_t { global, per_particle };               // Q8
  enum class SandBonds : std::uint8_t { literal, regular };            // Q9
  enum class Deviation : std::uint8_t { live, dead };                  // Q10
  enum class Release : std::uint8_t { literal, sequential };           // Q11
  enum class ContactRegion : std::uint8_t { literal, whole };          // Q12

  Scope q1 = Scope::local;
  SubSteps q2 = SubSteps::per_particle;
  Stale q3 = Stale::kept;
  SurfaceForce q4 = SurfaceForce::in_y2_block;
  WearRegion q5 = WearRegion::literal;
  Deletion q6 = Deletion::literal;
  double q6_threshold = 0.5; // with Q6 = threshold: delete only above NYm + this (spacings)
  OutsideLoad q7 = OutsideLoad::nan;
  Fg q8 = Fg::global;
  SandBonds q9 = SandBonds::literal;
  Deviation q10 = Deviation::live;
  Release q11 = Release::literal;
  int particles = 6; // Q11: how many sand particles
  ContactRegion q12 = ContactRegion::literal;

  bool all_literal() const;
};

// Names of the switches and of their values, in the order of section 12 (case keys, reports).
struct SwitchInfo {
  const char* key;                 // "Q1" ... "Q12"
  const char* what;                // one line
  std::vector<const char*> values; // the first is the literal one
};
const std::vector<SwitchInfo>& thesis_code_switch_info();
// The value of switch index k (0 = Q1) as its name.
std::string switch_value(const ThesisCodeSwitches& s, std::size_t k);
// Sets switch index k from a value name; false if the name is not one of its values.
bool set_switch(ThesisCodeSwitches& s, std::size_t k, const std::string& value);

// The program's five input numbers (section 2), in its units.
struct ThesisCodeInput {
  double Eem = 0, Epm = 0, Km = 0, Kmf = 0, Ro = 0;
  std::string text; // the input line as the program reads it
};
// From tensile data (SI) the way section 2 prescribes: the formulas, written as decimal text
// with 4, 6, 7, 4 and 2 digits after the point, and parsed back.
ThesisCodeInput thesis_code_input(double E_Pa, double sigma_y_Pa, double sigma_T_Pa, double eps_f,
                                  double rho_kg_m3);

// round() as the program's Pascal does it: half away from zero (round(54.5) = 55).
long round_half_away(double x);

struct ThesisCodeResult {
  long ed = 0;                // the program's wear count (section 9), with the Q5 region
  long kk = 0;                // sites deleted for rising above the surface (section 7.6)
  long sand_steps = 0;        // completed sand steps, k - 100
  long metal_substeps = 0;    // metal sub-steps taken (section 13)
  int particles_released = 0; // ZZ at the end (literal release) or passes run (sequential)
  double t = 0.0;             // the program's time
  long isolated_whole = 0;    // sites with all four own flags 0, anywhere (ed with Q5 = whole)
  long cluster_sites = 0;     // live sites cut off from the fixed boundary by broken bonds
  std::string end;            // "E1", "E2" or "step limit"
};

class ThesisCodeReplica {
public:
  static constexpr int NXm = 109, NYm = 57, NXs = 3, NYs = 3;

  // Throws std::invalid_argument with the program's own message when the contact is wider
  // than the specimen (2 ad > NXm) or the switches do not combine.
  ThesisCodeReplica(const ThesisCodeInput& in, double Fnn, const ThesisCodeSwitches& sw);

  // One sand step (section 5); false once the run has ended (E1, E2).
  bool sand_step();
  // Runs to the end (or max_steps sand steps) and counts the wear.
  ThesisCodeResult run(long max_steps = 1000000);
  ThesisCodeResult result() const; // counts of the current state

  // State, for tests and output. Metal site (i, j), 1-based, j = 1 the surface; sand site
  // (p, i, j), 1-based, j = 1 the top row.
  struct Vec {
    double x = 0, y = 0;
  };
  enum Copy { x1 = 0, x2 = 1, y1 = 2, y2 = 3 };
  struct BondCopy {
    std::uint8_t flag = 1;
    double L0 = 1, Ly = 0, W = 0;
  };
  const Vec& metal_position(int i, int j) const { return m_[mi(i, j)].R0; }
  const Vec& metal_velocity(int i, int j) const { return m_[mi(i, j)].V0; }
  const BondCopy& metal_copy(int i, int j, Copy c) const { return m_[mi(i, j)].copy[c]; }
  BondCopy& metal_copy(int i, int j, Copy c) { return m_[mi(i, j)].copy[c]; }
  bool metal_deleted(int i, int j) const { return m_[mi(i, j)].R0.y == kDeletedAt; }
  const Vec& sand_position(int p, int i, int j) const { return s_[si(p, i, j)].R0; }
  std::uint8_t sand_flag(int p, int i, int j, Copy c) const { return s_[si(p, i, j)].flag[c]; }
  std::uint8_t& sand_flag(int p, int i, int j, Copy c) { return s_[si(p, i, j)].flag[c]; }
  Vec& sand_position_mut(int p, int i, int j) { return s_[si(p, i, j)].R0; }
  Vec& metal_position_mut(int i, int j) { return m_[mi(i, j)].R0; }
  int active_particles() const { return ZZ_; }
  int particles() const { return int(sw_.particles); }
  long metal_substeps() const { return substeps_; }
  long sand_steps() const { return k_ - 100; }
  double ad() const { return ad_; }
  int qq() const { return qq_; }
  int qq1() const { return qq1_; }
  double peak_load() const { return Fm_; }
  double contact_stiffness() const { return Msd_; }
  double metal_mass() const { return Mm_; }
  // The program's wear region C(i, j) of section 9 under switch Q5.
  bool in_wear_region(int i, int j) const;
  // ed of the current state (section 9).
  long count_ed() const;
  // The scratch slots (Fx1, Fy1) ... (Fx4, Fy4), for the stale-value tests.
  std::array<Vec, 4>& scratch() { return F_; }

  // The building blocks of a step, public so that each rule can be tested alone.
  // Section 8.1: metal copy c of site (i, j) towards n, into scratch slot 'slot' (0-based).
  // Returns whether the copy's flag was 1 after step 1 (the Q4 condition).
  bool metal_copy_update(int i, int j, Copy c, int slot);
  // Section 8.2 / 8.3: sand copy c of site (p, i, j) into slot 'slot'.
  void sand_copy_update(int p, int i, int j, Copy c, int slot);
  // Sets the scratch positions RN of the metal to R0 (so that copies read the current state).
  void metal_new_positions_from_current();
  void sand_new_positions_from_current(int p);
  // Section 7.5 (the metal bond loop over every site) and 7.6 (deletion above the surface).
  void metal_bonds();
  void delete_risen();
  Vec& metal_new_position(int i, int j) { return m_[mi(i, j)].RN; }
  const Vec& metal_internal_force(int i, int j) const { return m_[mi(i, j)].F; }
  long deleted_count() const { return kk_; }

  static constexpr double kDeletedAt = 1000.0;

private:
  struct MetalSite {
    Vec R0, RN, V0, Fa, F; // position, new position, velocity, accumulated and internal force
    std::array<BondCopy, 4> copy;
  };
  struct SandSite {
    Vec R0, RN, V0, Fa, F;
    std::array<std::uint8_t, 4> flag{1, 1, 1, 1};
  };
  void integrate_site(int i, int j); // 7.2-7.4 for one site
  void bond_site(int i, int j);      // 7.5 for one site
  void delete_site(int i, int j);    // 7.6 for one site
  static std::size_t mi(int i, int j) { return std::size_t(i) * (NYm + 2) + std::size_t(j); }
  static std::size_t si(int p, int i, int j) {
    return (std::size_t(p) * (NXs + 2) + std::size_t(i)) * (NYs + 2) + std::size_t(j);
  }
  bool metal_live(const MetalSite& s) const;

  // Section 6 and 7.
  bool particle_iteration(int p); // false when E1 ends the run
  void wheel_depth(int p);
  double load_magnitude(int p) const;
  void apply_load(int p, double Fny);
  void integrate_sand(int p);
  void sand_bonds(int p);
  void contact(int P);
  void transfer_metal_internal();
  void transfer_sand_internal(int P);
  void metal_rest_of_substep(); // 7.3-7.6
  bool e2() const;              // E1 is tested inside particle_iteration
  int last_particle() const { return sw_.particles; }
  void reset_slots(bool all);

  ThesisCodeInput in_;
  double Fnn_;
  ThesisCodeSwitches sw_;
  // Constants (section 3).
  double dx_ = 0, L0x_ = 1, dt_ = 0, Mm_ = 0, Ms_ = 0.3, Ees_ = 0.7, ks_ = 1.033, V_ = 0;
  double Msd_ = 0, Lfm_ = 0, Vax_ = -8.0, Vay_ = 0.0, O_ = 0, RX4_ = 0, ad_ = 0, Fm_ = 0;
  int qq_ = 0, qq1_ = 0;
  // State (section 4.3).
  std::vector<MetalSite> m_;
  std::vector<SandSite> s_;
  std::array<Vec, 4> F_{}; // Fx1..Fx4, Fy1..Fy4: one set, shared by every loop (section 8.4)
  int ZZ_ = 1;
  double EE_ = 0.0, t_ = 0.0;
  std::int16_t fg_ = 0;
  int sn_ = 1, Yt_ = 0;
  long kk_ = 0, k_ = 100, substeps_ = 0;
  bool ended_ = false;
  bool pending_transfer_ = false; // 7.2 owed to the next metal update
  std::string end_;
  int pass_ = 1; // sequential release: the particle now passing
};

} // namespace msdm
