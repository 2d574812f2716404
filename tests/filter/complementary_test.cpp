// The complementary filter baseline (thesis eq. 4.7-4.8) on model-matched data.
#include <gtest/gtest.h>

#include <algorithm>

#include "asvnav/filter/complementary.h"
#include "model_sim.h"

namespace asvnav::filter {
namespace {

using S = StateID;

TEST(ComplementaryFilter, AlphaFollowsEquation48) {
  // With a zero gyro the estimate converges geometrically to the inclinometer:
  // after n samples the remaining fraction is alpha^n, alpha = kp / (Ts + kp).
  ComplementaryOptions o;
  ComplementaryFilter cf(o);
  InclinometerMeasurement i0{0, 0.0, 0.0};
  cf.process(ImuMeasurement{0, Vector3d::Zero(), Vector3d(0, 0, -kGravity)});
  cf.process(i0);
  const int n = 100;
  for (int k = 1; k <= n; ++k) {
    const TimeNs t = k * s_to_ns(o.Ts_s);
    cf.process(ImuMeasurement{t, Vector3d::Zero(), Vector3d(0, 0, -kGravity)});
    cf.process(InclinometerMeasurement{t, 0.1, -0.2});
  }
  const double a = o.kp_roll_pitch_s / (o.Ts_s + o.kp_roll_pitch_s);
  EXPECT_NEAR(cf.estimate().x(S::kRoll), 0.1 * (1.0 - std::pow(a, n)), 1e-12);
  EXPECT_NEAR(cf.estimate().x(S::kPitch), -0.2 * (1.0 - std::pow(a, n)), 1e-12);
}

TEST(ComplementaryFilter, TracksAttitudeOnSimulatedData) {
  EkfOptions eo = test::matched_options();
  test::SimConfig c;
  c.duration_s = 20.0;
  c.seed = 21;
  c.disturbed = true;
  const auto sim = test::simulate(eo, c);
  ComplementaryFilter cf;
  std::vector<double> err;
  for (std::size_t k = 0; k < sim.size(); ++k) {
    test::feed(cf, sim[k]);
    if (k > 1000) {
      const Estimate e = cf.estimate();
      err.push_back(std::abs(e.x(S::kRoll) - sim[k].x(S::kRoll)));
      err.push_back(std::abs(core::wrap_angle(e.x(S::kYaw) - sim[k].x(S::kYaw))));
    }
  }
  std::sort(err.begin(), err.end());
  // The CF's error is dominated by the inclinometer noise filtered by a first-order low pass
  // (std ~ sigma_i * sqrt((1-a)/(1+a)) ~ 0.05 sigma_i) plus gyro drift; 1 deg is a loose bound
  // that a sign or rate-transform mistake breaks.
  EXPECT_LT(err[err.size() * 95 / 100], deg2rad(1.0));
  EXPECT_EQ(cf.counters().imu.applied, sim.size());
}

} // namespace
} // namespace asvnav::filter
