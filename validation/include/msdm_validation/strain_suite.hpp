#pragma once
// The strain-field suite (issue 4): MSDM against the FEM reference on the pressed-sand
// problem, from the same case files.
//  - comparison: MSDM and FEM with nodes on the lattice sites, FEM given the lattice's own
//    constants ("verification": discretisation error) and/or the material's E and real Poisson
//    ratio ("validation": model-form error), over the whole block and a contact window;
//  - convergence: MSDM at several refinements (grain and load fixed in physical units) against
//    one fine FEM solution of the continuum-limit geometry; observed order and GCI.

#include "msdm/case_spec.hpp"
#include "msdm/lattice.hpp"
#include "msdm_validation/field_metrics.hpp"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace msdm::validation {

// Block-site field of one run: sites row by row (i fastest), as MSDM stores them.
struct SiteField {
  int nx = 0, ny = 0;
  std::vector<Point2> at;
  std::vector<double> tr_eps;
  std::vector<bool> window; // the contact window
  // The window without disks of two thesis spacings around the grain's two corners, where
  // tr(eps) is singular and a point value depends on where the sites fall; and those disks.
  std::vector<bool> window_no_corners, corners;
  // The solved block lattice, for estimators applied to the reference's displacements.
  std::shared_ptr<const Lattice> lattice;
};

struct Comparison {
  std::string name;
  FemConstants constants = FemConstants::material; // lattice: verification; material: validation
  std::string case_file;
  SiteField msdm;
  std::vector<double> fem; // FEM tr_eps at the same sites (its L2 projection)
  FieldMetrics whole, window;
  FieldMetrics window_no_corners, corners;
  // Like with like: MSDM's own site estimator applied to the FEM's displacements at the sites,
  // against MSDM (the estimator mismatch at the surface removed).
  std::vector<double> fem_lattice_estimator;
  FieldMetrics like_window, like_window_no_corners;
  // A rubber-wheel snapshot's field averaged in the grain's frame (run_dynamic_snapshot): the
  // specimen's tr(eps) sampled each time the grain's centre crosses a site column within
  // kGrainFrameHalfSamples spacings of the contact centre, each sample shifted by the columns
  // the grain has moved, then averaged (at a site only over the samples that reach it). A field
  // that moves with the grain is unchanged by it; the specimen's ringing, not locked to the
  // grain, averages down. Empty for a static comparison.
  std::vector<double> msdm_grain_frame;
  int grain_frame_samples = 0;
  // At each of those samples, k = -K..K: the force the grain presses the specimen with
  // (downwards positive, and forwards along the pass), from the specimen's sites' forces
  // (msdm::body_net_force); the static counterpart's grain presses with exactly grain_load_N.
  std::vector<double> grain_contact_fx_N, grain_contact_fy_N;
  std::vector<double> wheel_on_grain_N; // the wheel's load on the grain in that step
  // The snapshot's field averaged over every step of a short window of travel centred on the
  // contact centre (kTimeWindowSpacings): the grain rings on its contact springs at about a
  // megahertz (docs/g65.md), far faster than it crosses a spacing, and an instant catches any
  // phase of it; the window averages it out and moves the grain by a fraction of a spacing.
  std::vector<double> msdm_time_window;
  std::size_t time_window_steps = 0;
  double time_window_contact_fy_N = 0.0; // the contact force's average over the window
  FieldMetrics time_window_window, time_window_window_no_corners;

  double grain_load_N = 0.0;
  FieldMetrics grain_frame_window, grain_frame_window_no_corners;
  // A snapshot's static counterpart solved on the lattice itself (relaxed at rest): the
  // dynamic field against it is what the dynamics add (mass scaling, speed, drive, ringing),
  // and it against the FEM is the lattice's own static error, which the snapshot's comparison
  // with the FEM also contains. Empty for a static comparison.
  std::vector<double> msdm_at_rest;
  FieldMetrics at_rest_window, at_rest_window_no_corners;         // dynamic against at rest
  FieldMetrics at_rest_fem_window, at_rest_fem_window_no_corners; // at rest against the FEM
  std::size_t msdm_iterations = 0;
  double msdm_seconds = 0, fem_seconds = 0;
  std::size_t fem_dofs = 0;
};

