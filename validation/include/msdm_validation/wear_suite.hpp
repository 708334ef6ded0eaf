#pragma once
// The wear suite (validation/wear_suite.toml): runs rubber-wheel sweeps and checks the thesis's
// findings (cases/experiments/findings.csv) on them: rankings (exact order, Spearman, Kendall
// tau-b, at each load and pooled), linearity (R^2, intercept), rises/falls, interior maxima,
// sand damage against hardness; each claim re-checked with more seeds and a halved dt
// (robustness), and against an Archard baseline (wear ~ load x distance / hardness).

#include "msdm/g65_case.hpp"
#include "msdm_runner/sweep_table.hpp"
#include "msdm_validation/claim_verdicts.hpp"
#include "msdm_validation/verdict.hpp"

#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace msdm::validation {

struct WearSweepSpec {
  std::string name, case_file;
};

struct WearClaimSpec {
  std::string id;    // findings.csv row
  std::string sweep; // WearSweepSpec::name
  std::string check; // ranking | linear | rises | falls | flat | interior_max | sand_hardness |
                     // converges (along dt_factor)
  std::string across = runner::col::load_N; // the swept column
  std::vector<std::string> materials; // the series' values (material names by default), in the
                                      // claimed order for 'ranking' (most wear first)
  double tolerance = 0.0;             // 'flat': largest relative change; 'interior_max': margin
  bool robustness = false;            // re-check with the suite's seeds and halved dt
  bool monotone = false;              // 'rises'/'falls': every step of the means, not the trend
  std::string series = runner::col::material; // the column that tells the series apart
};

struct WearSuiteSpec {
  std::string file;
  std::vector<WearSweepSpec> sweeps;
  std::vector<WearClaimSpec> claims;
  std::vector<long> robustness_seeds;
  double robustness_dt_factor = 0.5; // 1: no dt variant (u_num then not estimated from dt)
  // An alternative model of how a grain enters the contact ([robustness]
  // entry_spread_spacings, 0: none): the robust claims' physical-preset sweeps rerun with every
  // grain started over this spread (wheel.entry_spread_spacings). The wear depends on the entry,
  // which the thesis does not fix, so a claim is judged under both entries, and a verdict with
  // uncertainty that differs between them is unresolved (entry_verdict below).
  double robustness_entry_spread = 0.0;
  // What the claims judge: "volume_loss" (the volume worn over the run's passes) or "wear_rate"
  // (the steady-state rate after the run-in, mm^3/m, with each run's batch-means standard error
  // as its statistical uncertainty; msdm/wear_rate.hpp). Sand damage for sand_hardness either
  // way.
  std::string measure = runner::col::volume_loss;
  // The mass scale's share of u_num, relative to each judged wear value (not sand damage):
  // measured by the mass-scaling study (docs/g65.md), one global number; 0: not counted.
  double u_num_mass_scale = 0.0;
  // The domain's share, the same way: the change of a wear rate when the specimen doubles in
  // width and depth (docs/g65.md, "Run length"); 0: not counted.
  double u_num_domain = 0.0;
  // The time step's share, the same way: the change of a wear rate when dt halves, for a suite
  // that prices dt from a study instead of a dt variant of its own sweeps; 0: not counted.
  double u_num_dt = 0.0;
  // All three, combined as a root sum of squares: the relative u_num every judged wear value of
  // a physical-preset sweep carries (the thesis presets' numerics are the thesis's own).
  double u_num_relative() const { return std::hypot(u_num_mass_scale, u_num_domain, u_num_dt); }
};

WearSuiteSpec read_wear_suite(const std::string& path); // throws msdm::InputError

struct WearSuiteOptions {
  std::string out;
  int jobs = 1;
  bool resume = false;
  bool quiet = false;
};

// One row of a sweep.csv (its columns: runner/src/sweep_table.cpp).
using runner::SweepRow;

struct ClaimOutcome {
  std::string id, check, sweep, variant; // variant: "base", "seed 2", "dt/2", ...
  bool holds = false;
  // holds or does not hold; untestable when nothing wore in any run the claim reads (a ranking
  // or a trend of zeros says nothing about the model).
  Verdict verdict = Verdict::does_not_hold;
  std::string detail; // numbers behind the verdict, one line
  std::map<std::string, double> metrics;
  // The same claim judged with uncertainty (docs/validation.md, "Verdicts"): holds, does not
  // hold or unresolved at 95 %; p_claim NaN where the check has no uncertainty model yet.
  Verdict verdict_u = Verdict::unresolved;
  double p_claim = 0.0;
  std::string detail_u;
  // Whether verdict_u, p_claim and detail_u were judged: on the base and the entry variant.
  bool judged_u = false;
};

