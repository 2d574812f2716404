// analysis/static_noise: per-axis statistics with chi-square intervals, circular heading
// statistics (wrap at 0/360), histograms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>
#include <vector>

#include "asvnav/analysis/static_noise.h"
#include "asvnav/core/error.h"
#include "asvnav/core/random.h"
#include "asvnav/core/units.h"

using namespace asvnav;
using namespace asvnav::analysis;

namespace {
double wrapped_diff(double a, double b) {
  return std::remainder(a - b, 2.0 * std::numbers::pi);
}
} // namespace

TEST(AxisStats, MomentsAndChiSquareIntervalAgainstTables) {
  const std::vector<double> x = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  const auto s = axis_stats(x, 0.95);
  EXPECT_EQ(s.n, 10u);
  EXPECT_DOUBLE_EQ(s.mean, 5.5);
  EXPECT_NEAR(s.variance, 55.0 / 6.0, 1e-12);
  // chi-square quantiles for 9 dof (NIST/SEMATECH e-Handbook table 1.3.6.7.4):
  // chi2_0.975 = 19.023, chi2_0.025 = 2.700.
  EXPECT_NEAR(s.sd_lo, s.sd * std::sqrt(9.0 / 19.023), 1e-3 * s.sd);
  EXPECT_NEAR(s.sd_hi, s.sd * std::sqrt(9.0 / 2.700), 1e-3 * s.sd);
  EXPECT_NEAR(s.stderr_iid, s.sd / std::sqrt(10.0), 1e-15);
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 10.0);
}

TEST(AxisStats, BadInput) {
  EXPECT_THROW(axis_stats(std::vector<double>{1.0}), UsageError);
  EXPECT_THROW(axis_stats(std::vector<double>{1.0, NAN, 2.0}), DomainError);
  EXPECT_THROW(axis_stats(std::vector<double>{1.0, 2.0}, 1.0), DomainError);
}

TEST(CircularStats, MeanOf359And1IsZero) {
  const std::vector<double> a = {359.0 * kDegToRad, 1.0 * kDegToRad};
  const auto s = circular_stats(a);
  EXPECT_NEAR(wrapped_diff(s.mean_rad, 0.0), 0.0, 1e-12);
  EXPECT_GE(s.mean_rad, 0.0);
  EXPECT_LT(s.mean_rad, 2.0 * std::numbers::pi);
  // deviations -1 and +1 deg: sd = sqrt(2 / 1) deg
  EXPECT_NEAR(s.sd_rad, std::sqrt(2.0) * kDegToRad, 1e-12);
  EXPECT_NEAR(s.resultant_length, std::cos(1.0 * kDegToRad), 1e-12);
  EXPECT_NEAR(s.max_abs_deviation_rad, 1.0 * kDegToRad, 1e-12);
  const auto d = wrapped_deviations(a, s.mean_rad);
  EXPECT_NEAR(d[0], -1.0 * kDegToRad, 1e-12);
  EXPECT_NEAR(d[1], 1.0 * kDegToRad, 1e-12);
  // The same angles given as -1 and 361 deg.
  const auto s2 = circular_stats(std::vector<double>{-1.0 * kDegToRad, 361.0 * kDegToRad});
  EXPECT_NEAR(wrapped_diff(s2.mean_rad, 0.0), 0.0, 1e-12);
  EXPECT_NEAR(circular_stats(std::vector<double>{350 * kDegToRad, 10 * kDegToRad, 0.0}).mean_rad,
              0.0, 1e-12);
  EXPECT_NEAR(circular_stats(std::vector<double>{179 * kDegToRad, -179 * kDegToRad}).mean_rad,
              std::numbers::pi, 1e-12);
}

TEST(CircularStats, UndefinedMeanAndBadInput) {
  EXPECT_THROW(circular_stats(std::vector<double>{0.0, std::numbers::pi}), DomainError);
  EXPECT_THROW(circular_stats(std::vector<double>{0.0}), UsageError);
  EXPECT_THROW(circular_stats(std::vector<double>{0.0, INFINITY}), DomainError);
}

TEST(CircularStats, SeededSmallSpreadAroundNorth) {
  // Heading 359.98 deg with sigma 0.05 deg: about half of the samples wrap past 360.
  core::RandomStream rs(2024);
  const double mu = 359.98 * kDegToRad, sigma = 0.05 * kDegToRad;
  const std::size_t n = 5000;
  std::vector<double> a(n);
  for (auto& v : a)
    v = std::fmod(mu + sigma * rs.normal() + 2.0 * std::numbers::pi, 2.0 * std::numbers::pi);
  const auto s = circular_stats(a, 0.999);
  // mean within 3.29 standard errors (99.9 %)
  EXPECT_LT(std::abs(wrapped_diff(s.mean_rad, mu)), 3.29 * sigma / std::sqrt(double(n)));
  // the true sigma inside the 99.9 % chi-square interval
  EXPECT_LT(s.sd_lo_rad, sigma);
  EXPECT_GT(s.sd_hi_rad, sigma);
  // For a wrapped normal R = exp(-sigma^2 / 2), so the circular sd estimates sigma too; to
  // first order in sigma^2 it equals the sample sd.
  EXPECT_NEAR(s.circular_sd_rad, s.sd_rad, 1e-3 * s.sd_rad);
}

TEST(CircularStats, WideSpreadCircularSdEstimatesWrappedNormalSigma) {
  core::RandomStream rs(7);
  const double sigma = 1.0;
  const std::size_t n = 20000;
  std::vector<double> a(n);
  for (auto& v : a)
    v = 2.0 + sigma * rs.normal();
  const auto s = circular_stats(a);
  const double R = std::exp(-0.5 * sigma * sigma);
  // R-hat ~ mean of cos(theta - mu): var = (1 + e^{-2 sigma^2}) / 2 - e^{-sigma^2}.
  const double var_cos = 0.5 * (1.0 + std::exp(-2.0 * sigma * sigma)) - R * R;
  EXPECT_NEAR(s.resultant_length, R, 4.0 * std::sqrt(var_cos / double(n)));
  EXPECT_NEAR(s.circular_variance, 1.0 - s.resultant_length, 1e-15);
  // wrapping shortens the deviations: the linear sd is below sigma, the circular one is not
  EXPECT_LT(s.sd_rad, sigma);
}

TEST(Histogram, CountsAndNormalExpectation) {
  core::RandomStream rs(3);
  std::vector<double> x(2500);
  for (auto& v : x)
    v = 1.0 + 0.1 * rs.normal();
  const auto h = histogram(x);
  ASSERT_EQ(h.count.size(), 50u); // sqrt(2500)
  EXPECT_EQ(std::accumulate(h.count.begin(), h.count.end(), std::size_t{0}), x.size());
  const double expected = std::accumulate(h.normal_count.begin(), h.normal_count.end(), 0.0);
  EXPECT_GT(expected, 0.99 * double(x.size())); // [min, max] of 2500 normals holds > 99 %
  EXPECT_LE(expected, double(x.size()));
  EXPECT_DOUBLE_EQ(h.lo.front(), *std::min_element(x.begin(), x.end()));
  const auto c = histogram(std::vector<double>{2.0, 2.0, 2.0}, 4);
  EXPECT_DOUBLE_EQ(c.lo.front(), 1.5);
  EXPECT_DOUBLE_EQ(c.hi.back(), 2.5);
}
