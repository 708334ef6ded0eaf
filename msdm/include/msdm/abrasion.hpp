#pragma once
// Rubber-wheel abrasion (model.md section 3): sand grains, square clusters of sand sites, cross
// the specimen one after another under the wheel. Per step:
// - the wheel drags each grain by its top surviving row (wheel.drive): velocity_reset (the
//   thesis preset) resets the row's horizontal velocity to the wheel speed before the step, so
//   after it the row moves at the wheel speed plus the deviation its interaction with the
//   specimen caused in that step; kinematic holds it at the wheel speed; friction holds it
//   while the force that takes is within the rubber's friction limit and lets it slide beyond;
// - the wheel presses it: the Hertz pressure at the grain's position times its footprint and
//   the load-sharing factor (thesis preset: the code's load profile), a grain_n-th of it on
//   each site of that row (a broken grain carries the pressure on what is left of its top),
//   optionally only above the thesis code's stepped depth limit;
// - bonds, contact (pair list), symplectic Euler.
// Every wear_interval steps: connected components; whatever part of the specimen is cut off
// from its fixed boundary is worn and removed, sand cut off from the grain is lost.
// A pass ends when the wheel has carried the grain across the specimen (to its fixed right
// column); the next grain meets the damaged specimen.

#include "msdm/forces.hpp"
#include "msdm/g65_case.hpp"
#include "msdm/integrator.hpp"
#include "msdm/wheel.hpp"

#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace msdm {

struct PassResult {
  std::size_t steps = 0;
  std::size_t worn_sites = 0;            // specimen sites worn during this pass
  std::size_t worn_isolated_sites = 0;   // of those, the ones the thesis code would count
  std::size_t above_surface_sites = 0;   // removed for rising above the surface (thesis option)
  std::size_t sand_lost_sites = 0;       // sites lost from the grain
  double sand_damage_pct = 0.0;          // 100 x sand lost / grain sites
  double ke_sum_J = 0.0, ie_sum_J = 0.0; // specimen kinetic and bond energy, summed over checks
  double ke_ie_ratio() const { return ie_sum_J > 0.0 ? ke_sum_J / ie_sum_J : 0.0; }
  std::size_t broken_bonds = 0;
  std::size_t max_contacts = 0;
  // What became of the grain (docs/g65.md, "The snapshot's error taken apart"): the wheel's
  // travel, in spacings, at the first step that broke one of the grain's bonds (NaN: none did),
  // and the largest lean of the grain over the pass: how far its top row (by index) ran ahead
  // of its bottom row, in spacings, while both were whole (a square grain on its corner leans
  // about one spacing, one turned over by a quarter turn two).
  double sand_first_break_spacings = std::numeric_limits<double>::quiet_NaN();
  double grain_max_lean_spacings = 0.0;
  // Where the grain went (docs/g65.md, "Grains caught in the entry's pit"): how far its centre
  // moved along the path from its start to the pass's end, in spacings (NaN: no site of it
  // left), and the steps at which the depth limit took the wheel's load off it (the rubber at
  // the wheel's scale above it): a grain without load has no grip either, and stays behind.
  double grain_travel_spacings = std::numeric_limits<double>::quiet_NaN();
  std::size_t unloaded_steps = 0;
  // How far the grain was raised at its start so as not to start inside the specimen (where
  // earlier passes raised its surface), in spacings; 0 over an intact surface.
  double start_lift_spacings = 0.0;
  double unloaded_pct() const {
    return steps > 0 ? 100.0 * double(unloaded_steps) / double(steps) : 0.0;
  }
};

struct AbrasionTotals {
  std::size_t worn_sites = 0, worn_isolated_sites = 0, above_surface_sites = 0;
  double volume_loss_mm3 = 0.0; // worn sites x l0^2 t (sites, in the thesis units)
  double mean_sand_damage_pct = 0.0;
  std::size_t steps = 0;
  double ke_ie_ratio = 0.0; // over all passes
  // Specimen bonds that failed, by kind (composites: inside the matrix, inside particles, at
  // the matrix-particle interface); bonds cut when a worn piece is removed do not count.
  std::size_t failed_matrix_bonds = 0, failed_particle_bonds = 0, failed_interface_bonds = 0;
};

// One row of a run's time history (LAMMPS's thermo output), taken at every wear check.
struct HistoryRow {
  int pass = 0;                    // 1-based
  std::size_t step_in_pass = 0;    // steps into this pass
  std::size_t step = 0;            // steps since the run began
  double time_s = 0.0;             // step x dt (mass-scaled time)
  double kinetic_J = 0.0;          // specimen kinetic energy
  double internal_J = 0.0;         // specimen bond energy
  std::size_t worn_sites = 0;      // specimen sites worn so far, all passes
  std::size_t sand_lost_sites = 0; // sites lost from this pass's grain so far
  std::size_t broken_bonds = 0;    // bonds broken in this pass so far
};

// A specimen site worn away, reported at the wear check that took it out: where along the
// contact a run wears, pass by pass (the per-pass counts alone cannot tell the pit a grain's
// entry digs from wear along the contact; docs/g65.md, "Where the window wears").
struct WornSite {
  int pass = 0;          // 1-based
  std::size_t step = 0;  // steps since the run began
  int column = 0;        // from the specimen's entry edge (0 .. nx-1; outside: an absorbing layer)
  int row_below_top = 0; // 0: the specimen's top row
};

struct AbrasionCallbacks {
  std::function<void(int pass, std::size_t step, std::size_t steps_estimate)> progress;
  std::function<void(const HistoryRow&)> history;                       // every wear check
  std::function<void(int pass, std::size_t step, double time_s)> frame; // movie frames
  std::function<void()> checkpoint;          // every checkpoint_every steps
  std::function<void(const WornSite&)> worn; // every specimen site worn, in site order per check
  const std::atomic<bool>* stop = nullptr;
};

