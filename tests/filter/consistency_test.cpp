// Filter consistency on seeded model-matched data (model_sim.h), over 5 base seeds of 10 runs
// each (M = 50 independent runs per scenario, 20 s at 200 Hz: 2 x 200,000 filter epochs, about
// 2 s of CPU for both scenarios in a release build). The seeds are the first five, not chosen.
// The checks can fail: with the filter's measurement noise sigmas 10 % above the simulated
// ones, the IMU, inclinometer, GNSS heading and velocity NIS means fall outside their bounds.
//
// Hypothesis tested: the filter is consistent, i.e. (Bar-Shalom, Li, Kirubarajan, "Estimation
// with Applications to Tracking", 5.4.2) the NEES e^T P^-1 e of a d-dimensional state block is
// chi-square(d) at every epoch, and the NIS of every update is chi-square(d) and, the
// innovations of a consistent filter being white, independent of the NIS at other epochs. The
// initial state is drawn from N(truth, P0), so this holds from the first epoch. Each check is
// two-sided at alpha = 3e-4; with 8 quantities, 2 checks and 2 scenarios (32 checks, velocity
// NEES included) a consistent filter fails one by chance with a probability of at most 1 %.
//
// 1. Mean over runs and epochs. NIS: the N = M K samples (K epochs per run) are independent,
//    so N * mean is chi-square(N d). NEES: the errors of one run are correlated over seconds,
//    so each run's mean over its epochs counts as one sample: M * mean is then bounded by
//    chi-square(M d) (the mean of correlated chi-square(d) variables is smaller in convex
//    order than one of them, so its spread is at most chi-square(d)'s; equality when fully
//    correlated). The bound is conservative for NEES and exact for NIS.
// 2. Every epoch. At epoch k the M runs are independent, so M * (run mean at k) is
//    chi-square(M d) exactly. Over the J epochs each is tested at alpha / J (Bonferroni: no
//    assumption on the dependence between epochs), so a consistent filter fails somewhere
//    with a probability of at most alpha. This catches an inconsistency confined to a few
//    epochs (the start, the end, a manoeuvre) that the mean dilutes.
#include <gtest/gtest.h>

#include <boost/math/distributions/chi_squared.hpp>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "asvnav/filter/ekf.h"
#include "model_sim.h"

