#pragma once
// Steady-state wear rate of one run (issue 14): the slope of cumulative volume loss against
// sliding distance after a run-in, with a 95 % confidence interval from batch means.
// - Run-in: the truncation point d that minimises the marginal standard error of what is left,
//   MSER(d) = var(z_d..z_n-1) / (n - d), over d up to half the passes (White 1997, "An effective
//   truncation heuristic for bias reduction in simulation output"), where y_k is the wear of
//   pass k per metre of sliding and z_k is y_k with its bursts replaced: a pass more than
//   kBurstThreshold robust standard deviations from the running median of 2 kBurstHalfWidth + 1
//   passes takes the median's value (Hampel's identifier). Wear comes in bursts (one pass taking
//   out a cluster of tens to hundreds of sites against a few), and on y MSER cuts just after
//   the last burst of the first half; on z the cut follows the typical pass, and a burst is
//   neither cut out for being a burst nor kept for it. The rate and its interval use y, bursts
//   included.
// - Rate: total loss after the run-in over the distance slid after it (the slope of the
//   cumulative curve through its end points, which is the mean of y weighted by distance).
// - Interval: the passes after the run-in in B = floor(sqrt(n)) (at least 2) consecutive
//   batches; the half-width is t(0.975, B - 1) s_B / sqrt(B) with s_B the standard deviation
//   of the batch rates, so correlation between neighbouring passes (the damaged surface each
//   grain leaves for the next) widens the interval as it should.
// - Stationarity: the line through the batch rates against their position; a run is stationary
//   unless that slope's 95 % interval excludes zero, or its run-in has not settled (below).
// - Run length: MSER (on z) searched again over d up to three quarters of the passes. A minimum
// past
//   half the run means the run-in lasts longer than the search allows, so the run is too short
//   for a steady rate (the usual MSER rule: a truncation point in the second half of the data
//   asks for a longer run). The rate stays the one from the first half; u_run_in, a numerical
//   (not statistical) standard uncertainty, is its difference from the rate after the later
//   truncation point, the bias that the unfinished run-in leaves in it. It is 0 for a settled run.

#include <cstddef>
#include <string_view>
#include <vector>

namespace msdm {

// The burst rule of the run-in search: the running median's half-width (bursts of up to 2
// consecutive passes leave it unchanged) and the threshold in robust standard deviations
// (Hampel's usual 3).
inline constexpr std::size_t kBurstHalfWidth = 2;
inline constexpr double kBurstThreshold = 3.0;

// The estimator in words, written with every rate (summary.json's wear_rate.method): a run
// folder whose rate another rule wrote gets this rule's numbers again from its passes.
inline constexpr std::string_view kWearRateMethod =
    "MSER run-in on the wear with its bursts replaced (Hampel: running median of 5 passes, 3 "
    "robust standard deviations), batch means (floor(sqrt(n)) batches), Student t 95 %; run "
    "length: MSER over 3/4 of the run";

struct WearRate {
  double rate_mm3_per_m = 0.0;
  double ci95_half_mm3_per_m = 0.0; // infinite when there are too few passes
  double u_stat_mm3_per_m = 0.0;    // standard uncertainty: the half-width / t quantile
  std::size_t passes = 0, run_in_passes = 0, batches = 0;
  bool stationary = true;
  double drift_per_batch_mm3_per_m = 0.0; // slope of the batch rates, with its half-width
  double drift_ci95_half = 0.0;
  bool run_in_settled = true;         // MSER over 3/4 of the run finds its cut in the first half
  std::size_t late_run_in_passes = 0; // that cut
  double u_run_in_mm3_per_m = 0.0;    // |rate - rate after the late cut| when not settled
  bool operator==(const WearRate&) const = default;
};

// loss_mm3[k], distance_m[k]: volume lost and distance slid in pass k (distance > 0).
// Throws std::invalid_argument on mismatched sizes or non-positive distances.
WearRate steady_wear_rate(const std::vector<double>& loss_mm3,
                          const std::vector<double>& distance_m);

// Two-sided 95 % quantile of Student's t with 'dof' degrees of freedom (GSL).
double t_quantile_975(double dof);

} // namespace msdm
