#include "msdm/wear_rate.hpp"

#include <algorithm>
#include <cmath>
#include <gsl/gsl_cdf.h>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace msdm {

double t_quantile_975(double dof) {
  return gsl_cdf_tdist_Pinv(0.975, dof);
}

namespace {

double mean_of(const std::vector<double>& v, std::size_t begin) {
  double s = 0.0;
  for (std::size_t k = begin; k < v.size(); ++k)
    s += v[k];
  return s / double(v.size() - begin);
}

double mser(const std::vector<double>& y, std::size_t d) {
  const double m = mean_of(y, d);
  double ss = 0.0;
  for (std::size_t k = d; k < y.size(); ++k)
    ss += (y[k] - m) * (y[k] - m);
  const double n = double(y.size() - d);
  return ss / (n * n);
}

double median_of(std::vector<double> v) {
  const auto mid = v.begin() + long(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  // An even count: the mean of the two middle values (the lower one is the largest before mid).
  return v.size() % 2 == 1 ? *mid : 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

// Running median over 2 h + 1 passes, the window cut short at the ends: it removes a burst of
// up to h passes and keeps a step (Tukey's smoother).
std::vector<double> running_median(const std::vector<double>& y, std::size_t h) {
  std::vector<double> out(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) {
    const std::size_t lo = k >= h ? k - h : 0, hi = std::min(y.size(), k + h + 1);
    out[k] = median_of({y.begin() + long(lo), y.begin() + long(hi)});
  }
  return out;
}

// Hampel's identifier: a pass whose wear lies more than kBurstThreshold robust standard
// deviations from the running median is a burst and takes the median's value; every other pass
// keeps its own. Only the bursts are changed, so MSER still sees the passes' own scatter (a
// smoothed series would be correlated from pass to pass, and MSER's late search then finds cuts
// past half a stationary run: 13 % of the time against 0.3 %).
std::vector<double> without_bursts(const std::vector<double>& y) {
  const std::vector<double> m = running_median(y, kBurstHalfWidth);
  std::vector<double> dev(y.size());
  double mean_dev = 0.0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    dev[k] = std::abs(y[k] - m[k]);
    mean_dev += dev[k] / double(y.size());
  }
  // The scale: 1.4826 MAD, or 1.2533 times the mean absolute deviation when over half the passes
  // sit on their median (few worn sites per pass, most of them equal); both are the standard
  // deviation for normal scatter (Iglewicz and Hoaglin 1993).
  const double mad = median_of(dev);
  const double scale = mad > 0.0 ? 1.4826 * mad : 1.2533 * mean_dev;
  std::vector<double> z(y);
  for (std::size_t k = 0; k < y.size(); ++k)
    if (dev[k] > kBurstThreshold * scale)
      z[k] = m[k];
  return z;
}

} // namespace

WearRate steady_wear_rate(const std::vector<double>& loss_mm3,
                          const std::vector<double>& distance_m) {
  if (loss_mm3.size() != distance_m.size())
    throw std::invalid_argument("steady_wear_rate: loss and distance differ in length");
  for (double d : distance_m)
    if (!(d > 0.0))
      throw std::invalid_argument("steady_wear_rate: a pass slid no distance");
  WearRate out;
  const std::size_t n = loss_mm3.size();
  out.passes = n;
  out.ci95_half_mm3_per_m = out.u_stat_mm3_per_m = std::numeric_limits<double>::infinity();
  if (n == 0)
    return out;
  std::vector<double> y(n);
  for (std::size_t k = 0; k < n; ++k)
    y[k] = loss_mm3[k] / distance_m[k];

  // Run-in: MSER over d <= n/2 (ties: the earliest), on the wear per metre with its bursts
  // replaced. On the raw series a single burst is most of the variance, so MSER would cut just
  // after the last burst of the run's first half and drop it from the rate
  // (docs/validation.md, "Bursts").
  const std::vector<double> typical = without_bursts(y);
  std::size_t best = 0;
  if (n >= 4) {
    double best_value = mser(typical, 0);
    for (std::size_t d = 1; d <= n / 2; ++d)
      if (const double v = mser(typical, d); v < best_value) {
        best_value = v;
        best = d;
      }
  }
  out.run_in_passes = best;
  const auto rate_after = [&](std::size_t d) {
    double loss = 0.0, dist = 0.0;
    for (std::size_t k = d; k < n; ++k) {
      loss += loss_mm3[k];
      dist += distance_m[k];
    }
    return loss / dist;
  };
  out.rate_mm3_per_m = rate_after(best);

  // Run length: the same search over three quarters of the run (at least a quarter left, so the
  // statistic of the last few passes cannot win by chance).
  if (n >= 8) {
    std::size_t late = best;
    double late_value = mser(typical, best);
    for (std::size_t d = n / 2 + 1; d <= 3 * n / 4; ++d)
      if (const double v = mser(typical, d); v < late_value) {
        late_value = v;
        late = d;
      }
    out.late_run_in_passes = late;
    out.run_in_settled = late == best;
    if (!out.run_in_settled)
      out.u_run_in_mm3_per_m = std::abs(out.rate_mm3_per_m - rate_after(late));
  }

  const std::size_t m = n - best;
  if (m < 4)
    return out; // too few passes for two batches of two: the interval stays infinite

  const std::size_t B = std::max<std::size_t>(2, std::size_t(std::floor(std::sqrt(double(m)))));
  out.batches = B;
  std::vector<double> batch(B, 0.0);
  for (std::size_t b = 0; b < B; ++b) {
    // Batch b holds passes [best + b m / B, best + (b + 1) m / B): sizes differ by at most one.
    const std::size_t lo = best + b * m / B, hi = best + (b + 1) * m / B;
    double l = 0.0, s = 0.0;
    for (std::size_t k = lo; k < hi; ++k) {
      l += loss_mm3[k];
      s += distance_m[k];
    }
    batch[b] = l / s;
  }
  const double bm = std::accumulate(batch.begin(), batch.end(), 0.0) / double(B);
  double ss = 0.0;
  for (double v : batch)
    ss += (v - bm) * (v - bm);
  const double sd = std::sqrt(ss / double(B - 1));
  const double t = t_quantile_975(double(B - 1));
  out.ci95_half_mm3_per_m = t * sd / std::sqrt(double(B));
  out.u_stat_mm3_per_m = sd / std::sqrt(double(B));

  if (B >= 3) {
    // Drift: least squares of the batch rates on the batch index, slope's standard error from
    // the residuals (B - 2 degrees of freedom).
    const double xm = 0.5 * double(B - 1);
    double sxx = 0.0, sxy = 0.0;
    for (std::size_t b = 0; b < B; ++b) {
      sxx += (double(b) - xm) * (double(b) - xm);
      sxy += (double(b) - xm) * (batch[b] - bm);
    }
    const double slope = sxy / sxx;
    double rss = 0.0;
    for (std::size_t b = 0; b < B; ++b) {
      const double r = batch[b] - bm - slope * (double(b) - xm);
      rss += r * r;
    }
    const double se = std::sqrt(rss / double(B - 2) / sxx);
    out.drift_per_batch_mm3_per_m = slope;
    out.drift_ci95_half = t_quantile_975(double(B - 2)) * se;
    out.stationary = std::abs(slope) <= out.drift_ci95_half;
  }
  out.stationary = out.stationary && out.run_in_settled;
  return out;
}

} // namespace msdm
