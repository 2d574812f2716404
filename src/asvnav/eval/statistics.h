#pragma once
// Error statistics over Monte Carlo runs (thesis 5.6.2): per-epoch ensemble mean and 1/3 sigma
// envelopes, pooled RMSE and percentiles of the absolute error after convergence, and the
// chi-square consistency of averaged NEES/NIS (Bar-Shalom, Li, Kirubarajan, 2001, 5.4).
#include <cstddef>
#include <map>
#include <utility>
#include <vector>

namespace asvnav::eval {

/// p-quantile (0 <= p <= 1) by linear interpolation between order statistics (Hyndman and
/// Fan type 7, the default of numpy and R): h = (n - 1) p, x_(floor h) + frac(h) (x_(floor h + 1)
/// - x_(floor h)). Takes the values by copy; throws DomainError if empty or p outside [0, 1].
double percentile(std::vector<double> values, double p);
/// Several quantiles with one sort.
std::vector<double> percentiles(std::vector<double> values, const std::vector<double>& ps);
/// sqrt(mean(e^2)); 0 for an empty vector.
double rmse(const std::vector<double>& e);

/// Per-epoch statistics of `channels` error channels over runs, accumulated run by run with
/// Welford's update (deterministic for a fixed run order). Optionally also the filter's own
/// predicted sigma per epoch, averaged over runs as an RMS so that it is comparable with the
/// empirical standard deviation.
class Ensemble {
public:
  Ensemble(std::size_t epochs, std::size_t channels);
  /// One run: err[k * channels + c] for epoch k and channel c; `sigma` (same layout) may be
  /// null. A NaN error marks "no value" at that epoch (e.g. before the first estimate).
  void add_run(const double* err, const double* sigma = nullptr);

  std::size_t epochs() const { return epochs_; }
  std::size_t channels() const { return channels_; }
  /// Number of runs with a value at (k, c).
  std::size_t count(std::size_t k, std::size_t c) const { return n_[idx(k, c)]; }
  double mean(std::size_t k, std::size_t c) const { return mean_[idx(k, c)]; }
  /// Sample standard deviation over runs (n - 1 in the denominator; 0 if n < 2).
  double stddev(std::size_t k, std::size_t c) const;
  /// sqrt of the mean of e^2 over runs.
  double rms(std::size_t k, std::size_t c) const;
  /// sqrt of the mean over runs of the filter's predicted variance (NaN if never given).
  double predicted_sigma(std::size_t k, std::size_t c) const;

private:
  std::size_t idx(std::size_t k, std::size_t c) const { return k * channels_ + c; }
  std::size_t epochs_, channels_;
  std::vector<std::size_t> n_, ns_;
  std::vector<double> mean_, m2_, sq_, var_pred_;
};

/// Pooled summary of one channel's errors after the convergence time, over all runs.
struct ErrorSummary {
  std::size_t samples = 0;
  double mean = 0.0;    ///< mean error (bias)
  double stddev = 0.0;  ///< empirical standard deviation of the error
  double rmse = 0.0;    ///< sqrt(mean e^2)
  double abs_p95 = 0.0; ///< 95th percentile of |e|
  double abs_p99 = 0.0; ///< 99th percentile of |e|
  double abs_max = 0.0;
  double predicted_sigma = 0.0; ///< RMS of the filter's predicted sigma (NaN if none)
  /// rmse / predicted_sigma: 1 for a consistent filter, below 1 when its covariance is
  /// conservative, above when it is overconfident (NaN without a predicted sigma).
  double sigma_ratio = 0.0;
};
/// Summary of errors `e` (NaN entries skipped) and predicted variances `var_pred` (may be
/// empty).
ErrorSummary summarize_errors(const std::vector<double>& e, const std::vector<double>& var_pred);

/// Two-sided interval for the average of `count` independent chi-square(dim) variables:
/// [chi2_{(1-c)/2}(count dim), chi2_{(1+c)/2}(count dim)] / count.
struct ChiSquareBounds {
  double lo = 0.0;
  double hi = 0.0;
};
ChiSquareBounds average_chi_square_bounds(std::size_t count, int dim, double confidence = 0.95);

/// NEES or NIS of dimension `dim` averaged per epoch bin over runs (and over the samples
/// that fall into the bin), with the chi-square bounds of that average.
class ConsistencySeries {
public:
  ConsistencySeries(std::size_t epochs, int dim);
  /// One NEES/NIS value in epoch bin k (non-finite values are ignored and counted).
  void add(std::size_t k, double value);
  /// `count` values with sum `sum` in bin k (e.g. the NIS of every update in that bin).
  void add_sum(std::size_t k, double sum, std::size_t count);
  /// Adds the bins of another series (same size) bin by bin.
  void merge(const ConsistencySeries& other);

  std::size_t epochs() const { return sum_.size(); }
  int dim() const { return dim_; }
  std::size_t count(std::size_t k) const { return n_[k]; }
  /// Average in bin k (NaN if empty).
  double mean(std::size_t k) const;
  ChiSquareBounds bounds(std::size_t k, double confidence = 0.95) const;
  /// Fraction of non-empty bins k >= first whose average lies inside its bounds.
  double fraction_inside(std::size_t first = 0, double confidence = 0.95) const;
  /// Average over every sample in bins k >= first.
  double overall_mean(std::size_t first = 0) const;
  std::size_t rejected() const { return rejected_; }

private:
  int dim_;
  std::vector<double> sum_;
  std::vector<std::size_t> n_;
  std::size_t rejected_ = 0;
  mutable std::map<std::pair<std::size_t, double>, ChiSquareBounds> cache_;
};

} // namespace asvnav::eval
