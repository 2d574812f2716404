// Percentiles, ensemble envelopes and chi-square bounds against known distributions.
#include <gtest/gtest.h>

#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "asvnav/core/error.h"
#include "asvnav/core/random.h"
#include "asvnav/eval/statistics.h"

using namespace asvnav;
using namespace asvnav::eval;

TEST(Percentile, Type7ByHand) {
  const std::vector<double> v{5, 1, 4, 2, 3};
  EXPECT_DOUBLE_EQ(percentile(v, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(percentile(v, 0.95), 4.8); // h = 4 * 0.95 = 3.8 -> 4 + 0.8 * (5 - 4)
  EXPECT_DOUBLE_EQ(percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(v, 1.0), 5.0);
  EXPECT_DOUBLE_EQ(percentile({7.0}, 0.99), 7.0);
  EXPECT_THROW(percentile({}, 0.5), DomainError);
  EXPECT_THROW(percentile(v, 1.5), DomainError);
}

TEST(Percentile, SelectionEqualsFullSort) {
  // percentiles() selects only the order statistics it needs; the values must be those of the
  // type-7 formula on the fully sorted set, with ties and every p from 0 to 1.
  core::RandomStream rng(77);
  for (const std::size_t n : {1u, 2u, 3u, 10u, 101u, 1000u}) {
    std::vector<double> v(n);
    for (auto& x : v)
      x = std::round(rng.normal() * 4.0) / 4.0; // many ties
    std::vector<double> s = v;
    std::sort(s.begin(), s.end());
    const std::vector<double> ps = {0.0, 0.01, 0.5, 0.95, 0.99, 0.999, 1.0};
    const auto q = percentiles(v, ps);
    for (std::size_t j = 0; j < ps.size(); ++j) {
      const double h = static_cast<double>(n - 1) * ps[j];
      const auto i = static_cast<std::size_t>(std::floor(h));
      const double want =
          i + 1 >= n ? s.back() : s[i] + (h - static_cast<double>(i)) * (s[i + 1] - s[i]);
      EXPECT_EQ(q[j], want) << "n " << n << " p " << ps[j];
    }
  }
}

TEST(Percentile, AbsoluteNormalQuantiles) {
  // |e| with e ~ N(0, 1): the p-quantile is z_{(1+p)/2}. Tolerance: four order-statistic
  // standard errors sqrt(p (1 - p) / n) / f(q), f the half-normal density.
  core::RandomStream rng(11, 0);
  const std::size_t n = 100000;
  std::vector<double> a(n);
  for (auto& v : a)
    v = std::abs(rng.normal());
  const boost::math::normal_distribution<double> N01;
  for (double p : {0.5, 0.95, 0.99}) {
    const double q = boost::math::quantile(N01, 0.5 * (1 + p));
    const double f = 2 * boost::math::pdf(N01, q);
    const double se = std::sqrt(p * (1 - p) / n) / f;
    EXPECT_NEAR(percentile(a, p), q, 4 * se) << "p = " << p;
  }
}

TEST(Percentile, DiscriminatesWrongQuantile) {
  // The same test must reject a distribution with 10 % larger sigma (so it can fail).
  core::RandomStream rng(12, 0);
  const std::size_t n = 100000;
  std::vector<double> a(n);
  for (auto& v : a)
    v = std::abs(1.1 * rng.normal());
  const double q = 1.959963985, se = std::sqrt(0.95 * 0.05 / n) / (2 * 0.0584409443);
  EXPECT_GT(std::abs(percentile(a, 0.95) - q), 4 * se);
}

TEST(Ensemble, EnvelopesOfKnownDistribution) {
  // Epoch k has errors ~ N(mu_k, sigma_k^2); over N runs the mean is within z sigma/sqrt(N)
  // and the sample sigma within z sigma/sqrt(2 (N - 1)) (large-N standard errors). z = 4.5
  // keeps the family-wise false-alarm rate of the 160 checks below 1e-3 (Bonferroni).
  const std::size_t K = 20, C = 2, N = 2000;
  const double z = 4.5;
  Ensemble ens(K, C);
  core::RandomStream rng(3, 0);
  std::vector<double> e(K * C), s(K * C);
  auto mu = [](std::size_t k, std::size_t c) { return 0.1 * k - 0.5 * c; };
  auto sg = [](std::size_t k, std::size_t c) { return 0.2 + 0.05 * k + c; };
  for (std::size_t r = 0; r < N; ++r) {
    for (std::size_t k = 0; k < K; ++k)
      for (std::size_t c = 0; c < C; ++c) {
        e[k * C + c] = rng.normal(mu(k, c), sg(k, c));
        s[k * C + c] = sg(k, c);
      }
    ens.add_run(e.data(), s.data());
  }
  for (std::size_t k = 0; k < K; ++k)
    for (std::size_t c = 0; c < C; ++c) {
      EXPECT_EQ(ens.count(k, c), N);
      EXPECT_NEAR(ens.mean(k, c), mu(k, c), z * sg(k, c) / std::sqrt(double(N)));
      EXPECT_NEAR(ens.stddev(k, c), sg(k, c), z * sg(k, c) / std::sqrt(2.0 * (N - 1)));
      EXPECT_NEAR(ens.predicted_sigma(k, c), sg(k, c), 1e-12);
      const double rms_true = std::sqrt(mu(k, c) * mu(k, c) + sg(k, c) * sg(k, c));
      // SE of the RMS: sqrt(var(e^2)) / (2 rms sqrt(N)), var(e^2) = 2 s^4 + 4 mu^2 s^2.
      const double m = mu(k, c), v = sg(k, c) * sg(k, c);
      const double se_rms =
          std::sqrt(2 * v * v + 4 * m * m * v) / (2 * rms_true * std::sqrt(double(N)));
      EXPECT_NEAR(ens.rms(k, c), rms_true, z * se_rms);
    }
}

TEST(Ensemble, NaNMeansNoValue) {
  Ensemble ens(1, 1);
  const double a = 1.0, b = std::nan(""), c = 3.0;
  ens.add_run(&a);
  ens.add_run(&b);
  ens.add_run(&c);
  EXPECT_EQ(ens.count(0, 0), 2u);
  EXPECT_DOUBLE_EQ(ens.mean(0, 0), 2.0);
  EXPECT_DOUBLE_EQ(ens.stddev(0, 0), std::sqrt(2.0));
  EXPECT_TRUE(std::isnan(ens.predicted_sigma(0, 0)));
}

TEST(Summary, ByHand) {
  const auto s = summarize_errors({-1.0, 2.0, -3.0, 4.0, std::nan("")}, {1.0, 9.0});
  EXPECT_EQ(s.samples, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 0.5);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(30.0 / 4));
  EXPECT_DOUBLE_EQ(s.abs_max, 4.0);
  EXPECT_DOUBLE_EQ(s.abs_p95, 3.85); // |e| sorted 1 2 3 4, h = 2.85
  EXPECT_DOUBLE_EQ(s.predicted_sigma, std::sqrt(5.0));
  EXPECT_DOUBLE_EQ(s.sigma_ratio, std::sqrt(7.5 / 5.0));
  EXPECT_TRUE(std::isnan(summarize_errors({1.0, 2.0}, {}).sigma_ratio));
  // Sample standard deviation of -1, 2, -3, 4: mean 0.5, sum of squares of deviations 29.
  EXPECT_NEAR(s.stddev, std::sqrt(29.0 / 3), 1e-12);
}

TEST(ChiSquare, BoundsMatchTables) {
  // Textbook chi-square quantiles (e.g. NIST/SEMATECH e-Handbook table 1.3.6.7.4).
  auto b1 = average_chi_square_bounds(1, 1);
  EXPECT_NEAR(b1.lo, 0.000982, 1e-6);
  EXPECT_NEAR(b1.hi, 5.024, 1e-3);
  auto b10 = average_chi_square_bounds(1, 10);
  EXPECT_NEAR(b10.lo, 3.247, 1e-3);
  EXPECT_NEAR(b10.hi, 20.483, 1e-3);
  // N = 200 runs, 3-D NEES: chi2(600) quantiles / 200 (scipy 1.10: 2.67009, 3.34885).
  auto b = average_chi_square_bounds(200, 3);
  EXPECT_NEAR(b.lo, 2.67009, 1e-5);
  EXPECT_NEAR(b.hi, 3.34885, 1e-5);
}

TEST(Consistency, ChiSquareSamplesLieInsideAbout95Percent) {
  // Averages of N = 50 chi2(3) draws per bin: ~95 % of 400 bins inside; with binomial SE
  // sqrt(0.95 * 0.05 / 400) = 0.011 the fraction is within 0.95 +- 0.045.
  const std::size_t K = 400, N = 50;
  ConsistencySeries cs(K, 3);
  core::RandomStream rng(5, 0);
  for (std::size_t r = 0; r < N; ++r)
    for (std::size_t k = 0; k < K; ++k) {
      double v = 0;
      for (int d = 0; d < 3; ++d)
        v += std::pow(rng.normal(), 2);
      cs.add(k, v);
    }
  EXPECT_NEAR(cs.fraction_inside(), 0.95, 0.045);
  EXPECT_NEAR(cs.overall_mean(), 3.0, 4 * std::sqrt(6.0 / (K * N)));
  // An overconfident filter (NEES 1.5 times too large) falls outside almost everywhere.
  ConsistencySeries bad(K, 3);
  core::RandomStream rng2(6, 0);
  for (std::size_t r = 0; r < N; ++r)
    for (std::size_t k = 0; k < K; ++k) {
      double v = 0;
      for (int d = 0; d < 3; ++d)
        v += std::pow(rng2.normal(), 2);
      bad.add(k, 1.5 * v);
    }
  EXPECT_LT(bad.fraction_inside(), 0.2);
  bad.add(0, std::nan(""));
  EXPECT_EQ(bad.rejected(), 1u);
}
