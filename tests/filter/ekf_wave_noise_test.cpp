// The EKF's sea-state-adaptive wave noise (EkfOptions::adaptive_wave_noise): the scale is 1 for
// the first window after a start, falls in calm water, stays at 1 in waves, and Q follows it on
// exactly the wave-driven states. (Its effect on consistency in waves: consistency_test.cpp.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "asvnav/core/units.h"
#include "asvnav/filter/ekf.h"
#include "model_sim.h"

namespace asvnav::filter {
namespace {

using S = StateID;

// The estimate rests on E[e^2] = E[e_hat^2] + E[P_ee] for a consistent filter. Without roll/pitch
// model error in the truth (calm water) the estimate falls and the wave-driven noise goes to its
// floor; with the configured model error (sigma 1 rad/s^2, T = 10 s, as rough water) it stays
// near 1. There the estimate, a 10 s mean of two Gauss-Markov axes with T = 10 s, has about 4
// degrees of freedom: below full_fraction (0.18) of its mean, the knee where the scale leaves 1,
// with chi2_4 probability P(X < 0.71) = 0.05, which gives a mean scale of about 0.99; 0.75
// leaves room for the filter's own error.
TEST(EkfWaveNoise, FallsInCalmWaterAndStaysInWaves) {
  // A floor at a moment of 0.025 sigma^2: in calm water the scale must fall to it. (The default
  // floor, 2e-4, is below what the filter's own model-error estimate reads in calm water, a
  // moment of 0.005-0.02 sigma^2 here, so the scale does not reach it.)
  EkfOptions o = test::matched_options();
  o.wave_noise_min_scale = 0.025 / o.wave_noise_full_fraction;
  ASSERT_TRUE(o.adaptive_wave_noise);
  auto run = [&](double truth_sigma) {
    EkfOptions truth = o;
    truth.model_error_roll_pitch_sigma_rad_s2 = truth_sigma;
    test::SimConfig c;
    c.duration_s = 90.0;
    c.seed = 12;
    c.disturbed = true;
    const auto sim = test::simulate(truth, c);
    Ekf f = test::start_ekf(o, sim[0], 12);
    double sum = 0.0, last = 0.0;
    std::size_t n = 0;
    for (std::size_t k = 1; k < sim.size(); ++k) {
      test::feed(f, sim[k]);
      if (sim[k].t_ns >= s_to_ns(30.0)) {
        sum += f.wave_noise_scale();
        ++n;
      }
      last = f.wave_noise_scale();
    }
    // Q follows the scale on exactly the wave-driven states.
    const ProcessModel& pm = f.process_model();
    const ProcessModel ref(vessel::falcon360t_defaults(), o);
    for (int i = 0; i < kStateDim; ++i) {
      const bool wave = (i >= S::kPos && i < S::kPos + 3) || (i >= S::kVel && i < S::kVel + 3) ||
                        i == S::kAcc + 2 || i == S::kLinModelError + 2 || i == S::kAngModelError ||
                        i == S::kAngModelError + 1;
      EXPECT_DOUBLE_EQ(pm.Q_independent()(i), (wave ? last : 1.0) * ref.Q_independent()(i)) << i;
    }
    return std::pair{sum / static_cast<double>(n), last};
  };
  const auto [calm_mean, calm_last] = run(0.0);
  EXPECT_EQ(calm_last, o.wave_noise_min_scale);
  EXPECT_LT(calm_mean, 2.0 * o.wave_noise_min_scale);
  const auto [rough_mean, rough_last] = run(o.model_error_roll_pitch_sigma_rad_s2);
  EXPECT_GT(rough_mean, 0.75);
  EXPECT_LE(rough_last, 1.0);
  // Off: the configured noise throughout.
  EkfOptions off = o;
  off.adaptive_wave_noise = false;
  test::SimConfig c;
  c.duration_s = 20.0;
  const auto sim = test::simulate(o, c);
  Ekf f = test::start_ekf(off, sim[0], 3);
  for (std::size_t k = 1; k < sim.size(); ++k)
    test::feed(f, sim[k]);
  EXPECT_EQ(f.wave_noise_scale(), 1.0);
}

// The sea state is judged on one window of data after a start. Until then the scale is 1, in
// calm water as in waves; in calm water it falls once the window is full. An exponential mean
// started at the rough-water moment would keep e^-1 of that start after one window, a scale of
// e^-1 / full_fraction > 1; the data alone must give less than half of 1.
TEST(EkfWaveNoise, TheStartWeighsOnlyUntilTheFirstWindowIsFull) {
  const EkfOptions o = test::matched_options();
  ASSERT_TRUE(o.adaptive_wave_noise);
  ASSERT_GT(std::exp(-1.0) / o.wave_noise_full_fraction, 1.0);
  for (const std::uint64_t seed : {21U, 22U, 23U}) {
    for (const double truth_sigma : {0.0, o.model_error_roll_pitch_sigma_rad_s2}) {
      EkfOptions truth = o;
      truth.model_error_roll_pitch_sigma_rad_s2 = truth_sigma;
      test::SimConfig c;
      c.duration_s = o.wave_noise_window_s + 0.5;
      c.seed = seed;
      c.disturbed = true;
      const auto sim = test::simulate(truth, c);
      Ekf f = test::start_ekf(o, sim[0], seed);
      double lowest = 1.0;
      for (std::size_t k = 1; k < sim.size(); ++k) {
        test::feed(f, sim[k]);
        if (sim[k].t_ns - sim[0].t_ns < s_to_ns(o.wave_noise_window_s))
          lowest = std::min(lowest, f.wave_noise_scale());
      }
      EXPECT_EQ(lowest, 1.0) << "seed " << seed << ", truth sigma " << truth_sigma;
      if (truth_sigma == 0.0) {
        EXPECT_LT(f.wave_noise_scale(), 0.5) << "seed " << seed;
      }
    }
  }
}

} // namespace
} // namespace asvnav::filter
