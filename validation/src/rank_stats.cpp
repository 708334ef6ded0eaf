#include "msdm_validation/rank_stats.hpp"

#include <algorithm>
#include <cmath>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_statistics_double.h>
#include <stdexcept>

namespace msdm::validation {

double spearman_rho(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.size() < 2)
    throw std::invalid_argument("spearman_rho: two equal series of at least 2 values");
  std::vector<double> work(2 * a.size());
  return gsl_stats_spearman(a.data(), 1, b.data(), 1, a.size(), work.data());
}

double kendall_tau_b(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.size() < 2)
    throw std::invalid_argument("kendall_tau_b: two equal series of at least 2 values");
  double concordant = 0, discordant = 0, ties_a = 0, ties_b = 0, pairs = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = i + 1; j < a.size(); ++j) {
      const double da = a[i] - a[j], db = b[i] - b[j];
      pairs += 1;
      if (da == 0 && db == 0) {
        ties_a += 1;
        ties_b += 1;
      } else if (da == 0) {
        ties_a += 1;
      } else if (db == 0) {
        ties_b += 1;
      } else if ((da > 0) == (db > 0)) {
        concordant += 1;
      } else {
        discordant += 1;
      }
    }
  const double denom = std::sqrt((pairs - ties_a) * (pairs - ties_b));
  return denom > 0 ? (concordant - discordant) / denom : 0.0;
}

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 2)
    throw std::invalid_argument("fit_line: two equal series of at least 2 values");
  LineFit f;
  double c00, c01, c11, sumsq;
  gsl_fit_linear(x.data(), 1, y.data(), 1, x.size(), &f.intercept, &f.slope, &c00, &c01, &c11,
                 &sumsq);
  const double mean = gsl_stats_mean(y.data(), 1, y.size());
  double tss = 0;
  for (double v : y)
    tss += (v - mean) * (v - mean);
  f.r2 = tss > 0 ? 1.0 - sumsq / tss : 0.0;
  return f;
}

int interior_maximum(const std::vector<double>& y, double margin) {
  if (y.size() < 3)
    return -1;
  const std::size_t k = std::size_t(std::max_element(y.begin(), y.end()) - y.begin());
  if (k == 0 || k + 1 == y.size())
    return -1;
  const double top = y[k];
  const double m = margin * std::abs(top);
  return (top - y.front() > m && top - y.back() > m) ? int(k) : -1;
}

double monotone_fraction(const std::vector<double>& y, int sign) {
  if (y.size() < 2)
    return 0.0;
  std::size_t good = 0;
  for (std::size_t i = 1; i < y.size(); ++i)
    good += (sign > 0 ? y[i] > y[i - 1] : y[i] < y[i - 1]) ? 1 : 0;
  return double(good) / double(y.size() - 1);
}

} // namespace msdm::validation
