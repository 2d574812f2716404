#pragma once
// Whiteness and normality tests of a noise sequence (thesis app. E): sample autocorrelation
// with the white-noise 95 % bound, Ljung-Box and Box-Pierce portmanteau tests, Jarque-Bera,
// skewness and kurtosis. Reusable on filter residuals (Monte Carlo consistency checks).
// Definitions follow R (stats::acf, stats::Box.test, tseries::jarque.bera.test); see
// docs/analysis.md.
#include <cstddef>
#include <span>
#include <vector>

namespace asvnav::analysis {

/// Biased, demeaned sample autocorrelation r_1 .. r_max_lag (R's stats::acf):
/// r_k = sum_{t=1}^{n-k} (x_t - m)(x_{t+k} - m) / sum_t (x_t - m)^2. Throws DomainError if
/// n < 2, max_lag >= n, the series is constant, or a value is not finite.
std::vector<double> autocorrelation(std::span<const double> x, std::size_t max_lag);

/// The white-noise 95 % bound of the autocorrelation, qnorm(0.975) / sqrt(n).
double acf_white_bound(std::size_t n, double level = 0.95);

struct PortmanteauResult {
  std::size_t lag = 0;
  double q = 0.0;  ///< statistic
  double df = 0.0; ///< degrees of freedom: lag - fitdf
  double p = 0.0;  ///< upper-tail chi-square probability
};

/// Ljung-Box Q = n (n + 2) sum_{k=1}^{h} r_k^2 / (n - k), chi-square with h - fitdf df.
PortmanteauResult ljung_box(std::span<const double> acf, std::size_t n, std::size_t lag,
                            std::size_t fitdf = 0);
/// Box-Pierce Q = n sum_{k=1}^{h} r_k^2.
PortmanteauResult box_pierce(std::span<const double> acf, std::size_t n, std::size_t lag,
                             std::size_t fitdf = 0);

struct Moments {
  std::size_t n = 0;
  double mean = 0.0;
  double variance = 0.0; ///< unbiased (n - 1)
  double skewness = 0.0; ///< biased: m3 / m2^1.5
  double kurtosis = 0.0; ///< biased, not excess: m4 / m2^2 (3 for a normal distribution)
};
Moments moments(std::span<const double> x);

struct JarqueBeraResult {
  double statistic = 0.0; ///< n/6 (S^2 + (K - 3)^2 / 4)
  double p = 0.0;         ///< chi-square, 2 df
};
JarqueBeraResult jarque_bera(const Moments& mo);

/// Everything above for one series.
struct WhitenessReport {
  std::size_t n = 0;
  std::vector<double> acf; ///< lags 1 .. max_lag
  double acf_bound = 0.0;
  std::vector<PortmanteauResult> ljung_box, box_pierce;
  Moments moments;
  JarqueBeraResult jarque_bera;
  /// Share of the lags 1 .. max_lag whose |r_k| exceeds the bound (about 5 % for white noise).
  double acf_outside_fraction = 0.0;
};

/// Computes the report; max_lag = max(lags, acf_lags). Throws DomainError (see
/// autocorrelation) or UsageError if a lag is 0 or not below n.
WhitenessReport whiteness(std::span<const double> x, const std::vector<std::size_t>& lags,
                          std::size_t acf_lags);

/// Every n-th sample (x_0, x_n, ...).
std::vector<double> decimate(std::span<const double> x, std::size_t factor);
/// Means of consecutive blocks of `factor` samples (an incomplete last block is dropped).
std::vector<double> block_average(std::span<const double> x, std::size_t factor);

/// One point of a normal probability plot: an order statistic of the sample and the standard
/// normal quantile of its plotting position.
struct NormalProbabilityPoint {
  double normal_quantile = 0.0;
  double sample_quantile = 0.0;
};
/// At most `max_points` order statistics x_(r) of x (evenly spaced ranks r, the first and the
/// last included), each with the normal quantile of Blom's plotting position
/// (r + 1 - 3/8) / (n + 1/4). Empty for empty x.
std::vector<NormalProbabilityPoint> normal_probability_points(std::span<const double> x,
                                                              std::size_t max_points = 2000);

/// Upper-tail chi-square probability P(X > q), X ~ chi2(df) (Boost.Math).
double chi2_sf(double q, double df);

} // namespace asvnav::analysis
