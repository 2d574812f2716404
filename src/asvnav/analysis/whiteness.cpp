#include "asvnav/analysis/whiteness.h"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <string>

#include "asvnav/core/error.h"

namespace asvnav::analysis {

double chi2_sf(double q, double df) {
  if (!(df > 0.0))
    throw DomainError("chi-square: degrees of freedom must be positive");
  if (!(q > 0.0))
    return 1.0;
  return boost::math::cdf(boost::math::complement(boost::math::chi_squared(df), q));
}

namespace {
long double mean_of(std::span<const double> x) {
  long double s = 0.0L;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]))
      throw DomainError("value " + std::to_string(i + 1) + " is not a finite number");
    s += x[i];
  }
  return s / static_cast<long double>(x.size());
}
} // namespace

std::vector<double> autocorrelation(std::span<const double> x, std::size_t max_lag) {
  const std::size_t n = x.size();
  if (n < 2)
    throw DomainError("autocorrelation needs at least 2 values, got " + std::to_string(n));
  if (max_lag >= n)
    throw DomainError("autocorrelation lag " + std::to_string(max_lag) + " needs more than " +
                      std::to_string(max_lag) + " values, got " + std::to_string(n));
  const long double mu = mean_of(x);
  std::vector<double> e(n);
  for (std::size_t i = 0; i < n; ++i)
    e[i] = static_cast<double>(x[i] - mu);
  long double c0 = 0.0L;
  for (double v : e)
    c0 += static_cast<long double>(v) * v;
  if (!(c0 > 0.0L))
    throw DomainError("autocorrelation of a constant series is undefined");
  std::vector<double> r(max_lag);
  for (std::size_t k = 1; k <= max_lag; ++k) {
    long double ck = 0.0L;
    double blk = 0.0;
    for (std::size_t t = 0; t + k < n; ++t) {
      blk += e[t] * e[t + k];
      if ((t & 1023u) == 1023u) {
        ck += blk;
        blk = 0.0;
      }
    }
    ck += blk;
    r[k - 1] = static_cast<double>(ck / c0);
  }
  return r;
}

double acf_white_bound(std::size_t n, double level) {
  const boost::math::normal nd;
  return boost::math::quantile(nd, 0.5 + level / 2.0) / std::sqrt(static_cast<double>(n));
}

namespace {
void check_lag(std::span<const double> acf, std::size_t n, std::size_t lag, std::size_t fitdf) {
  if (lag == 0)
    throw UsageError("portmanteau lag must be at least 1");
  if (lag > acf.size() || lag >= n)
    throw UsageError("portmanteau lag " + std::to_string(lag) + " needs more than " +
                     std::to_string(lag) + " values (have " + std::to_string(n) + ")");
  if (fitdf >= lag)
    throw UsageError("fitdf must be smaller than the lag");
}
} // namespace

PortmanteauResult ljung_box(std::span<const double> acf, std::size_t n, std::size_t lag,
                            std::size_t fitdf) {
  check_lag(acf, n, lag, fitdf);
  const double nn = static_cast<double>(n);
  long double s = 0.0L;
  for (std::size_t k = 1; k <= lag; ++k)
    s += static_cast<long double>(acf[k - 1]) * acf[k - 1] / (nn - static_cast<double>(k));
  PortmanteauResult r;
  r.lag = lag;
  r.q = static_cast<double>(nn * (nn + 2.0) * s);
  r.df = static_cast<double>(lag - fitdf);
  r.p = chi2_sf(r.q, r.df);
  return r;
}

PortmanteauResult box_pierce(std::span<const double> acf, std::size_t n, std::size_t lag,
                             std::size_t fitdf) {
  check_lag(acf, n, lag, fitdf);
  long double s = 0.0L;
  for (std::size_t k = 1; k <= lag; ++k)
    s += static_cast<long double>(acf[k - 1]) * acf[k - 1];
  PortmanteauResult r;
  r.lag = lag;
  r.q = static_cast<double>(static_cast<long double>(n) * s);
  r.df = static_cast<double>(lag - fitdf);
  r.p = chi2_sf(r.q, r.df);
  return r;
}

