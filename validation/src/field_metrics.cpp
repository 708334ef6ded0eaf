#include "msdm_validation/field_metrics.hpp"

#include <cmath>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_statistics_double.h>
#include <limits>
#include <stdexcept>

namespace msdm::validation {

FieldMetrics compare_fields(const std::vector<double>& a, const std::vector<double>& b,
                            const std::vector<Point2>& at, const std::vector<bool>& mask) {
  if (a.size() != b.size() || a.size() != at.size() || a.size() != mask.size())
    throw std::invalid_argument("compare_fields: sizes differ");
  FieldMetrics m;
  std::vector<double> xa, xb;
  double num = 0, den = 0;
  std::size_t agree = 0;
  m.min_a = m.min_b = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!mask[k] || !std::isfinite(a[k]) || !std::isfinite(b[k]))
      continue;
    xa.push_back(a[k]);
    xb.push_back(b[k]);
    const double d = a[k] - b[k];
    num += d * d;
    den += b[k] * b[k];
    if (std::abs(d) > m.max_abs_error) {
      m.max_abs_error = std::abs(d);
      m.max_error_at = at[k];
    }
    agree += (a[k] > 0) == (b[k] > 0) ? 1 : 0;
    m.min_a = std::min(m.min_a, a[k]);
    m.min_b = std::min(m.min_b, b[k]);
  }
  // The most compressive point; symmetric problems have mirror twins with equal values (to
  // round-off), so ties within 1e-9 go to the largest x, then the largest y: both fields then
  // pick the same twin.
  auto argmin = [&](const std::vector<double>& v, double lo) {
    Point2 best{-INFINITY, -INFINITY};
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (!mask[k] || !std::isfinite(a[k]) || !std::isfinite(b[k]))
        continue;
      if (v[k] <= lo + 1e-9 * std::abs(lo) &&
          (at[k].x > best.x || (at[k].x == best.x && at[k].y > best.y)))
        best = at[k];
    }
    return best;
  };
  m.min_a_at = argmin(a, m.min_a);
  m.min_b_at = argmin(b, m.min_b);
  m.points = xa.size();
  if (m.points < 2)
    throw std::invalid_argument("compare_fields: fewer than two points to compare");
  m.rel_l2 = std::sqrt(num / den);
  m.pearson_r = gsl_stats_correlation(xa.data(), 1, xb.data(), 1, xa.size());
  m.sign_agreement = double(agree) / double(m.points);
  m.min_distance_m = std::hypot(m.min_a_at.x - m.min_b_at.x, m.min_a_at.y - m.min_b_at.y);
  return m;
}

double observed_order(const std::vector<double>& h, const std::vector<double>& error) {
  std::vector<double> lh, le;
  for (std::size_t k = 0; k < h.size(); ++k) {
    lh.push_back(std::log(h[k]));
    le.push_back(std::log(error[k]));
  }
  double c0, c1, cov00, cov01, cov11, sumsq;
  gsl_fit_linear(lh.data(), 1, le.data(), 1, lh.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
  return c1;
}

Gci grid_convergence_index(double f1, double f2, double f3, double r) {
  // Celik et al., J. Fluids Eng. 130 (2008) 078001, constant refinement ratio.
  Gci g;
  const double e21 = f2 - f1, e32 = f3 - f2;
  if (e21 == 0 || e32 / e21 <= 0)
    return g; // oscillatory or converged to round-off: no apparent order
  g.order = std::log(std::abs(e32 / e21)) / std::log(r);
  g.extrapolated = (std::pow(r, g.order) * f1 - f2) / (std::pow(r, g.order) - 1);
  g.gci_fine = 1.25 * std::abs(e21 / f1) / (std::pow(r, g.order) - 1);
  g.valid = true;
  return g;
}

} // namespace msdm::validation
