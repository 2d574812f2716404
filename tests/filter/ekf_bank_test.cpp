// The bank of EKFs over the current's prior (filter/ekf_bank.h): one EKF when it is off, the
// prior's grid and its mixture, the collapse to the likeliest member, and a new bank after a
// restart. Its effect on the first seconds' NEES is tested on the simulator's runs
// (tests/eval/initialisation_test.cpp).
#include "asvnav/filter/ekf_bank.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>

#include "asvnav/core/units.h"
#include "model_sim.h"
#include "test_support.h"

namespace asvnav::filter {
namespace {

using S = StateID;

// Feeds the simulated epochs up to and including the first that initialises the estimator;
// returns the index of the next epoch.
std::size_t feed_until_initialised(EkfBank& f, const std::vector<test::SimEpoch>& sim) {
  std::size_t k = 0;
  while (k < sim.size() && !f.initialised())
    test::feed(f, sim[k++]);
  return k;
}

TEST(EkfBank, IsOneEkfWhenOff) {
  EkfOptions o = test::matched_options();
  o.current_bank = false;
  test::SimConfig c;
  c.duration_s = 3.0;
  const auto sim = test::simulate(o, c);
  EkfBank bank(vessel::falcon360t_defaults(), o);
  Ekf ekf(vessel::falcon360t_defaults(), o);
  EXPECT_EQ(bank.members(), 1u);
  for (const test::SimEpoch& e : sim) {
    test::feed(bank, e);
    test::feed(ekf, e);
    const Estimate a = bank.estimate(), b = ekf.estimate();
    ASSERT_EQ(a.mode, b.mode);
    ASSERT_TRUE(a.x == b.x);
    ASSERT_TRUE(a.sigma.cwiseEqual(b.sigma).all() || !b.sigma.allFinite());
  }
  EXPECT_TRUE(ekf.initialised());
  EXPECT_FALSE(bank.banking());
}

// Nine members on c0 + sigma0 (i, j) with prior weights N(c0 + sigma0 g; c0, sigma0^2 -
// (sigma0 / 2)^2): at the initialising fix (no innovation weighed yet) the mixture's current is
// c0 with per-axis variance (sigma0 / 2)^2 + sigma0^2 sum_g w_g g_i^2, uncorrelated.
TEST(EkfBank, StartsAsTheMixtureOfTheGridOverThePrior) {
  EkfOptions o = test::matched_options();
  o.init_current_north_m_s = 0.2;
  o.init_current_east_m_s = -0.1;
  const double s0 = o.init_sigma_current_m_s;
  test::SimConfig c;
  c.duration_s = 1.0;
  const auto sim = test::simulate(o, c);
  EkfBank f(vessel::falcon360t_defaults(), o);
  ASSERT_EQ(f.members(), 9u);
  double z = 0.0, m2 = 0.0;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j) {
      const double w = std::exp(-0.5 * (i * i + j * j) / (1.0 - 0.25));
      z += w;
      m2 += w * i * i;
    }
  m2 /= z;
  for (std::size_t k = 0; k < 9; ++k) {
    const int i = static_cast<int>(k) / 3 - 1, j = static_cast<int>(k) % 3 - 1;
    EXPECT_NEAR(f.weights()[k], std::exp(-0.5 * (i * i + j * j) / 0.75) / z, 1e-15);
  }
  const std::size_t next = feed_until_initialised(f, sim);
  ASSERT_TRUE(f.initialised());
  ASSERT_TRUE(f.banking());
  const StateVector x = f.x();
  const StateCov P = f.P();
  EXPECT_NEAR(x(S::kCurrent), 0.2, 1e-12);
  EXPECT_NEAR(x(S::kCurrent + 1), -0.1, 1e-12);
  const double var = 0.25 * s0 * s0 + s0 * s0 * m2;
  EXPECT_NEAR(P(S::kCurrent, S::kCurrent), var, 1e-12);
  EXPECT_NEAR(P(S::kCurrent + 1, S::kCurrent + 1), var, 1e-12);
  EXPECT_NEAR(P(S::kCurrent, S::kCurrent + 1), 0.0, 1e-12);
  EXPECT_EQ(f.estimate().mode, Mode::kInitialising);
  EXPECT_EQ(f.mode(), Mode::kInitialising);
  // Some epochs on, the estimate's moments (formed for its blocks only) are P()'s.
  ASSERT_LT(next + 40, sim.size());
  for (std::size_t k = next; k < next + 40; ++k)
    test::feed(f, sim[k]);
  ASSERT_TRUE(f.banking());
  const Estimate e = f.estimate();
  const StateCov Pm = f.P();
  const StateVector xm = f.x();
  EXPECT_TRUE(e.x == xm);
  for (int i = 0; i < kStateDim; ++i)
    EXPECT_NEAR(e.sigma(i) * e.sigma(i), Pm(i, i), 1e-12 * (1.0 + Pm(i, i))) << i;
  const double tol = 1e-12 * Pm.block<9, 9>(S::kPos, S::kPos).cwiseAbs().maxCoeff();
  EXPECT_LT((e.P_pos - Pm.block<3, 3>(S::kPos, S::kPos)).cwiseAbs().maxCoeff(), tol);
  EXPECT_LT((e.P_att - Pm.block<3, 3>(S::kAtt, S::kAtt)).cwiseAbs().maxCoeff(), tol);
  EXPECT_LT((e.P_vel - Pm.block<3, 3>(S::kVel, S::kVel)).cwiseAbs().maxCoeff(), tol);
  EXPECT_LT((e.P_pos_att - Pm.block<3, 3>(S::kPos, S::kAtt)).cwiseAbs().maxCoeff(), tol);
}

// current_bank_s after the initialisation the likeliest member carries on alone; until then
// every epoch reports the mixture as initialising. The weights stay a distribution.
TEST(EkfBank, CollapsesToTheLikeliestMemberAfterItsDuration) {
  EkfOptions o = test::matched_options();
  o.current_bank_s = 1.0;
  test::SimConfig c;
  c.duration_s = 4.0;
  const auto sim = test::simulate(o, c);
  EkfBank f(vessel::falcon360t_defaults(), o);
  std::size_t k = feed_until_initialised(f, sim);
  ASSERT_LT(k, sim.size());
  const TimeNs t_init = f.time_ns();
  for (; k < sim.size(); ++k) {
    test::feed(f, sim[k]);
    const bool before = f.time_ns() - t_init < s_to_ns(o.current_bank_s);
    ASSERT_EQ(f.banking(), before) << "at " << ns_to_s(f.time_ns()) << " s";
    double sum = 0.0;
    for (double w : f.weights()) {
      ASSERT_GE(w, 0.0);
      sum += w;
    }
    ASSERT_NEAR(sum, 1.0, 1e-12);
    if (before) {
      ASSERT_EQ(f.estimate().mode, Mode::kInitialising);
    }
  }
  EXPECT_EQ(f.members(), 1u);
  EXPECT_EQ(f.estimate().mode, Mode::kAided);
  EXPECT_TRUE(f.estimate().x == f.likeliest().x());
  EXPECT_GT(f.likeliest().log_likelihood(), -kInf);
}

// A divergence (a gyro reading of 30 rad/s in pitch, accepted after the re-acquisition count,
// drives the pitch to 90 deg) restarts the EKF, after the collapse (param false) or while the
// bank runs (true); the next fix starts a new bank, which runs its full duration again, and
// the counters carry on.
class EkfBankRestart : public ::testing::TestWithParam<bool> {};

TEST_P(EkfBankRestart, StartsANewBank) {
  const bool during = GetParam();
  EkfOptions o = test::matched_options();
  o.current_bank_s = during ? 5.0 : 0.5;
  test::SimConfig c;
  c.duration_s = 2.0;
  const auto sim = test::simulate(o, c);
  EkfBank f(vessel::falcon360t_defaults(), o);
  for (const test::SimEpoch& e : sim)
    test::feed(f, e);
  ASSERT_EQ(f.members(), during ? 9u : 1u);
  const std::uint64_t imu_before = f.counters().imu.received;
  ImuMeasurement m = sim.back().imu;
  m.gyro_rad_s = Vector3d(0.0, 30.0, 0.0);
  int sent = 0;
  while (f.initialised() && sent < 200) {
    m.t_ns += s_to_ns(o.Ts_s);
    f.process(m);
    ++sent;
  }
  ASSERT_FALSE(f.initialised()) << "no divergence after " << sent << " samples";
  EXPECT_EQ(f.members(), 9u);
  EXPECT_TRUE(f.banking());
  EXPECT_EQ(f.counters().restarts, 1u);
  EXPECT_EQ(f.counters().imu.received, imu_before + static_cast<std::uint64_t>(sent));
  // Level again: an inclinometer sample and a fix with heading initialise the new bank.
  m.gyro_rad_s.setZero();
  m.t_ns += s_to_ns(o.Ts_s);
  f.process(m);
  f.process(InclinometerMeasurement{m.t_ns, 0.0, 0.0});
  EXPECT_EQ(f.process(test::fix_with_heading(m.t_ns)), Status::kApplied);
  EXPECT_TRUE(f.initialised());
  EXPECT_EQ(f.estimate().mode, Mode::kInitialising);
  EXPECT_TRUE(f.estimate().x.allFinite());
  // The new bank runs current_bank_s from this fix.
  const TimeNs t_fix = f.time_ns();
  while (f.time_ns() - t_fix < s_to_ns(o.current_bank_s) - s_to_ns(o.Ts_s)) {
    m.t_ns += s_to_ns(o.Ts_s);
    f.process(m);
    ASSERT_TRUE(f.banking()) << ns_to_s(f.time_ns() - t_fix) << " s after the fix";
  }
  m.t_ns += s_to_ns(o.Ts_s);
  f.process(m);
  EXPECT_FALSE(f.banking());
}

INSTANTIATE_TEST_SUITE_P(AfterAndDuringTheBank, EkfBankRestart, ::testing::Bool());

} // namespace
} // namespace asvnav::filter
