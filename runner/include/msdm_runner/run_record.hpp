#pragma once
// A finished rubber-wheel run as one typed record: what a run folder's summary.json holds, in
// SI units (volumes in mm^3 and rates in mm^3/m, the units the G65 test quotes; the thesis
// preset's sites per length unit). The engine's run and the replica's fill one and write it;
// sweep.csv, the wear suite and the figures read it back. Its keys are spelled once, in the field
// list of run_record.cpp, which the writer and the reader both walk, so a key cannot be written
// under one name and read under another.

#include "msdm/g65_case.hpp"
#include "msdm/material.hpp"
#include "msdm/wear_rate.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace msdm::runner {

// One grain's pass, as passes.csv has it.
struct PassRecord {
  std::size_t steps = 0;
  std::size_t worn_sites = 0;
  std::size_t worn_isolated_sites = 0;
  std::size_t above_surface_sites = 0;
  double sand_damage_pct = 0.0;
  double ke_ie_ratio = 0.0; // NaN when the pass stored no internal energy
  std::size_t broken_bonds = 0;
  // The grain's first bond break (wheel travel, spacings; NaN: none) and its largest lean
  // (spacings), msdm::PassResult; NaN and 0 in records written before they existed.
  double sand_first_break_spacings = std::numeric_limits<double>::quiet_NaN();
  double grain_max_lean_spacings = 0.0;
  // How far the grain's centre travelled (spacings; NaN: nothing left of it, or a record
  // written before 2026-12-25) and the share of the pass's steps without the wheel's load (%;
  // NaN in records written before).
  double grain_travel_spacings = std::numeric_limits<double>::quiet_NaN();
  double unloaded_pct = std::numeric_limits<double>::quiet_NaN();
  double start_lift_spacings = std::numeric_limits<double>::quiet_NaN();
  bool operator==(const PassRecord& o) const {
    auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
    return steps == o.steps && worn_sites == o.worn_sites &&
           worn_isolated_sites == o.worn_isolated_sites &&
           above_surface_sites == o.above_surface_sites &&
           same(sand_damage_pct, o.sand_damage_pct) && same(ke_ie_ratio, o.ke_ie_ratio) &&
           broken_bonds == o.broken_bonds &&
           same(sand_first_break_spacings, o.sand_first_break_spacings) &&
           grain_max_lean_spacings == o.grain_max_lean_spacings &&
           same(grain_travel_spacings, o.grain_travel_spacings) &&
           same(unloaded_pct, o.unloaded_pct) && same(start_lift_spacings, o.start_lift_spacings);
  }
};

// The one global calibration set the run used (docs/g65.md); which fields apply depends on the
// preset.
struct CalibrationRecord {
  // physical
  double load_sharing = 0.0, mass_scale = 0.0, wheel_radius_m = 0.0, wheel_width_m = 0.0;
  double rubber_E_Pa = 0.0, dt_safety = 0.0, entry_ramp_spacings = 0.0;
  double entry_spread_spacings = 0.0;
  DepthLimit depth_limit = DepthLimit::surface;
  GrainDrive drive = GrainDrive::velocity_reset;
  double drag_friction = 0.0; // the friction drag's coefficient (0: another drag)
  SpecimenBoundary boundary = SpecimenBoundary::fixed;
  SpecimenSides sides = SpecimenSides::fixed;
  // thesis and thesis_code: the normalised units in words
  std::string units;
  // thesis
  std::string grain_load;
  double speed_l0_per_time = 0.0, dt = 0.0;
  // thesis_code
  std::string input_line, note;
  Material sand; // physical and thesis
  bool operator==(const CalibrationRecord&) const = default;
};

struct LatticeRecord {
  Stencil stencil = Stencil::moore;
  PlaneMode plane = PlaneMode::strain;                         // not in the replica's
  SurfaceRule surface = SurfaceRule::uniform;                  // not in the replica's
  double spacing_m = 0.0, thickness_m = 0.0, mass_scale = 0.0; // thickness, mass: not the replica's
  std::array<int, 2> specimen_sites{0, 0};
  int grain_sites = 0, grains = 0;
  bool operator==(const LatticeRecord&) const = default;
};

struct WheelRecord {
  double load_N = 0.0, relative_load = 0.0, speed_m_s = 0.0;
  double hertz_half_width_m = 0.0, hertz_p_max_Pa = 0.0, peak_grain_load_N = 0.0;
  DepthLimit depth_limit = DepthLimit::surface;
  bool operator==(const WheelRecord&) const = default;
};

