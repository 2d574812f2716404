// The first seconds after the automatic initialisation (from the first fix and the last
// inclinometer sample, in waves): the initial covariance covers the initialisation's own
// errors, the bank of EKFs over the current's prior (filter/ekf_bank.h) keeps the NEES
// consistent through the seconds in which one EKF's current estimate still moves, and the EKF
// reports kInitialising while the bank runs and until its attitude is known to the configured
// initial sigma.
#include <gtest/gtest.h>

#include <boost/math/distributions/chi_squared.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "asvnav/eval/mc_run.h"
#include "asvnav/io/filter_config.h"
#include "asvnav/io/scenario_config.h"
#include "asvnav/io/sensor_config.h"
#include "default_setup.h"

using namespace asvnav;
using namespace asvnav::eval;
using namespace asvnav::nav;

namespace {

// `asvnav montecarlo`'s setup for the disturbed reference scenario, shortened.
MonteCarloSetup disturbed_setup(double duration_s) {
  MonteCarloSetup s = asvnav::testing::default_setup(
      (std::filesystem::path(ASVNAV_SOURCE_DIR) / "config/scenarios/reference-disturbed.yaml")
          .string());
  s.scenario.duration_s = duration_s;
  return s;
}

double chi2_quantile(double dof, double p) {
  return boost::math::quantile(boost::math::chi_squared_distribution<double>(dof), p);
}

} // namespace

// The NEES of the first evaluation epoch after the initialisation, of each block, averaged
// over M independent runs: for a consistent initial covariance chi2(M n) / M, n = 3; the test
// takes its 99 % interval. The initial covariance alone sets this epoch's NEES. One EKF: this
// is the initialisation every member of the bank starts from (the bank's mixture is tested
// below).
TEST(Initialisation, NeesOfTheFirstEpochIsConsistentOverRuns) {
  MonteCarloSetup S = disturbed_setup(1.0);
  S.ekf.current_bank = false;
  constexpr std::size_t kRuns = 10;
  double sum[kNeesBlocks] = {0, 0, 0};
  for (std::size_t run = 0; run < kRuns; ++run) {
    const RunRecord rec = montecarlo_run(S, run, false, {});
    std::size_t k = 0;
    const EstimatorRecord& ekf = rec.estimators.at(0);
    while (k < rec.epochs && !std::isfinite(ekf.nees[kNeesAttitude][k]))
      ++k;
    ASSERT_LT(k, rec.epochs) << "run " << run << " never initialised";
    for (int b = 0; b < kNeesBlocks; ++b)
      sum[b] += ekf.nees[static_cast<std::size_t>(b)][k];
  }
  const double dof = 3.0 * kRuns;
  const double lo = chi2_quantile(dof, 0.005) / kRuns, hi = chi2_quantile(dof, 0.995) / kRuns;
  for (int b = 0; b < kNeesBlocks; ++b) {
    const double mean = sum[b] / static_cast<double>(kRuns);
    std::printf("first epoch NEES %s: %.2f in [%.2f, %.2f]\n", nees_block_name(b), mean, lo, hi);
    // The position's P0 is conservative: the first fix is about 0.2 s old and the vertical
    // velocity over that time is known only to its prior (0.5 m/s), so only over-confidence
    // is an error there.
    if (b != kNeesPosition) {
      EXPECT_GE(mean, lo) << nees_block_name(b);
    }
    EXPECT_LE(mean, hi) << nees_block_name(b);
  }
}