// A claim's verdict with uncertainty under two models of an input the thesis leaves open (the
// grains' entry): it holds or does not hold only when it does so under both; when the two
// differ, or either is untestable while the other is not, the claim is unresolved; untestable
// when both are.
Verdict entry_verdict(Verdict base, Verdict alternative);

// One curve of a sweep: at each value of c.across the mean over its runs (runs that differ only
// in seed), their sample standard deviation and count; one curve per value of c.series listed
// in c.materials. Throws std::runtime_error when a run did not finish or a curve has no runs.
struct MeanSeries {
  std::vector<double> x, y, sd;
  std::vector<int> n;
};
std::map<std::string, MeanSeries>
mean_series(const WearClaimSpec& c, const std::vector<SweepRow>& rows, const std::string& column);

// Each series' points with their uncertainty: the value is the mean over the replicate sweeps
// (the base and its seed variants), u_stat the standard error over them (with one replicate:
// over the sweep's own seeds at that point; infinite when there is a single run), u_num the
// change the dt variant makes (0 without one: not estimated), combined as a root sum of squares
// with u_num_relative x |value| (the mass scale's and the domain's shares,
// WearSuiteSpec::u_num_relative()).
// With u_column (a run's own standard uncertainty, e.g. wear_rate_u_stat, the batch means'
// standard error), a point's u_stat is the larger of the scatter over replicates (when there
// are several) and the within-run uncertainty of the mean, so one long run per point is enough
// for a finite u_stat. A run whose u_column is empty (too few passes for an interval) makes its
// point's u_stat infinite. With u_num_column (a run's own numerical uncertainty, e.g.
// wear_rate_u_run_in, the bias an unsettled run-in leaves), the mean of it over the point's runs
// joins u_num in quadrature: a bias of one sign does not average down over replicates.
std::map<std::string, std::vector<Uncertain>>
uncertain_series(const WearClaimSpec& c,
                 const std::vector<const std::vector<SweepRow>*>& replicates,
                 const std::vector<SweepRow>* dt_variant, const std::string& column,
                 const std::string& u_column = "", double u_num_relative = 0.0,
                 const std::string& u_num_column = "");

// Judges every check with uncertainty (docs/validation.md, "Verdicts"): a ranking on the means
// over the swept values; rises, falls, flat, linear, interior_max and converges on every series;
// sand_hardness as the ranking of the materials' mean sand damage by hardness_HRC (one per
// material, in c.materials' order; the harder, the more damage) and a rise along the swept value
// for every material.
void judge_with_uncertainty(const WearClaimSpec& c,
                            const std::map<std::string, std::vector<Uncertain>>& s,
                            const std::vector<double>& xs, ClaimOutcome& o,
                            const std::vector<double>& hardness_HRC = {});

// A variant of a sweep: every run's seed replaced by 'seed' (> 0; for a sweep over seeds,
// shifted by 1000 seed so the runs keep distinct seeds), dt multiplied by dt_factor and, with
// entry_spread > 0, every run's wheel.entry_spread_spacings set to it.
G65File sweep_variant(G65File f, long seed, double dt_factor, double entry_spread = 0.0);

// Evaluates one claim on the rows of its sweep ('wear_column': volume_loss, or sand damage).
ClaimOutcome check_claim(const WearClaimSpec& claim, const std::vector<SweepRow>& rows,
                         const std::string& wear_column);

// What one sweep of the suite cost: the runs' own wall times (summary.json timings, so a
// resumed suite reports the time the runs took when they ran).
struct SweepTiming {
  std::string folder; // under sweeps/
  int runs = 0;
  double run_seconds = 0.0; // sum over the runs
  double steps = 0.0;       // time steps over the runs
  long grain_passes = 0;    // runs x grains
};

struct WearSuiteResult {
  std::vector<SweepTiming> timings;           // in the order the sweeps ran
  std::vector<ClaimOutcome> outcomes;         // base, then robustness variants
  std::vector<ClaimOutcome> archard;          // the same claims, Archard's predictions
  std::map<std::string, double> metrics;      // wear.<claim>.<metric> for the gates
  std::vector<std::string> calibration_lines; // the global calibration, for the report
};

WearSuiteResult run_wear_suite(const WearSuiteSpec& spec, const WearSuiteOptions& opt);

} // namespace msdm::validation
