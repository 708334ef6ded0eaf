#pragma once
// Verdicts with three outcomes (issue 14, docs/validation.md): a number the wear suite judges is
// a value with a numerical and a statistical standard uncertainty, combined as a root sum of
// squares (ASME V&V 20's validation uncertainty without the input part). A claim
// - holds when it is true with probability >= 0.95 under that uncertainty,
// - does not hold when its opposite is true with probability >= 0.95,
// - is unresolved otherwise.
// Values are taken as independent normal variables with their standard uncertainty.

#include "msdm_validation/verdict.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

namespace msdm::validation {

struct Uncertain {
  double value = 0.0;
  double u_num = 0.0;  // standard uncertainty from the numerics (dt, mass scale, domain)
  double u_stat = 0.0; // standard uncertainty from the scatter (the rate's interval)
  double u() const { return std::hypot(u_num, u_stat); }
};

struct ClaimVerdict {
  Verdict verdict = Verdict::unresolved;
  double p_claim = 0.0;    // probability that the claim is true
  double p_opposite = 0.0; // probability of what would refute it
};

inline constexpr double kVerdictConfidence = 0.95;

// Probability that a > b.
double probability_greater(const Uncertain& a, const Uncertain& b);

// The claim "values are in this order, largest first". p_claim: the probability of the whole
// order (a parametric bootstrap of 'draws' draws, seeded so it is repeatable); p_opposite: the
// largest probability that a pair of neighbours is not in the claimed order (the other way
// round, or tied: exact equal values). It does not hold when some neighbour pair is out of order
// at 95 %.
ClaimVerdict ranking_verdict(const std::vector<Uncertain>& largest_first, std::uint64_t seed = 1,
                             int draws = 20000);

// The claim "y rises with x" (sign +1) or "falls" (-1): the least-squares slope and its standard
// uncertainty from the values' uncertainties (the slope is linear in y).
ClaimVerdict trend_verdict(const std::vector<double>& x, const std::vector<Uncertain>& y, int sign);

// The claim "y is flat in x": the fitted change over the range, slope (x_max - x_min) / mean(y),
// is within +-tolerance. p_claim = P(|change| <= tolerance), p_opposite the larger of
// P(change > tolerance) and P(change < -tolerance), both by a seeded parametric bootstrap of the
// values (20 000 draws), so that a wide uncertainty leaves the claim unresolved rather than
// refuting it. A series whose mean is not positive has no relative change (unresolved).
ClaimVerdict flat_verdict(const std::vector<double>& x, const std::vector<Uncertain>& y,
                          double tolerance);

// The claim "y is linear in x": the best quadratic's departure from its chord at mid-range (its
// x^2 coefficient times (range / 2)^2), relative to the mean, is within +-tolerance; it needs
// three distinct x. Probabilities as in flat_verdict.
ClaimVerdict linear_verdict(const std::vector<double>& x, const std::vector<Uncertain>& y,
                            double tolerance);

// The claim "the last refinement changes y by at most tolerance": (y[1] - y[0]) / y[0] within
// +-tolerance, finest first (e.g. dt factors ascending); probabilities as in flat_verdict.
ClaimVerdict converges_verdict(const std::vector<Uncertain>& finest_first, double tolerance);

// The claim "y has its maximum strictly inside the range": p_claim the bootstrap probability
// that the largest value is not at either end; p_opposite that it is at an end.
ClaimVerdict interior_maximum_verdict(const std::vector<Uncertain>& y, std::uint64_t seed = 1,
                                      int draws = 20000);

// From the two probabilities to the word.
Verdict verdict_from(double p_claim, double p_opposite);

} // namespace msdm::validation