// The attitude and velocity NEES of the bank's estimate at 1 s and 2 s after the start of the
// disturbed scenario (0.8 s and 1.8 s after the initialisation: the bank's mixture), averaged
// over M = 16 independent runs: chi2(3 M) / M for a consistent filter; each of the four means
// is checked against its 99.5 % interval (family-wise false alarm below 2 %). One EKF with the
// current's 0.5 m/s prior fails it (attitude about 8, velocity about 11 at 1 s).
TEST(Initialisation, TheBankKeepsTheFirstSecondsConsistent) {
  const MonteCarloSetup S = disturbed_setup(2.5);
  ASSERT_TRUE(S.ekf.current_bank);
  constexpr std::size_t kRuns = 16;
  const double times_s[] = {1.0, 2.0};
  double sum[2][kNeesBlocks] = {};
  for (std::size_t run = 0; run < kRuns; ++run) {
    const RunRecord rec = montecarlo_run(S, run, false, {});
    const EstimatorRecord& ekf = rec.estimators.at(0);
    for (int k = 0; k < 2; ++k) {
      // Evaluation epoch i is at t = i / eval_rate_hz.
      const auto i = static_cast<std::size_t>(std::lround(times_s[k] * S.study.eval_rate_hz));
      ASSERT_LT(i, rec.epochs);
      for (int b = 0; b < kNeesBlocks; ++b)
        sum[k][b] += ekf.nees[static_cast<std::size_t>(b)][i];
    }
  }
  const double dof = 3.0 * kRuns;
  const double lo = chi2_quantile(dof, 0.0025) / kRuns, hi = chi2_quantile(dof, 0.9975) / kRuns;
  for (int k = 0; k < 2; ++k)
    for (int b = kNeesAttitude; b <= kNeesVelocity; ++b) {
      const double mean = sum[k][b] / static_cast<double>(kRuns);
      std::printf("NEES %s at %.0f s: %.2f in [%.2f, %.2f]\n", nees_block_name(b), times_s[k], mean,
                  lo, hi);
      EXPECT_GE(mean, lo) << nees_block_name(b) << " at " << times_s[k] << " s";
      EXPECT_LE(mean, hi) << nees_block_name(b) << " at " << times_s[k] << " s";
    }
}

// Mode sequence of one run, with one EKF: initialising from the first estimate, then aided
// once the attitude sigma is at most the configured initial sigma, and never initialising
// again.
TEST(Initialisation, ModeIsInitialisingUntilTheAttitudeHasSettled) {
  MonteCarloSetup S = disturbed_setup(6.0);
  S.ekf.current_bank = false;
  // A threshold below the attitude sigma the first measurements give (a few tenths of a
  // degree in these waves), so that the filter starts initialising.
  S.ekf.init_sigma_roll_pitch_rad = deg2rad(0.05);
  const double s_rp = S.ekf.init_sigma_roll_pitch_rad, s_yaw = S.ekf.init_sigma_yaw_rad;
  std::vector<filter::Estimate> e;
  montecarlo_run(S, 1, false, [&](const PipelineEpoch& pe) { e.push_back(pe.ekf); });
  ASSERT_GT(e.size(), 500u);
  std::size_t first_aided = e.size(), bad = 0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    const bool settled = e[i].sigma(filter::StateID::kRoll) <= s_rp &&
                         e[i].sigma(filter::StateID::kPitch) <= s_rp &&
                         e[i].sigma(filter::StateID::kYaw) <= s_yaw;
    if (e[i].mode == filter::Mode::kAided && first_aided == e.size())
      first_aided = i;
    const bool ok = first_aided == e.size() ? e[i].mode == filter::Mode::kInitialising && !settled
                                            : e[i].mode == filter::Mode::kAided && settled;
    bad += ok ? 0 : 1;
  }
  EXPECT_EQ(bad, 0u);
  // The first estimates are initialising, and the filter settles within the run.
  EXPECT_EQ(e.front().mode, filter::Mode::kInitialising);
  EXPECT_GT(first_aided, 0u);
  EXPECT_LT(first_aided, e.size());
}

// With the bank: initialising while it runs (EkfOptions::current_bank_s from the
// initialisation), then aided for good.
TEST(Initialisation, ModeIsInitialisingWhileTheBankRuns) {
  const MonteCarloSetup S = disturbed_setup(6.0);
  ASSERT_TRUE(S.ekf.current_bank);
  std::vector<filter::Estimate> e;
  montecarlo_run(S, 1, false, [&](const PipelineEpoch& pe) { e.push_back(pe.ekf); });
  ASSERT_GT(e.size(), 500u);
  const auto first = std::find_if(e.begin(), e.end(), [](const filter::Estimate& x) {
    return x.mode != filter::Mode::kUninitialised;
  });
  ASSERT_NE(first, e.end());
  // The initialising fix is applied after the epoch's IMU sample, so the first estimate is of
  // the epoch after it: the bank ends one filter step before first + current_bank_s.
  const TimeNs t_end = first->t_ns + s_to_ns(S.ekf.current_bank_s - S.ekf.Ts_s);
  std::size_t bad = 0;
  for (auto it = first; it != e.end(); ++it) {
    const filter::Mode want = it->t_ns < t_end ? filter::Mode::kInitialising : filter::Mode::kAided;
    bad += it->mode == want ? 0 : 1;
  }
  EXPECT_EQ(bad, 0u);
  EXPECT_GT(e.back().t_ns, t_end);
}
