#include "asvnav/analysis/thrust_table.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "asvnav/core/error.h"

namespace asvnav::analysis {

namespace {

constexpr double kSameAngleDeg = 1e-9;

} // namespace

std::vector<ThrustPoint> thrust_table(std::span<const double> lever_deg,
                                      std::span<const double> force_N, double idle_lever_deg) {
  if (lever_deg.size() != force_N.size())
    throw UsageError("thrust table: lever and force columns differ in length");
  if (!std::isfinite(idle_lever_deg))
    throw UsageError("thrust table: the idle lever angle is not finite");
  std::vector<std::size_t> idx(lever_deg.size());
  std::iota(idx.begin(), idx.end(), 0);
  for (std::size_t i : idx) {
    if (!std::isfinite(lever_deg[i]) || !std::isfinite(force_N[i]))
      throw UsageError("thrust table: point " + std::to_string(i + 1) + " is not finite");
    if (lever_deg[i] > idle_lever_deg + kSameAngleDeg)
      throw UsageError("thrust table: point " + std::to_string(i + 1) +
                       " has a lever angle beyond idle (" + std::to_string(idle_lever_deg) +
                       " deg, thesis app. C.0.3)");
  }
  std::stable_sort(idx.begin(), idx.end(),
                   [&](std::size_t a, std::size_t b) { return lever_deg[a] < lever_deg[b]; });
  // Mean and standard error of the pulls at each angle, as read.
  std::vector<ThrustPoint> out;
  for (std::size_t k = 0; k < idx.size();) {
    std::size_t e = k;
    while (e < idx.size() && std::fabs(lever_deg[idx[e]] - lever_deg[idx[k]]) <= kSameAngleDeg)
      ++e;
    ThrustPoint p;
    p.lever_deg = lever_deg[idx[k]];
    p.pulls = e - k;
    double s = 0.0;
    for (std::size_t j = k; j < e; ++j)
      s += force_N[idx[j]];
    p.force_N = s / static_cast<double>(p.pulls);
    if (p.pulls > 1) {
      double v = 0.0;
      for (std::size_t j = k; j < e; ++j)
        v += std::pow(force_N[idx[j]] - p.force_N, 2);
      v /= static_cast<double>(p.pulls - 1);
      p.force_stderr_N = std::sqrt(v / static_cast<double>(p.pulls));
    }
    out.push_back(p);
    k = e;
  }
  // The idle point is the last (no angle lies beyond it). Measured, it is the baseline: the
  // external force on the line, subtracted from every point. Not measured, it is 0 N.
  if (out.empty() || std::fabs(out.back().lever_deg - idle_lever_deg) > kSameAngleDeg) {
    ThrustPoint idle;
    idle.lever_deg = idle_lever_deg;
    out.push_back(idle);
  }
  ThrustPoint& idle = out.back();
  idle.lever_deg = idle_lever_deg;
  const double base_N = idle.force_N, base_stderr_N = idle.force_stderr_N;
  idle.force_N = 0.0;
  idle.force_stderr_N = 0.0;
  for (std::size_t i = 0; i + 1 < out.size(); ++i) {
    ThrustPoint& p = out[i];
    p.force_N -= base_N;
    p.force_stderr_N = std::hypot(p.force_stderr_N, base_stderr_N);
    if (p.force_N < 0.0)
      throw UsageError("thrust table: the force at " + std::to_string(p.lever_deg) +
                       " deg is below the idle baseline");
  }
  if (out.size() < 2)
    throw UsageError("thrust table needs at least 2 distinct lever angles");
  return out;
}

double thrust_at(const std::vector<ThrustPoint>& t, double lever_deg) {
  if (t.empty())
    throw DomainError("empty thrust table");
  if (lever_deg <= t.front().lever_deg)
    return t.front().force_N;
  if (lever_deg >= t.back().lever_deg)
    return t.back().force_N;
  for (std::size_t i = 0; i + 1 < t.size(); ++i)
    if (lever_deg <= t[i + 1].lever_deg) {
      const double f = (lever_deg - t[i].lever_deg) / (t[i + 1].lever_deg - t[i].lever_deg);
      return t[i].force_N + f * (t[i + 1].force_N - t[i].force_N);
    }
  return t.back().force_N;
}

} // namespace asvnav::analysis
