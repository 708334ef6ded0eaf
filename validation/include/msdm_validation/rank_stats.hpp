#pragma once
// Statistics for rankings and trends (model.md section 5): Spearman rho (GSL), Kendall tau-b,
// least-squares lines with R^2 (GSL), and interior maxima. n is small (4 materials, 5-6 loads),
// so callers also report the exact order.

#include <cstddef>
#include <vector>

namespace msdm::validation {

double spearman_rho(const std::vector<double>& a, const std::vector<double>& b);
// Kendall tau-b: (concordant - discordant) / sqrt((n0 - ties_a)(n0 - ties_b)).
double kendall_tau_b(const std::vector<double>& a, const std::vector<double>& b);

struct LineFit {
  double intercept = 0, slope = 0, r2 = 0;
};
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

// Index of the largest y if it is strictly inside (not at either end) and exceeds both ends
// by more than 'margin' (relative to the largest y); -1 otherwise.
int interior_maximum(const std::vector<double>& y, double margin);

// Fraction of consecutive steps with y rising (sign +1) or falling (-1).
double monotone_fraction(const std::vector<double>& y, int sign);

} // namespace msdm::validation
