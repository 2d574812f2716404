#pragma once
// Noise statistics of a static sensor (thesis app. F, "Measurement Journal: GPS"): per-axis
// sample mean and variance with chi-square intervals for the standard deviation, circular
// statistics of a heading, and histograms with the fitted normal. Pure numerics on spans of
// doubles; the geodesy (geodetic -> metres) is the caller's (apps/asvnav/gnss_static.cpp).
#include <cstddef>
#include <span>
#include <vector>

namespace asvnav::analysis {

/// Sample statistics of one axis.
struct AxisStats {
  std::size_t n = 0;
  double mean = 0.0;
  double variance = 0.0; ///< unbiased, sum (x - mean)^2 / (n - 1)
  double sd = 0.0;
  /// Chi-square interval of sd at the requested confidence, for independent normal samples:
  /// sd sqrt((n-1) / chi2_{1-p}(n-1)) .. sd sqrt((n-1) / chi2_{p}(n-1)), p = (1 - conf) / 2.
  double sd_lo = 0.0;
  double sd_hi = 0.0;
  double stderr_iid = 0.0; ///< sd / sqrt(n): the mean's standard error for white noise
  double min = 0.0;
  double max = 0.0;
};

/// Throws UsageError for fewer than 2 samples, DomainError for a non-finite value or a
/// confidence outside (0, 1).
AxisStats axis_stats(std::span<const double> x, double confidence = 0.95);

/// Circular statistics of angles [rad] (Mardia and Jupp, "Directional Statistics", 2000,
/// sec. 2.3-2.4).
struct CircularStats {
  std::size_t n = 0;
  double mean_rad = 0.0;          ///< atan2(sum sin, sum cos), in [0, 2 pi)
  double resultant_length = 0.0;  ///< R = |mean of unit vectors|, in [0, 1]
  double circular_variance = 0.0; ///< 1 - R
  double circular_sd_rad = 0.0;   ///< sqrt(-2 ln R)
  /// Sample standard deviation of the deviations wrapped to (-pi, pi] about mean_rad,
  /// sqrt(sum d^2 / (n - 1)): the sigma of an additive-noise model, as a filter uses it.
  /// Equal to circular_sd_rad to first order when the spread is small.
  double sd_rad = 0.0;
  double sd_lo_rad = 0.0; ///< chi-square interval of sd_rad, as AxisStats
  double sd_hi_rad = 0.0;
  double max_abs_deviation_rad = 0.0;
};

/// Throws UsageError for fewer than 2 angles, DomainError for non-finite angles or when the
/// mean direction is undefined (R < 1e-12: the angles cancel out).
CircularStats circular_stats(std::span<const double> angles_rad, double confidence = 0.95);

/// Deviation of each angle from `mean_rad`, wrapped to (-pi, pi].
std::vector<double> wrapped_deviations(std::span<const double> angles_rad, double mean_rad);

/// Equal-width histogram over [min, max] with the count a normal of the sample's mean and
/// variance predicts in each bin.
struct Histogram {
  std::vector<double> lo; ///< lower bin edges
  std::vector<double> hi; ///< upper bin edges
  std::vector<std::size_t> count;
  std::vector<double> normal_count;
};

/// bins = 0: sqrt(n) bins, clamped to [5, 80]. A constant series v is binned over
/// [v - 0.5, v + 0.5]. Throws as axis_stats.
Histogram histogram(std::span<const double> x, std::size_t bins = 0);

} // namespace asvnav::analysis
