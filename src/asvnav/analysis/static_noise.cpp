#include "asvnav/analysis/static_noise.h"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <numbers>
#include <string>

#include "asvnav/core/error.h"

namespace asvnav::analysis {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

void check(std::span<const double> x, double confidence, const char* what) {
  if (x.size() < 2)
    throw UsageError(std::string(what) + " need at least 2 samples, got " +
                     std::to_string(x.size()));
  if (!(confidence > 0.0 && confidence < 1.0))
    throw DomainError("confidence must be in (0, 1)");
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      throw DomainError("value " + std::to_string(i + 1) + " is not finite");
}

// sd interval from (n - 1) s^2 / sigma^2 ~ chi2(n - 1).
void sd_interval(double sd, std::size_t n, double confidence, double& lo, double& hi) {
  const double dof = static_cast<double>(n - 1);
  const boost::math::chi_squared chi2(dof);
  const double p = 0.5 * (1.0 - confidence);
  lo = sd * std::sqrt(dof / boost::math::quantile(chi2, 1.0 - p));
  hi = sd * std::sqrt(dof / boost::math::quantile(chi2, p));
}

double wrap_pm_pi(double a) {
  a = std::remainder(a, kTwoPi); // [-pi, pi]
  return a <= -std::numbers::pi ? a + kTwoPi : a;
}

} // namespace

AxisStats axis_stats(std::span<const double> x, double confidence) {
  check(x, confidence, "axis statistics");
  AxisStats r;
  r.n = x.size();
  long double s = 0.0L;
  for (double v : x)
    s += v;
  r.mean = static_cast<double>(s / static_cast<long double>(r.n));
  long double ss = 0.0L;
  for (double v : x)
    ss += (v - r.mean) * (v - r.mean);
  r.variance = static_cast<double>(ss / static_cast<long double>(r.n - 1));
  r.sd = std::sqrt(r.variance);
  r.stderr_iid = r.sd / std::sqrt(static_cast<double>(r.n));
  sd_interval(r.sd, r.n, confidence, r.sd_lo, r.sd_hi);
  const auto [mn, mx] = std::minmax_element(x.begin(), x.end());
  r.min = *mn;
  r.max = *mx;
  return r;
}

std::vector<double> wrapped_deviations(std::span<const double> angles_rad, double mean_rad) {
  std::vector<double> d(angles_rad.size());
  for (std::size_t i = 0; i < d.size(); ++i)
    d[i] = wrap_pm_pi(angles_rad[i] - mean_rad);
  return d;
}

CircularStats circular_stats(std::span<const double> angles_rad, double confidence) {
  check(angles_rad, confidence, "circular statistics");
  CircularStats r;
  r.n = angles_rad.size();
  long double sc = 0.0L, ss = 0.0L;
  for (double a : angles_rad) {
    sc += std::cos(a);
    ss += std::sin(a);
  }
  const double n = static_cast<double>(r.n);
  const double c = static_cast<double>(sc) / n, s = static_cast<double>(ss) / n;
  r.resultant_length = std::min(1.0, std::hypot(c, s));
  if (r.resultant_length < 1e-12)
    throw DomainError("the mean direction is undefined (the angles cancel out)");
  double m = std::atan2(s, c);
  if (m < 0.0)
    m += kTwoPi;
  if (m >= kTwoPi) // -tiny + 2 pi rounds to 2 pi
    m = 0.0;
  r.mean_rad = m;
  r.circular_variance = 1.0 - r.resultant_length;
  r.circular_sd_rad = std::sqrt(-2.0 * std::log(r.resultant_length));
  const auto d = wrapped_deviations(angles_rad, m);
  long double q = 0.0L;
  for (double v : d) {
    q += static_cast<long double>(v) * v;
    r.max_abs_deviation_rad = std::max(r.max_abs_deviation_rad, std::abs(v));
  }
  r.sd_rad = std::sqrt(static_cast<double>(q / static_cast<long double>(r.n - 1)));
  sd_interval(r.sd_rad, r.n, confidence, r.sd_lo_rad, r.sd_hi_rad);
  return r;
}

Histogram histogram(std::span<const double> x, std::size_t bins) {
  const AxisStats st = axis_stats(x);
  const std::size_t nb =
      bins > 0 ? bins
               : std::clamp<std::size_t>(
                     static_cast<std::size_t>(std::sqrt(static_cast<double>(x.size()))), 5, 80);
  double lo = st.min, hi = st.max;
  if (!(hi > lo)) {
    lo -= 0.5;
    hi += 0.5;
  }
  const double w = (hi - lo) / static_cast<double>(nb);
  Histogram h;
  h.count.assign(nb, 0);
  for (double v : x)
    ++h.count[std::min(nb - 1, static_cast<std::size_t>((v - lo) / w))];
  const boost::math::normal nd;
  for (std::size_t b = 0; b < nb; ++b) {
    const double b0 = lo + static_cast<double>(b) * w, b1 = b0 + w;
    h.lo.push_back(b0);
    h.hi.push_back(b1);
    double p = 0.0;
    if (st.sd > 0.0)
      p = boost::math::cdf(nd, (b1 - st.mean) / st.sd) -
          boost::math::cdf(nd, (b0 - st.mean) / st.sd);
    h.normal_count.push_back(static_cast<double>(x.size()) * p);
  }
  return h;
}

} // namespace asvnav::analysis