struct TimeRecord {
  double dt_s = 0.0, dt_critical_s = 0.0, dt_factor = 0.0;
  std::size_t steps_per_pass_estimate = 0, steps = 0;
  bool operator==(const TimeRecord&) const = default;
};

// NaN where a run kind computes none (the replica computes no energies).
struct DiagnosticsRecord {
  double ke_ie_ratio = 0.0, wave_speed_m_s = 0.0, speed_over_wave_speed = 0.0;
  bool operator==(const DiagnosticsRecord&) const = default;
};

struct WearRecord {
  std::string count; // what worn_sites counts
  std::size_t worn_sites = 0, worn_isolated_sites = 0, above_surface_sites = 0;
  std::size_t cluster_sites = 0; // the replica's only
  double volume_loss_mm3 = 0.0;
  std::string volume_unit;
  double mean_sand_damage_pct = 0.0;
  std::size_t failed_matrix = 0, failed_particle = 0, failed_interface = 0;
  bool operator==(const WearRecord&) const = default;
};

struct MicrostructureRecord {
  std::string reinforcement; // empty: a plain specimen
  double fraction_asked = 0.0, fraction_achieved = 0.0;
  int particle_sites = 0;
  double interface_strength_Pa = -1.0; // -1: no interface criterion
  std::uint64_t seed = 0;
  bool operator==(const MicrostructureRecord&) const = default;
};

// The steady-state rate (msdm/wear_rate.hpp) as the run's build estimated it, with the rates of
// its first N passes (the grains convergence check).
struct RateRecord {
  WearRate rate;
  std::string unit, method; // method empty: written before the rule was named
  struct AtPasses {
    std::size_t passes = 0, run_in_passes = 0;
    double rate = 0.0, ci95_half = 0.0; // ci95_half infinite: too few passes
    bool stationary = true;
    bool operator==(const AtPasses&) const = default;
  };
  std::vector<AtPasses> by_passes;
  bool operator==(const RateRecord&) const = default;
};

struct RunRecord {
  std::string tool, version; // who wrote it
  Preset preset = Preset::physical;
  std::string case_file, materials_file, run;
  std::map<std::string, std::string> swept; // the swept keys' values (empty outside a sweep)
  nlohmann::json inputs; // the case file as read: a document, kept as the reader gave it
  CalibrationRecord calibration;
  int threads = 1;
  Material specimen;
  LatticeRecord lattice;
  WheelRecord wheel;
  TimeRecord time;
  DiagnosticsRecord diagnostics;
  WearRecord wear;
  MicrostructureRecord microstructure;
  std::vector<PassRecord> passes; // none in the replica's
  std::uint64_t seed = 0;
  std::optional<RateRecord> wear_rate; // none in the replica's
  // total_s: every invocation of the run (a resumed or extended run's pieces summed);
  // this_invocation_s and per_pass_s: the last one's.
  double total_s = 0.0, this_invocation_s = 0.0, per_pass_s = 0.0;
  nlohmann::json thesis_code; // the replica's own counters (shared/spec/thesis_code.md), else null
  std::vector<std::string> files;
  bool operator==(const RunRecord&) const = default;
};

// The record as summary.json holds it, and back. from_summary_json throws std::runtime_error
// naming 'file' and the key for a key that is missing or of the wrong type; keys that summaries
// of earlier versions lack (the rate's later fields) keep their defaults, as the rate's reader
// documents.
nlohmann::json to_summary_json(const RunRecord& r);
// A material's keys, as every summary.json (the pressed-sand problem's too) writes them.
nlohmann::json material_summary_json(const Material& m);
RunRecord from_summary_json(const nlohmann::json& j, const std::string& file);

// What a run's record holds before it runs: who writes it (tool, version, threads), the case
// (files, preset, swept values, inputs as read) and the specimen. The run fills in the rest.
RunRecord record_of_case(const SweepRun& run);

// A run folder's summary.json: written last (it marks the run complete), atomically.
void write_run_record(const std::filesystem::path& run_folder, const RunRecord& r);
// None when the run has not finished (no summary.json).
std::optional<RunRecord> read_run_record(const std::filesystem::path& run_folder);

// The run's per-pass loss (mm^3, or sites in the thesis preset) and sliding distance (m), as the
// rate estimator takes them.
struct PassSeries {
  std::vector<double> loss, distance;
};
PassSeries pass_series(const RunRecord& r);

} // namespace msdm::runner