// The specimen (body 0, fixed sides and bottom, centred on the contact) and the grain (body 1),
// parked (inactive) until a pass; every pass's grain is a fresh copy of it.
Lattice build_g65_lattice(const G65Case& c);

// Refuses (InputError) a case whose lattice has no stable explicit step or whose run.dt_s
// exceeds it, as a run would: for tools that take a g65 case without running it (msdm-fem).
void check_g65_time_step(const G65Case& c);

class AbrasionSim {
public:
  static constexpr std::size_t kSpecimen = 0;
  static constexpr std::size_t kGrain = 1;
  explicit AbrasionSim(const G65Case& c); // throws InputError (e.g. dt above the limit)

  // Runs the remaining passes; false if stopped through callbacks.stop (state is consistent:
  // a checkpoint taken now resumes exactly).
  bool run(const AbrasionCallbacks& cb);

  const Lattice& lattice() const { return lat_; }
  const G65Case& spec() const { return c_; }
  double dt_s() const { return dt_; }
  const StableStep& stable_step() const { return limit_; }
  std::size_t steps_per_pass_estimate() const { return steps_estimate_; }
  // How far past the first free column grain `pass` (0-based) starts (m; wheel.entry_spread_
  // spacings, 0 without), and the steps the wheel takes to carry it to the fixed right column.
  double entry_offset_m(int pass) const;
  // Where pass 'pass' puts its grain along the path: the seed's jitter and the entry offset; on
  // a periodic specimen a seeded place anywhere along the period.
  double grain_shift_m(int pass) const;
  // Where along the contact the wheel's load is taken for a grain whose top row's centre is at
  // x_m: x_m itself, or on a periodic specimen x_m less the pass's shift, so each grain meets
  // the same stretch of the contact as on a fixed-sided one (from the first free column on).
  double load_position_m(double x_m) const;
  std::size_t pass_steps(int pass) const;
  // The wheel travel over which a new grain's load rises (m; wheel.entry_ramp_spacings).
  double entry_ramp_m() const;
  const std::vector<PassResult>& passes() const { return passes_; }
  AbrasionTotals totals() const;
  int current_pass() const { return pass_; }
  std::size_t total_steps() const { return total_steps_; }
  ForceField::ContactCounts contact_counts() const { return ff_.contact_counts(); }
  // Load on the grain at centre position x (m from the contact centre), before the depth
  // limit (N); the wheel contact (physical preset).
  double grain_load_N(double x_m) const;
  const HertzLineContact& hertz() const { return hertz_; }
  // The downward force the wheel applied to the grain in the last step (N): grain_load_N at
  // the grain's position times the entry ramp, zero below the depth limit.
  double wheel_force_N() const;
  double wave_speed_m_s() const; // 1D bar wave speed of the specimen, with mass scaling
  double surface_y_m() const { return surface_y_; }
  double specimen_width_m() const;
  // Particle sites / specimen sites (0 without reinforcement).
  double achieved_reinforcement_fraction() const;

  // Checkpoints: the whole state, a fingerprint of the case and a checksum, as bytes (the
  // tool writes them atomically). Restoring refuses bytes written for another case or damaged
  // (InputError naming 'source').
  std::string checkpoint_bytes() const;
  void restore_checkpoint(const std::string& bytes, const std::string& source);
  std::uint64_t fingerprint() const;

private:
  void start_pass();
  // How far the new grain, placed touching the original surface, must be raised so that none
  // of its sites is within contact range of a specimen site (m; 0 over an intact surface).
  double start_lift_m() const;
  void end_pass();
  void check_finite() const; // throws std::runtime_error naming the first non-finite value
  void wear_check();         // the sites it counts as worn go to worn_since_report_ as well
  void report_worn(const AbrasionCallbacks& cb);
  void update_driven_row();
  bool apply_wheel(); // true: the depth limit took the load off the grain
  // The wheel's drag on the top row before a step (wheel.drive); for the friction drive, the
  // direction of the sliding force (0: the row is held) for end_slip after the step.
  double apply_drag();
  double apply_row_friction(); // apply_drag for drive = "friction_row"
  void end_slip(double towards);
  // After a step: the grain's first break and lean (PassResult).
  void watch_grain(bool some_bond_broke);
  std::size_t grain_body() const { return kGrain; }
  // Columns of absorbing layer on each side of the specimen proper (0 without, or periodic).
  int side_layer_columns() const;

  G65Case c_;
  Lattice lat_;
  ForceField ff_;
  StableStep limit_;
  double dt_ = 0.0;
  HertzLineContact hertz_;
  double surface_y_ = 0.0;
  std::size_t steps_estimate_ = 0;
  std::vector<PointLoad> loads_;
  // The grain's owned bonds as built (slot-major over its sites), restored at each pass start.
  struct GrainBonds {
    std::vector<std::uint8_t> flags;
    std::vector<double> rest_m, alpha_m, coef;
  } fresh_grain_;

  // State (all of it goes into a checkpoint).
  int pass_ = 0;         // index of the grain now passing (== grains when done)
  bool in_pass_ = false; // the grain of pass_ is active
  std::size_t step_in_pass_ = 0, total_steps_ = 0;
  double last_ke_J_ = 0.0, last_ie_J_ = 0.0; // at the last wear check
  std::vector<std::size_t> driven_;          // the grain's top surviving row
  std::vector<PassResult> passes_;
  PassResult current_;
  // Sites worn by the last wear check, for callbacks.worn: reported in the same step, so
  // never part of a checkpoint's state.
  std::vector<WornSite> worn_since_report_;
};

} // namespace msdm