namespace asvnav::filter {
namespace {

using S = StateID;
constexpr int kSeeds = 5, kRunsPerSeed = 10, kRuns = kSeeds * kRunsPerSeed;
constexpr double kAlpha = 3e-4;

struct Bounds {
  double lo, hi;
};
// Two-sided (1 - alpha) interval of chi-square(n d) / n.
Bounds mean_bounds(double n, int dof, double alpha) {
  boost::math::chi_squared_distribution<double> d(n * dof);
  return {boost::math::quantile(d, alpha / 2) / n, boost::math::quantile(d, 1 - alpha / 2) / n};
}

double nees(const StateVector& e, const StateCov& P, int offset) {
  const Vector3d v = e.segment<3>(offset);
  const Matrix3d Ps = P.block<3, 3>(offset, offset);
  return v.dot(Ps.ldlt().solve(v));
}

enum { kNeesPos, kNeesAtt, kNeesVel, kNisImu, kNisIncl, kNisPos, kNisHead, kNisVel, kN };
constexpr int kDof[kN] = {3, 3, 3, 6, 2, 3, 1, 2};
constexpr bool kIsNees[kN] = {true, true, true, false, false, false, false, false};
const char* const kNames[kN] = {"NEES position",    "NEES attitude",    "NEES velocity",
                                "NIS IMU",          "NIS inclinometer", "NIS GNSS position",
                                "NIS GNSS heading", "NIS GNSS velocity"};

class Consistency : public ::testing::TestWithParam<bool> {};

TEST_P(Consistency, NeesAndNisChiSquareOverFiveSeeds) {
  const bool disturbed = GetParam();
  const EkfOptions o = test::matched_options();
  test::SimConfig c;
  c.duration_s = 20.0;
  c.disturbed = disturbed;
  const std::size_t n = static_cast<std::size_t>(std::lround(c.duration_s / o.Ts_s)) + 1;
  // Per epoch: sum over runs and number of runs with a value.
  std::vector<std::array<double, kN>> sum(n, std::array<double, kN>{});
  std::vector<std::array<int, kN>> cnt(n, std::array<int, kN>{});
  // Per quantity: sum of the runs' means (NEES, test 1) and sum and count of all values (NIS).
  std::array<double, kN> run_mean_sum{}, all_sum{};
  std::array<double, kN> all_cnt{};
  for (int seed = 1; seed <= kSeeds; ++seed) {
    c.seed = static_cast<std::uint64_t>(seed) + (disturbed ? 100 : 0);
    for (int r = 0; r < kRunsPerSeed; ++r) {
      c.run = static_cast<std::uint64_t>(r);
      const auto sim = test::simulate(o, c);
      Ekf f(vessel::falcon360t_defaults(), o);
      core::RandomStream rs(c.seed, 1000 + static_cast<std::uint64_t>(r));
      f.initialise(sim[0].t_ns, test::draw_initial(sim[0].x, f.initial_covariance(), rs),
                   f.initial_covariance());
      std::array<double, kN> rs_sum{}, rs_cnt{};
      for (std::size_t k = 1; k < sim.size(); ++k) {
        test::feed(f, sim[k]);
        const Estimate e = f.estimate();
        StateVector err = e.x - sim[k].x;
        err(S::kYaw) = core::wrap_angle(err(S::kYaw));
        const double v[kN] = {nees(err, f.P(), S::kPos), nees(err, f.P(), S::kAtt),
                              nees(err, f.P(), S::kVel), e.nis_imu,
                              e.nis_inclinometer,        e.nis_gnss_position,
                              e.nis_gnss_heading,        e.nis_gnss_velocity};
        for (int q = 0; q < kN; ++q)
          if (std::isfinite(v[q])) {
            sum[k][q] += v[q];
            ++cnt[k][q];
            rs_sum[q] += v[q];
            ++rs_cnt[q];
          }
      }
      for (int q = 0; q < kN; ++q) {
        ASSERT_GT(rs_cnt[q], 0) << kNames[q];
        run_mean_sum[q] += rs_sum[q] / rs_cnt[q];
        all_sum[q] += rs_sum[q];
        all_cnt[q] += rs_cnt[q];
      }
    }
  }
  for (int q = 0; q < kN; ++q) {
    // 1. The mean.
    const double mean = kIsNees[q] ? run_mean_sum[q] / kRuns : all_sum[q] / all_cnt[q];
    const double samples = kIsNees[q] ? kRuns : all_cnt[q];
    const Bounds b = mean_bounds(samples, kDof[q], kAlpha);
    EXPECT_TRUE(mean >= b.lo && mean <= b.hi)
        << kNames[q] << ": mean " << mean << " (dof " << kDof[q] << ") outside [" << b.lo << ", "
        << b.hi << "] of " << samples << " independent samples";
    // 2. Every epoch where every run has a value.
    int epochs = 0;
    for (std::size_t k = 1; k < n; ++k)
      epochs += cnt[k][q] == kRuns;
    ASSERT_GT(epochs, 50) << kNames[q];
    const Bounds be = mean_bounds(kRuns, kDof[q], kAlpha / epochs);
    int outside = 0;
    double worst = kDof[q];
    for (std::size_t k = 1; k < n; ++k) {
      if (cnt[k][q] != kRuns)
        continue;
      const double m = sum[k][q] / kRuns;
      if (m < be.lo || m > be.hi) {
        ++outside;
        if (std::abs(std::log(m / kDof[q])) > std::abs(std::log(worst / kDof[q])))
          worst = m;
      }
    }
    EXPECT_EQ(outside, 0) << kNames[q] << ": " << outside << " of " << epochs << " epochs outside ["
                          << be.lo << ", " << be.hi << "], worst " << worst;
  }
}

INSTANTIATE_TEST_SUITE_P(CalmAndDisturbed, Consistency, ::testing::Bool());

} // namespace
} // namespace asvnav::filter
