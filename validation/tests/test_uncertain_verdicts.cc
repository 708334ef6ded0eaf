// The steady-state wear-rate estimator on synthetic cumulative-loss series with a known slope
// and noise (coverage of its 95 % interval, run-in detection, a drifting series flagged), and
// the three-outcome verdicts on constructed cases.

#include "msdm/wear_rate.hpp"
#include "msdm_validation/claim_verdicts.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gtest/gtest.h>
#include <stdexcept>

namespace msdm::validation {
namespace {

struct Series {
  std::vector<double> loss_mm3, distance_m;
};

// Pass k slides 'dist' metres and loses rate x dist (1 + noise) mm^3, plus 'run_in_extra'
// mm^3 in each of the first 'run_in' passes, plus a drift of 'drift' x k in the rate.
Series synthetic(gsl_rng* r, int n, double rate, double noise, int run_in, double run_in_extra,
                 double drift = 0.0) {
  Series s;
  for (int k = 0; k < n; ++k) {
    const double dist = 0.0103;
    double loss = (rate + drift * k) * dist * (1.0 + noise * gsl_ran_gaussian(r, 1.0));
    if (k < run_in)
      loss += run_in_extra;
    s.loss_mm3.push_back(loss);
    s.distance_m.push_back(dist);
  }
  return s;
}

// One series from its own generator seeded with 'seed'.
Series seeded(unsigned long seed, int n, double rate, double noise, int run_in, double run_in_extra,
              double drift = 0.0) {
  gsl_rng* r = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(r, seed);
  Series s = synthetic(r, n, rate, noise, run_in, run_in_extra, drift);
  gsl_rng_free(r);
  return s;
}

TEST(WearRate, IntervalCoversTheTrueSlopeAtAbout95Percent) {
  gsl_rng* r = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(r, 11);
  const double rate = 12.5; // mm^3/m
  int covered = 0, stationary = 0, settled = 0;
  const int trials = 2000;
  double width = 0.0;
  for (int t = 0; t < trials; ++t) {
    const Series s = synthetic(r, 64, rate, 0.6, 0, 0.0);
    const WearRate w = steady_wear_rate(s.loss_mm3, s.distance_m);
    covered += std::abs(w.rate_mm3_per_m - rate) <= w.ci95_half_mm3_per_m ? 1 : 0;
    stationary += w.stationary ? 1 : 0;
    settled += w.run_in_settled ? 1 : 0;
    EXPECT_EQ(w.u_run_in_mm3_per_m > 0.0, !w.run_in_settled);
    width += w.ci95_half_mm3_per_m / trials;
  }
  gsl_rng_free(r);
  const double coverage = double(covered) / trials;
  std::printf("coverage %.3f, mean half-width %.3f mm^3/m (rate %.1f, 60 %% noise per pass), "
              "stationary %.3f, run-in settled %.3f\n",
              coverage, width, rate, double(stationary) / trials, double(settled) / trials);
  // MSER cuts a few passes even from a stationary series, choosing the cut that looks least
  // noisy, which makes the interval slightly short (coverage about 0.93 here, not 0.95).
  EXPECT_GT(coverage, 0.92);
  EXPECT_LT(coverage, 0.98);
  EXPECT_GT(double(stationary) / trials, 0.9);
  // A stationary run is almost never called too short (0.997 settled here).
  EXPECT_GT(double(settled) / trials, 0.98);
  // Expected half-width: t(7) 0.6 rate / sqrt(n - run-in); about 2.1 mm^3/m here.
  EXPECT_GT(width, 1.5);
  EXPECT_LT(width, 3.0);
}

TEST(WearRate, RunInIsCutAndTheSlopeRecovered) {
  // The first 8 passes lose an extra 0.5 mm^3 each (a fresh surface): 4x the steady loss.
  const Series s = seeded(5, 60, 12.5, 0.2, 8, 0.5);
  const WearRate w = steady_wear_rate(s.loss_mm3, s.distance_m);
  std::printf("run-in %zu passes, rate %.2f +- %.2f mm^3/m\n", w.run_in_passes, w.rate_mm3_per_m,
              w.ci95_half_mm3_per_m);
  EXPECT_GE(w.run_in_passes, 8u);
  EXPECT_LE(w.run_in_passes, 12u);
  EXPECT_NEAR(w.rate_mm3_per_m, 12.5, w.ci95_half_mm3_per_m);
  // Without the cut the rate would be about 12.5 + 8 x 0.5 / (60 x 0.0103) = 19 mm^3/m.
  EXPECT_LT(w.rate_mm3_per_m, 14.0);
}

TEST(WearRate, ADriftingRateIsNotStationary) {
  // The rate doubles over the run: 10 -> 20 mm^3/m.
  const Series s = seeded(9, 64, 10.0, 0.1, 0, 0.0, 10.0 / 64);
  const WearRate w = steady_wear_rate(s.loss_mm3, s.distance_m);
  EXPECT_FALSE(w.stationary);
  EXPECT_GT(w.drift_per_batch_mm3_per_m, w.drift_ci95_half);
}

TEST(WearRate, ARunInLongerThanHalfTheRunIsFlaggedWithItsBias) {
  // The first 50 of 80 passes lose an extra 0.5 mm^3 each: the run-in outlasts MSER's search
  // over the first half, so the rate from that search still carries part of it.
  const Series s = seeded(3, 80, 12.5, 0.2, 50, 0.5);
  const WearRate w = steady_wear_rate(s.loss_mm3, s.distance_m);
  std::printf("run-in %zu, late run-in %zu, rate %.2f, u_run_in %.2f mm^3/m\n", w.run_in_passes,
              w.late_run_in_passes, w.rate_mm3_per_m, w.u_run_in_mm3_per_m);
  EXPECT_FALSE(w.run_in_settled);
  EXPECT_FALSE(w.stationary);
  EXPECT_GE(w.late_run_in_passes, 50u);
  EXPECT_LE(w.late_run_in_passes, 54u);
  // The first-half search finds no cut that helps and keeps every pass: 12.5 + 50 x 0.5 /
  // (80 x 0.0103) = 42.8 mm^3/m; after the late cut the steady 12.5. u_run_in is the gap between
  // them, so it covers the bias.
  EXPECT_GT(w.rate_mm3_per_m, 20.0);
  EXPECT_NEAR(w.u_run_in_mm3_per_m, w.rate_mm3_per_m - 12.5, 1.5);

  // The same run-in over 160 passes settles inside the first half: no flag, no share.
  const Series longer = seeded(3, 160, 12.5, 0.2, 50, 0.5);
  const WearRate l = steady_wear_rate(longer.loss_mm3, longer.distance_m);
  EXPECT_TRUE(l.run_in_settled);
  EXPECT_EQ(l.u_run_in_mm3_per_m, 0.0);
  EXPECT_NEAR(l.rate_mm3_per_m, 12.5, l.ci95_half_mm3_per_m);
}

// A bursty series: the steady pass of series() plus, with probability 'burst_chance' per pass,
// a cluster whose loss is exponentially distributed with mean 'burst_mean_mm3'. Its true rate is
// rate + burst_chance burst_mean / dist.
Series bursty(gsl_rng* r, int n, double rate, int run_in, double burst_chance,
              double burst_mean_mm3) {
  Series s = synthetic(r, n, rate, 0.5, run_in, 3.0 * rate * 0.0103);
  for (double& loss : s.loss_mm3) {
    loss = std::max(loss, 0.0);
    if (gsl_rng_uniform(r) < burst_chance)
      loss += gsl_ran_exponential(r, burst_mean_mm3);
  }
  return s;
}

TEST(WearRate, ALateBurstDoesNotMoveTheRunInCut) {
  // An 8-pass run-in, then two bursts of 30 steady passes' loss each at passes 24 and 30, before
  // half the run. On the raw wear MSER cuts after the second burst (31 passes) and reports the
  // steady 12.5 mm^3/m as if no burst had happened.
  Series s = seeded(5, 64, 12.5, 0.2, 8, 0.5);
  const double burst = 30.0 * 12.5 * 0.0103;
  s.loss_mm3[24] += burst;
  s.loss_mm3[30] += burst;
  const WearRate w = steady_wear_rate(s.loss_mm3, s.distance_m);
  std::printf("run-in %zu passes, rate %.2f +- %.2f mm^3/m\n", w.run_in_passes, w.rate_mm3_per_m,
              w.ci95_half_mm3_per_m);
  EXPECT_GE(w.run_in_passes, 8u);
  EXPECT_LE(w.run_in_passes, 12u);
  // Both bursts stay in the rate: 12.5 + 2 x 30 x 12.5 / (64 - cut) = 26-27 mm^3/m.
  const double with_bursts = 12.5 + 2.0 * burst / (0.0103 * double(64 - w.run_in_passes));
  EXPECT_NEAR(w.rate_mm3_per_m, with_bursts, 1.0);
  EXPECT_TRUE(w.run_in_settled);
}

TEST(WearRate, BurstsDoNotBiasTheRateLow) {
  // 72 passes, a 15-pass run-in, a burst in one pass of 20 with a mean of 15 steady passes'
  // loss: the bursts carry 43 % of the wear, as on the suite specimen (31-47 %, docs/g65.md).
  gsl_rng* r = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(r, 17);
  const double rate = 12.5, chance = 0.05, burst_mean = 15.0 * rate * 0.0103;
  const double truth = rate + chance * burst_mean / 0.0103;
  const int trials = 1000;
  double bias = 0.0;
  int covered = 0;
  for (int t = 0; t < trials; ++t) {
    const Series s = bursty(r, 72, rate, 15, chance, burst_mean);
    const WearRate w = steady_wear_rate(s.loss_mm3, s.distance_m);
    bias += (w.rate_mm3_per_m - truth) / truth / trials;
    covered += std::abs(w.rate_mm3_per_m - truth) <= w.ci95_half_mm3_per_m ? 1 : 0;
  }
  gsl_rng_free(r);
  std::printf("true rate %.2f mm^3/m, mean relative bias %+.3f, coverage of the 95 %% interval "
              "%.3f\n",
              truth, bias, double(covered) / trials);
  // MSER on the raw wear (the rule before this one): bias +2.0 %, coverage 0.63; its cut lands
  // after a burst or before one, and the interval it leaves is then too narrow or too wide.
  EXPECT_LT(std::abs(bias), 0.04);
  // With a burst every 20 passes a run of 57 passes after the cut holds about 3, and how many it
  // holds is most of the scatter: a symmetric interval from so few covers less than 95 % of the
  // time (0.76 here). docs/validation.md, "Bursts".
  EXPECT_GT(double(covered) / trials, 0.72);
}

TEST(WearRate, TooFewPassesGiveNoInterval) {
  const WearRate w = steady_wear_rate({1.0, 1.1, 0.9}, {0.01, 0.01, 0.01});
  EXPECT_NEAR(w.rate_mm3_per_m, 100.0, 1e-9);
  EXPECT_TRUE(std::isinf(w.ci95_half_mm3_per_m));
  EXPECT_THROW(steady_wear_rate({1.0}, {0.0}), std::invalid_argument);
  EXPECT_THROW(steady_wear_rate({1.0, 2.0}, {0.01}), std::invalid_argument);
}

TEST(ClaimVerdicts, RankingHoldsFailsOrIsUnresolved) {
  // Well separated in the claimed order: holds.
  EXPECT_EQ(ranking_verdict({{10, 0, 0.5}, {8, 0, 0.5}, {5, 0.3, 0.3}}).verdict, Verdict::holds);
  // Neighbours reversed by 6 standard uncertainties: does not hold.
  const ClaimVerdict rev = ranking_verdict({{10, 0, 0.5}, {14, 0, 0.5}, {5, 0, 0.5}});
  EXPECT_EQ(rev.verdict, Verdict::does_not_hold);
  EXPECT_GT(rev.p_opposite, 0.99);
  // Right order, but one pair inside its uncertainty: unresolved, not "does not hold".
  const ClaimVerdict close = ranking_verdict({{10, 0, 0.5}, {9.8, 0, 0.5}, {5, 0, 0.5}});
  EXPECT_EQ(close.verdict, Verdict::unresolved);
  EXPECT_GT(close.p_claim, 0.4);
  EXPECT_LT(close.p_claim, 0.75);
  // Numerical and statistical parts combine: u_num alone can make a pair unresolved.
  EXPECT_EQ(ranking_verdict({{10, 0, 0.1}, {9, 0, 0.1}}).verdict, Verdict::holds);
  EXPECT_EQ(ranking_verdict({{10, 1.0, 0.1}, {9, 0, 0.1}}).verdict, Verdict::unresolved);
  // Exact ties (nothing wore in either, no scatter) refute a strict order; so does a flat line
  // a rise was claimed for.
  EXPECT_EQ(ranking_verdict({{6.7, 0, 1.6}, {0, 0, 0}, {0, 0, 0}}).verdict, Verdict::does_not_hold);
  EXPECT_EQ(trend_verdict({1, 2, 3}, {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, +1).verdict,
            Verdict::does_not_hold);
  // The probability of two values in order: Phi(1 / sqrt(2)) for a one-sigma gap each.
  EXPECT_NEAR(probability_greater({1, 0, 1}, {0, 0, 1}), 0.76025, 1e-4);
  // The same seed gives the same probability.
  EXPECT_EQ(ranking_verdict({{10, 0, 1}, {9, 0, 1}, {8, 0, 1}}, 3).p_claim,
            ranking_verdict({{10, 0, 1}, {9, 0, 1}, {8, 0, 1}}, 3).p_claim);
}

TEST(ClaimVerdicts, TrendFromTheSlopesUncertainty) {
  const std::vector<double> load{25, 50, 75, 100, 125, 150};
  auto series = [](double slope, double u) {
    std::vector<Uncertain> y;
    for (int i = 0; i < 6; ++i)
      y.push_back({1.0 + slope * i, 0.0, u});
    return y;
  };
  EXPECT_EQ(trend_verdict(load, series(0.5, 0.2), +1).verdict, Verdict::holds);
  EXPECT_EQ(trend_verdict(load, series(0.5, 0.2), -1).verdict, Verdict::does_not_hold);
  EXPECT_EQ(trend_verdict(load, series(0.05, 0.5), +1).verdict, Verdict::unresolved);
  // The slope's standard uncertainty is u / sqrt(sxx), sxx = 625 x 17.5 = 10937.5: the slope
  // 0.002 is 0.4183 of it -> p = Phi(0.4183).
  EXPECT_NEAR(trend_verdict(load, series(0.05, 0.5), +1).p_claim, 0.66215, 1e-4);
}

TEST(ClaimVerdicts, FlatWithinItsToleranceAtNinetyFivePercent) {
  const std::vector<double> speed{1, 5};
  // Change over the range 0.02 / 1.01, far inside 10 %: holds; 0.5 / 1.25 = 40 %: does not.
  EXPECT_EQ(flat_verdict(speed, {{1.0, 0, 0.01}, {1.02, 0, 0.01}}, 0.1).verdict, Verdict::holds);
  EXPECT_EQ(flat_verdict(speed, {{1.0, 0, 0.01}, {1.5, 0, 0.01}}, 0.1).verdict,
            Verdict::does_not_hold);
  EXPECT_EQ(flat_verdict(speed, {{1.0, 0, 0.3}, {1.0, 0, 0.3}}, 0.1).verdict, Verdict::unresolved);
  // Exactly level, each end +-0.05: the change's sd is range x sd(slope) / mean = 4 x 0.05 x
  // sqrt(2) / 4 = 0.0707, so P(|change| <= 0.1) = 2 Phi(sqrt 2) - 1 = erf(1).
  EXPECT_NEAR(flat_verdict(speed, {{1.0, 0, 0.05}, {1.0, 0, 0.05}}, 0.1).p_claim, std::erf(1.0),
              0.01);
  // A change inside the band, but with an uncertainty ten times the band: the probability lies
  // mostly outside it, yet on neither side at 95 %, so the claim is unresolved, not refuted.
  const ClaimVerdict wide = flat_verdict(speed, {{1.0, 0, 1.0}, {1.0, 0, 1.0}}, 0.1);
  EXPECT_LT(wide.p_claim, 0.1);
  EXPECT_EQ(wide.verdict, Verdict::unresolved);
  // The change's sd is about sqrt(2): P(change > 0.1) is a little under one half.
  EXPECT_GT(wide.p_opposite, 0.3);
  EXPECT_LT(wide.p_opposite, 0.5);
  // A large value with a large relative uncertainty beside a small exact one: the ratio is
  // bounded (about 2 (y1 - y0) / (y1 + y0)), so it is refuted only when y1 is clearly above y0.
  // Here y1 = 5 +- 4.8 is below 0.48 (change <= 0.1) with probability Phi(-0.94) = 0.17, so
  // P(change > 0.1) is about 0.8: unresolved (the delta method would call it refuted).
  const ClaimVerdict bounded = flat_verdict(speed, {{0.4, 0, 0}, {5.0, 0, 4.8}}, 0.1);
  EXPECT_EQ(bounded.verdict, Verdict::unresolved);
  EXPECT_GT(bounded.p_opposite, 0.7);
  EXPECT_LT(bounded.p_opposite, 0.9);
  // The numerical uncertainty counts the same as the statistical one.
  EXPECT_NEAR(flat_verdict(speed, {{1.0, 0.05, 0}, {1.0, 0.05, 0}}, 0.1).p_claim, std::erf(1.0),
              0.01);
  // Nothing wore: no relative change to judge.
  const ClaimVerdict none = flat_verdict(speed, {{0, 0, 0}, {0, 0, 0}}, 0.1);
  EXPECT_EQ(none.verdict, Verdict::unresolved);
  EXPECT_EQ(none.p_claim, 0.0);
  EXPECT_THROW(flat_verdict({1, 1}, {{1, 0, 0}, {1, 0, 0}}, 0.1), std::invalid_argument);
  EXPECT_THROW(flat_verdict(speed, {{1, 0, 0}, {1, 0, 0}}, -0.1), std::invalid_argument);
}

TEST(ClaimVerdicts, FlatAgreesWithAnIndependentSampleOfTheRatio) {
  // A rising series: P(|change| <= tol) against a Monte Carlo of the ratio slope x range / mean
  // over draws of the three values with another generator and seed.
  const std::vector<double> speed{1, 3, 5};
  const std::vector<Uncertain> y{{1.0, 0, 0.02}, {1.07, 0, 0.03}, {1.2, 0, 0.02}};
  const double tol = 0.2;
  gsl_rng* r = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(r, 7);
  int inside = 0;
  const int draws = 200000;
  for (int d = 0; d < draws; ++d) {
    double v[3];
    for (int i = 0; i < 3; ++i)
      v[i] = y[std::size_t(i)].value + gsl_ran_gaussian(r, y[std::size_t(i)].u_stat);
    const double slope = (v[2] - v[0]) / 4.0; // least squares on 1, 3, 5
    const double mean = (v[0] + v[1] + v[2]) / 3.0;
    inside += std::abs(slope * 4.0 / mean) <= tol ? 1 : 0;
  }
  gsl_rng_free(r);
  const double p = flat_verdict(speed, y, tol).p_claim;
  EXPECT_GT(p, 0.3); // the case is not degenerate
  EXPECT_LT(p, 0.9);
  EXPECT_NEAR(p, double(inside) / draws, 0.01);
}

TEST(ClaimVerdicts, LinearWhenTheCurvatureIsWithinItsTolerance) {
  const std::vector<double> load{45, 65, 85, 105, 130};
  auto series = [&](double sag, double u) {
    // 1 + 0.01 (x - 45) plus a parabola that is 0 at both ends and 'sag' at mid-range.
    std::vector<Uncertain> y;
    for (double x : load) {
      const double t = (x - 87.5) / 42.5;
      y.push_back({1.0 + 0.01 * (x - 45) + sag * (1.0 - t * t), 0.0, u});
    }
    return y;
  };
  EXPECT_EQ(linear_verdict(load, series(0.0, 0.01), 0.1).verdict, Verdict::holds);
  EXPECT_EQ(linear_verdict(load, series(0.8, 0.01), 0.1).verdict, Verdict::does_not_hold);
  EXPECT_EQ(linear_verdict(load, series(0.0, 0.5), 0.1).verdict, Verdict::unresolved);
  // Three points at -1, 0, 1 (in units of the half-range), all 1 +- 0.05: the t^2 coefficient
  // is (y0 + y2) / 2 - y1, its sd sqrt(1.5) x 0.05, so P(|sag| <= 0.1) = 2 Phi(0.1 / that) - 1.
  const std::vector<Uncertain> level{{1, 0, 0.05}, {1, 0, 0.05}, {1, 0, 0.05}};
  EXPECT_NEAR(linear_verdict({1, 2, 3}, level, 0.1).p_claim,
              2.0 * 0.5 * std::erfc(-0.1 / (std::sqrt(1.5) * 0.05) / std::sqrt(2.0)) - 1.0, 0.01);
  // The sag is exact: y = t^2 on five uneven points has coefficient 1 -> 1 / mean.
  const std::vector<double> uneven{-1, -0.5, 0.1, 0.7, 1};
  std::vector<Uncertain> square;
  double mean = 0.0;
  for (double t : uneven) {
    square.push_back({2.0 + t + t * t, 0, 0});
    mean += (2.0 + t + t * t) / 5.0;
  }
  EXPECT_EQ(linear_verdict(uneven, square, 1.0 / mean + 1e-9).verdict, Verdict::holds);
  EXPECT_EQ(linear_verdict(uneven, square, 1.0 / mean - 1e-9).verdict, Verdict::does_not_hold);
  EXPECT_THROW(linear_verdict({1, 2}, {{1, 0, 0}, {1, 0, 0}}, 0.1), std::invalid_argument);
  EXPECT_THROW(linear_verdict({1, 1, 2}, level, 0.1), std::invalid_argument);
}

TEST(ClaimVerdicts, ConvergesWhenTheLastRefinementIsWithinTolerance) {
  // dt factors 0.25, 0.5, 1 (finest first): the last halving changes 1.00 -> 1.03.
  EXPECT_EQ(converges_verdict({{1.0, 0, 0.005}, {1.03, 0, 0.005}, {1.4, 0, 0.005}}, 0.1).verdict,
            Verdict::holds);
  EXPECT_EQ(converges_verdict({{1.0, 0, 0.005}, {1.3, 0, 0.005}, {1.4, 0, 0.005}}, 0.1).verdict,
            Verdict::does_not_hold);
  EXPECT_EQ(converges_verdict({{1.0, 0, 0.2}, {1.03, 0, 0.2}}, 0.1).verdict, Verdict::unresolved);
  // Equal values, u on the second only: the change is (y1 - y0) / y0 with sd u / y0 -> P(|change|
  // <= 0.1) = 2 Phi(0.1 / 0.05) - 1 = erf(sqrt 2).
  EXPECT_NEAR(converges_verdict({{2.0, 0, 0}, {2.0, 0, 0.1}}, 0.1).p_claim,
              std::erf(std::sqrt(2.0)), 0.01);
  EXPECT_EQ(converges_verdict({{0, 0, 0}, {0, 0, 0}}, 0.1).verdict, Verdict::unresolved);
  EXPECT_THROW(converges_verdict({{1, 0, 0}}, 0.1), std::invalid_argument);
}

TEST(ClaimVerdicts, InteriorMaximum) {
  EXPECT_EQ(interior_maximum_verdict({{1, 0, 0.1}, {3, 0, 0.1}, {2, 0, 0.1}}).verdict,
            Verdict::holds);
  EXPECT_EQ(interior_maximum_verdict({{1, 0, 0.1}, {2, 0, 0.1}, {3, 0, 0.1}}).verdict,
            Verdict::does_not_hold);
  EXPECT_EQ(interior_maximum_verdict({{1, 0, 0.5}, {3, 0, 0.5}, {2.9, 0, 0.5}}).verdict,
            Verdict::unresolved);
}

} // namespace
} // namespace msdm::validation