// A lattice-refinement study: the case at refine 1, 2, 4, ... against one fine FEM. The load
// factor scales the grain's force: a small factor is the linear limit, where the lattice's
// geometric nonlinearity (its contact springs tilt as the surfaces slide, docs/validation.md)
// is negligible and lattice and FEM solve the same linear problem.
struct ConvergenceSpec {
  std::string name, case_file;
  FemConstants constants = FemConstants::lattice;
  std::vector<int> refine{1, 2, 4};
  int fem_refine = 8;
  double load_factor = 1.0;
};

struct ConvergenceStudy {
  std::string name, case_file;
  FemConstants constants = FemConstants::lattice;
  double load_factor = 1.0, force_N = 0.0;
  std::vector<int> refine;
  std::vector<double> h_m;
  std::vector<FieldMetrics> whole, window;
  double order_whole = 0, order_window = 0;
  // Well posed: the window without the grain-corner disks (sites), and cell averages of the
  // window's lattice cells against the continuum's exact cell averages (flux of u through the
  // cell's edges over its area); the corner disks alone, reported, not a goal. Cell averages
  // converge no faster than the corner singularity allows (tr(eps) ~ d^-0.24 bounds an L2 norm
  // that includes the corners at order about 0.76), so they are also reported without the
  // cells that touch a corner disk.
  std::vector<FieldMetrics> window_no_corners, corners, cells, cells_no_corners;
  double order_window_no_corners = 0, order_cells = 0, order_cells_no_corners = 0;
  int fem_refine = 0;
  std::size_t fem_dofs = 0;
  // GCI of the mean tr(eps) over the window (the peak strain sits at the grain's corner
  // singularity and does not converge, so it is reported but not used).
  Gci gci_mean_tr_eps;
  std::vector<double> min_tr_eps, mean_tr_eps;
  std::vector<SiteField> fields;        // MSDM per level
  std::vector<std::vector<double>> fem; // fine FEM sampled at each level's sites
};

struct SuiteSpec {
  struct Item {
    std::string name, case_file;
    std::vector<FemConstants> constants;
  };
  std::vector<Item> comparisons;
  std::vector<Item> dynamic;                // rubber-wheel snapshots: g65 case files
  std::vector<ConvergenceSpec> convergence; // [convergence] or [[convergence]]
};
SuiteSpec read_suite(const std::string& path); // paths resolved relative to the suite file

using Progress = void (*)(const std::string& what);

Comparison run_comparison(const std::string& name, const std::string& case_file,
                          FemConstants constants, Progress progress);
ConvergenceStudy run_convergence(const ConvergenceSpec& spec, Progress progress);

// Dynamic against static (issue 5): the specimen's volumetric strain at the moment the first
// grain of a rubber-wheel pass (g65 case, physical preset, a load low enough to stay elastic)
// crosses the contact centre, against the FEM of the same grain pressed statically there with
// the wheel's load at the centre. Shows what mass scaling, speed and the drive do to the field.
Comparison run_dynamic_snapshot(const std::string& name, const std::string& g65_case_file,
                                FemConstants constants, Progress progress);
// Samples each side of the contact centre in the grain-frame average: 2 K + 1 samples over 2 K
// spacings of travel (at 2.39 m/s and 100 um about 250 us).
inline constexpr int kGrainFrameHalfSamples = 3;
// The time window's length in spacings of travel: at 2.39 m/s and 100 um a quarter spacing is
// 10.5 us, about 14 periods of the grain's contact ringing (0.72-0.78 us on the D2 snapshot),
// while the grain moves at most an eighth of a spacing from the centre.
inline constexpr double kTimeWindowSpacings = 0.25;

// The contact window: |x| <= 1.5 w and within 1.5 w of the top, w the grain's width.
// The contact window of a block of nx x ny sites (row-major), exactly by site indices: within
// 1.5 w of the centre line and of the top row, w = grain_width_sites spacings (an integer).
std::vector<bool> contact_window(int nx, int ny, int grain_width_sites);
// Sites within 'radius_sites' spacings of the grain's bottom corners, at +-corner_half_sites
// spacings from the centre line on the top row (half-integers allowed: both given doubled).
std::vector<bool> corner_disks(int nx, int ny, int corner_x2, int radius2);

// Flat metric names for gates and reports, e.g. "moore_elastic.verification.window.rel_l2".
void add_metrics(std::map<std::string, double>& out, const Comparison& c);
void add_metrics(std::map<std::string, double>& out, const ConvergenceStudy& s);
std::string role(FemConstants constants); // "verification" or "validation"

} // namespace msdm::validation