Moments moments(std::span<const double> x) {
  if (x.size() < 2)
    throw DomainError("moments need at least 2 values");
  const long double mu = mean_of(x);
  long double m2 = 0, m3 = 0, m4 = 0;
  for (double v : x) {
    const long double e = v - mu;
    const long double e2 = e * e;
    m2 += e2;
    m3 += e2 * e;
    m4 += e2 * e2;
  }
  const long double n = static_cast<long double>(x.size());
  Moments mo;
  mo.n = x.size();
  mo.mean = static_cast<double>(mu);
  mo.variance = static_cast<double>(m2 / (n - 1));
  m2 /= n;
  m3 /= n;
  m4 /= n;
  if (!(m2 > 0.0L))
    throw DomainError("skewness and kurtosis of a constant series are undefined");
  mo.skewness = static_cast<double>(m3 / std::pow(m2, 1.5L));
  mo.kurtosis = static_cast<double>(m4 / (m2 * m2));
  return mo;
}

JarqueBeraResult jarque_bera(const Moments& mo) {
  JarqueBeraResult r;
  const double k = mo.kurtosis - 3.0;
  r.statistic = static_cast<double>(mo.n) / 6.0 * (mo.skewness * mo.skewness + k * k / 4.0);
  r.p = chi2_sf(r.statistic, 2.0);
  return r;
}

WhitenessReport whiteness(std::span<const double> x, const std::vector<std::size_t>& lags,
                          std::size_t acf_lags) {
  WhitenessReport w;
  w.n = x.size();
  std::size_t max_lag = acf_lags;
  for (std::size_t l : lags) {
    if (l == 0)
      throw UsageError("lags must be at least 1");
    max_lag = std::max(max_lag, l);
  }
  if (max_lag >= x.size())
    throw UsageError("lag " + std::to_string(max_lag) + " needs more than " +
                     std::to_string(max_lag) + " values, got " + std::to_string(x.size()));
  w.acf = autocorrelation(x, max_lag);
  w.acf_bound = acf_white_bound(x.size());
  for (std::size_t l : lags) {
    w.ljung_box.push_back(ljung_box(w.acf, x.size(), l));
    w.box_pierce.push_back(box_pierce(w.acf, x.size(), l));
  }
  std::size_t out = 0;
  for (double r : w.acf)
    if (std::fabs(r) > w.acf_bound)
      ++out;
  w.acf_outside_fraction = w.acf.empty() ? 0.0 : static_cast<double>(out) / w.acf.size();
  w.moments = moments(x);
  w.jarque_bera = jarque_bera(w.moments);
  return w;
}

std::vector<double> decimate(std::span<const double> x, std::size_t factor) {
  if (factor == 0)
    throw UsageError("decimation factor must be at least 1");
  std::vector<double> y;
  y.reserve(x.size() / factor + 1);
  for (std::size_t i = 0; i < x.size(); i += factor)
    y.push_back(x[i]);
  return y;
}

std::vector<NormalProbabilityPoint> normal_probability_points(std::span<const double> x,
                                                              std::size_t max_points) {
  std::vector<double> sorted(x.begin(), x.end());
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  const std::size_t pts = std::min(n, max_points);
  const boost::math::normal nd;
  std::vector<NormalProbabilityPoint> out;
  out.reserve(pts);
  for (std::size_t i = 0; i < pts; ++i) {
    const std::size_t r = pts == 1 ? 0 : i * (n - 1) / (pts - 1);
    const double pp = (static_cast<double>(r) + 1.0 - 0.375) / (static_cast<double>(n) + 0.25);
    out.push_back({boost::math::quantile(nd, pp), sorted[r]});
  }
  return out;
}

std::vector<double> block_average(std::span<const double> x, std::size_t factor) {
  if (factor == 0)
    throw UsageError("averaging factor must be at least 1");
  std::vector<double> y(x.size() / factor);
  for (std::size_t b = 0; b < y.size(); ++b) {
    long double s = 0.0L;
    for (std::size_t i = 0; i < factor; ++i)
      s += x[b * factor + i];
    y[b] = static_cast<double>(s / static_cast<long double>(factor));
  }
  return y;
}

} // namespace asvnav::analysis
