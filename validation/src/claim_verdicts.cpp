#include "msdm_validation/claim_verdicts.hpp"

#include <algorithm>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <memory>
#include <stdexcept>
#include <string>

namespace msdm::validation {

namespace {

// Phi(z) with the degenerate cases of zero uncertainty made exact.
double probability_positive(double mean, double sd) {
  if (sd <= 0.0)
    return mean > 0.0 ? 1.0 : 0.0;
  return gsl_cdf_ugaussian_P(mean / sd);
}

using Rng = std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)>;
Rng make_rng(std::uint64_t seed) {
  Rng r(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(r.get(), static_cast<unsigned long>(seed));
  return r;
}

double draw(gsl_rng* r, const Uncertain& v) {
  const double u = v.u();
  return u > 0.0 ? v.value + gsl_ran_gaussian(r, u) : v.value;
}

// The least-squares slope is sum c_i y_i with c_i = (x_i - mean x) / sxx: linear in y, so its
// variance (and covariances with other linear statistics) follow from the y's exactly.
std::vector<double> slope_weights(const std::vector<double>& x, const char* who) {
  const double n = double(x.size());
  double xm = 0.0;
  for (double v : x)
    xm += v / n;
  double sxx = 0.0;
  for (double v : x)
    sxx += (v - xm) * (v - xm);
  if (!(sxx > 0.0))
    throw std::invalid_argument(std::string(who) + ": all x are equal");
  std::vector<double> c;
  for (double v : x)
    c.push_back((v - xm) / sxx);
  return c;
}

} // namespace

Verdict verdict_from(double p_claim, double p_opposite) {
  if (p_claim >= kVerdictConfidence)
    return Verdict::holds;
  if (p_opposite >= kVerdictConfidence)
    return Verdict::does_not_hold;
  return Verdict::unresolved;
}

double probability_greater(const Uncertain& a, const Uncertain& b) {
  return probability_positive(a.value - b.value, std::hypot(a.u(), b.u()));
}

ClaimVerdict ranking_verdict(const std::vector<Uncertain>& largest_first, std::uint64_t seed,
                             int draws) {
  if (largest_first.size() < 2)
    throw std::invalid_argument("ranking_verdict: a ranking needs at least two values");
  ClaimVerdict out;
  // A pair refutes the strict order when it is not in it (reversed or tied) at 95 %: for
  // values with an uncertainty a tie has probability 0, for exact values (nothing wore in
  // either) it is certain.
  for (std::size_t k = 0; k + 1 < largest_first.size(); ++k)
    out.p_opposite =
        std::max(out.p_opposite, 1.0 - probability_greater(largest_first[k], largest_first[k + 1]));
  Rng rng = make_rng(seed);
  int ordered = 0;
  std::vector<double> v(largest_first.size());
  for (int d = 0; d < draws; ++d) {
    for (std::size_t k = 0; k < v.size(); ++k)
      v[k] = draw(rng.get(), largest_first[k]);
    ordered += std::is_sorted(v.begin(), v.end(), std::greater<double>()) &&
                       std::adjacent_find(v.begin(), v.end()) == v.end()
                   ? 1
                   : 0;
  }
  out.p_claim = double(ordered) / double(draws);
  out.verdict = verdict_from(out.p_claim, out.p_opposite);
  return out;
}

ClaimVerdict trend_verdict(const std::vector<double>& x, const std::vector<Uncertain>& y,
                           int sign) {
  if (x.size() != y.size() || x.size() < 2 || (sign != 1 && sign != -1))
    throw std::invalid_argument("trend_verdict: needs matching x and y (n >= 2), sign +-1");
  const std::vector<double> c = slope_weights(x, "trend_verdict");
  double slope = 0.0, var = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    slope += c[i] * y[i].value;
    var += c[i] * c[i] * y[i].u() * y[i].u();
  }
  ClaimVerdict out;
  out.p_claim = probability_positive(sign * slope, std::sqrt(var));
  out.p_opposite = 1.0 - out.p_claim; // the other sign, or exactly flat without uncertainty
  out.verdict = verdict_from(out.p_claim, out.p_opposite);
  return out;
}

