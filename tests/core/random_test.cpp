#include "asvnav/core/random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

using asvnav::core::RandomStream;

TEST(Random, SameSeedSameStream) {
  RandomStream a(42, 7), b(42, 7), c(42, 8);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    differs |= x != c.next_u64();
  }
  EXPECT_TRUE(differs);
}

TEST(Random, NormalMomentsWithinStandardErrors) {
  RandomStream rng(123);
  const int n = 200000;
  double s1 = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal();
    s1 += x;
    s2 += x * x;
  }
  const double mean = s1 / n, var = s2 / n - mean * mean;
  // 4 standard errors: mean SE = 1/sqrt(n); variance SE = sqrt(2/n).
  EXPECT_LT(std::abs(mean), 4.0 / std::sqrt(n));
  EXPECT_LT(std::abs(var - 1.0), 4.0 * std::sqrt(2.0 / n));
}

TEST(Random, UniformInRange) {
  RandomStream rng(5);
  double s = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    s += u;
  }
  EXPECT_LT(std::abs(s / n - 0.5), 4.0 * std::sqrt(1.0 / 12.0 / n));
}

namespace {
// Upper quantile of chi-square with k degrees of freedom (Wilson and Hilferty 1931), z the
// standard normal quantile of the same probability.
double chi2_quantile(double k, double z) {
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}
double normal_cdf(double x) {
  return 0.5 * std::erfc(-x / std::sqrt(2.0));
}
} // namespace

// The sampler's distribution (the ziggurat's layers, wedges and tail): 128 bins of equal
// probability under N(0, 1), a chi-square goodness-of-fit test per seed at the 0.999 quantile,
// and the counts beyond the ziggurat's base layer (|x| > 3.654) and far in the tail
// (|x| > 4.5) within 3.29 binomial standard deviations (two-sided 0.999).
TEST(Random, NormalDistributionPassesChiSquareAndTailCounts) {
  constexpr int kBins = 128, kN = 2000000;
  const double bound = chi2_quantile(kBins - 1, 3.0902);
  const double r = 3.6541528853610088, far = 4.5;
  long long beyond_r = 0, beyond_far = 0, n = 0;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    RandomStream rng(seed, 11);
    std::vector<long long> count(kBins, 0);
    for (int i = 0; i < kN; ++i) {
      const double x = rng.normal();
      ASSERT_TRUE(std::isfinite(x));
      const int b = std::min(kBins - 1, static_cast<int>(kBins * normal_cdf(x)));
      ++count[static_cast<std::size_t>(b)];
      beyond_r += std::abs(x) > r;
      beyond_far += std::abs(x) > far;
    }
    n += kN;
    const double e = static_cast<double>(kN) / kBins;
    double chi2 = 0.0;
    for (long long c : count)
      chi2 += (static_cast<double>(c) - e) * (static_cast<double>(c) - e) / e;
    EXPECT_LT(chi2, bound) << "seed " << seed;
  }
  for (const auto& [x, k] : {std::pair{r, beyond_r}, std::pair{far, beyond_far}}) {
    const double p = 2.0 * normal_cdf(-x), mean = static_cast<double>(n) * p;
    EXPECT_NEAR(static_cast<double>(k), mean, 3.29 * std::sqrt(mean * (1.0 - p))) << "|x| > " << x;
  }
}