namespace {

// P(|N / D| <= tolerance) and, as what refutes it, the larger of P(N / D > tolerance) and
// P(N / D < -tolerance); N = sum a_i y_i and D = sum b_i y_i. A parametric bootstrap (the values
// drawn as independent normals, seeded so it is repeatable), not the delta method: when a value's
// uncertainty is a large part of it, N and D move together and the linearised ratio is far too
// sure. A draw whose D is not positive has no relative size and counts for neither side; exact
// values (no uncertainty) give exact answers.
ClaimVerdict ratio_within(const std::vector<double>& a, const std::vector<double>& b,
                          const std::vector<Uncertain>& y, double tolerance, std::uint64_t seed = 1,
                          int draws = 20000) {
  bool exact = true;
  for (const Uncertain& v : y)
    exact = exact && !(v.u() > 0.0);
  Rng rng = make_rng(seed);
  const int n_draws = exact ? 1 : draws;
  int inside = 0, above = 0, below = 0;
  for (int d = 0; d < n_draws; ++d) {
    double num = 0.0, den = 0.0;
    for (std::size_t i = 0; i < y.size(); ++i) {
      const double v = draw(rng.get(), y[i]);
      num += a[i] * v;
      den += b[i] * v;
    }
    if (!(den > 0.0))
      continue;
    const double r = num / den;
    inside += std::abs(r) <= tolerance ? 1 : 0;
    above += r > tolerance ? 1 : 0;
    below += r < -tolerance ? 1 : 0;
  }
  ClaimVerdict out;
  out.p_claim = double(inside) / double(n_draws);
  out.p_opposite = double(std::max(above, below)) / double(n_draws);
  out.verdict = verdict_from(out.p_claim, out.p_opposite);
  return out;
}

// The same relative to the mean of y.
ClaimVerdict relative_within(const std::vector<double>& a, const std::vector<Uncertain>& y,
                             double tolerance) {
  return ratio_within(a, std::vector<double>(y.size(), 1.0 / double(y.size())), y, tolerance);
}

void check_tolerance(double tolerance, const char* who) {
  if (!(tolerance >= 0.0))
    throw std::invalid_argument(std::string(who) + ": the tolerance must be >= 0");
}

} // namespace

ClaimVerdict flat_verdict(const std::vector<double>& x, const std::vector<Uncertain>& y,
                          double tolerance) {
  if (x.size() != y.size() || x.size() < 2)
    throw std::invalid_argument("flat_verdict: needs matching x and y (n >= 2)");
  check_tolerance(tolerance, "flat_verdict");
  // The fitted change over the range: slope x range = sum (c_i range) y_i.
  std::vector<double> a = slope_weights(x, "flat_verdict");
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  for (double& v : a)
    v *= *hi - *lo;
  return relative_within(a, y, tolerance);
}

ClaimVerdict linear_verdict(const std::vector<double>& x, const std::vector<Uncertain>& y,
                            double tolerance) {
  if (x.size() != y.size() || x.size() < 3)
    throw std::invalid_argument("linear_verdict: needs matching x and y (n >= 3)");
  check_tolerance(tolerance, "linear_verdict");
  // With t = (x - mid) / (range / 2) in [-1, 1], the best quadratic's t^2 coefficient is its
  // sag below (or bulge above) the chord at mid-range. Least squares' t^2 coefficient is the
  // coefficient of the part of t^2 orthogonal to 1 and t over the points (Gram-Schmidt):
  // p = t^2 - (sum t^3 / sum t'^2) t' - mean(t^2), t' = t - mean(t); coefficient sum p_i y_i /
  // sum p_i^2.
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  const double mid = 0.5 * (*lo + *hi), half = 0.5 * (*hi - *lo);
  if (!(half > 0.0))
    throw std::invalid_argument("linear_verdict: all x are equal");
  const double n = double(x.size());
  std::vector<double> t, tc;
  double tm = 0.0, t2m = 0.0;
  for (double v : x) {
    t.push_back((v - mid) / half);
    tm += t.back() / n;
    t2m += t.back() * t.back() / n;
  }
  double stt = 0.0, st3 = 0.0;
  for (double v : t) {
    tc.push_back(v - tm);
    stt += tc.back() * tc.back();
    st3 += tc.back() * v * v;
  }
  std::vector<double> p;
  double spp = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    p.push_back(t[i] * t[i] - st3 / stt * tc[i] - t2m);
    spp += p.back() * p.back();
  }
  if (!(spp > 1e-12))
    throw std::invalid_argument("linear_verdict: needs three distinct x");
  for (double& v : p)
    v /= spp;
  return relative_within(p, y, tolerance);
}

ClaimVerdict converges_verdict(const std::vector<Uncertain>& finest_first, double tolerance) {
  if (finest_first.size() < 2)
    throw std::invalid_argument("converges_verdict: needs the two finest values");
  check_tolerance(tolerance, "converges_verdict");
  std::vector<double> a(finest_first.size(), 0.0), b(finest_first.size(), 0.0);
  a[0] = -1.0;
  a[1] = 1.0;
  b[0] = 1.0;
  return ratio_within(a, b, finest_first, tolerance);
}

ClaimVerdict interior_maximum_verdict(const std::vector<Uncertain>& y, std::uint64_t seed,
                                      int draws) {
  if (y.size() < 3)
    throw std::invalid_argument("interior_maximum_verdict: needs at least three values");
  Rng rng = make_rng(seed);
  int inside = 0;
  std::vector<double> v(y.size());
  for (int d = 0; d < draws; ++d) {
    for (std::size_t k = 0; k < v.size(); ++k)
      v[k] = draw(rng.get(), y[k]);
    const std::size_t at = std::size_t(std::max_element(v.begin(), v.end()) - v.begin());
    inside += at != 0 && at + 1 != v.size() ? 1 : 0;
  }
  ClaimVerdict out;
  out.p_claim = double(inside) / double(draws);
  out.p_opposite = 1.0 - out.p_claim;
  out.verdict = verdict_from(out.p_claim, out.p_opposite);
  return out;
}

} // namespace msdm::validation
