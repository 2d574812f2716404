// Errors of one run at the evaluation epochs, on synthetic streams with known errors.
#include <gtest/gtest.h>

#include <cmath>

#include "asvnav/core/rotation.h"
#include "asvnav/core/units.h"
#include "asvnav/eval/run_evaluator.h"

using namespace asvnav;
using namespace asvnav::eval;

namespace {
// Truth: x = 1 m/s * t, y = 0.5 t, roll = 0.1 sin(t), yaw wrapping through +-pi.
TruthPoint truth(TimeNs t) {
  const double s = ns_to_s(t);
  TruthPoint p;
  p.t_ns = t;
  p.x(0) = s;
  p.x(1) = 0.5 * s;
  p.x(3) = 0.1 * std::sin(s);
  p.x(5) = kPi - 0.2 + 0.1 * s; // unwrapped, crosses pi at t = 2 s
  p.x(6) = 1.0;
  return p;
}
} // namespace

TEST(RunEvaluator, ErrorsOfKnownOffsets) {
  const std::size_t K = 31; // 0 .. 3 s at 10 Hz
  const Vector3d lever(-0.5, 0.0, -1.0);
  RunEvaluator ev(K, 10.0, lever);
  const TimeNs dt_truth = 500'000, dt_imu = 5'000'000, offset = 2'250'000;
  for (TimeNs t = 0; t <= 3 * kNsPerS; t += dt_truth)
    ev.add_truth(truth(t));
  for (TimeNs t = offset; t <= 3 * kNsPerS; t += dt_imu) {
    EstimatePoint e;
    e.t_ns = t;
    e.x = truth(t).x;
    e.x(0) += 0.01;                            // 1 cm north
    e.x(5) = core::wrap_angle(e.x(5) + 0.002); // heading +2 mrad, wrapped
    e.sigma.setConstant(0.01);
    e.nis[kNisImu] = 6.0 + 1e-9 * double(t); // distinct per output
    ev.add_estimate(0, e);
    AttitudePoint a{t, truth(t).x(3) - 0.003, 0.0, core::wrap_angle(truth(t).x(5)), true};
    ev.add_cf(a);
    ev.add_raw_inclinometer(t, truth(t).x(3) + 0.004, 0.0);
  }
  // GNSS at 5 Hz: the antenna position of the truth (roll and pitch nearly 0, lever rotated).
  for (TimeNs t = 0; t <= 3 * kNsPerS; t += 200'000'000) {
    const auto x = truth(t).x;
    const Vector3d p = x.head<3>() + core::R_nb(x(3), x(4), x(5)) * lever;
    ev.add_raw_position(t, p);
    ev.add_raw_heading(t, std::fmod(x(5) + 2 * kPi, 2 * kPi));
  }
  const RunRecord r = ev.finish();
  ASSERT_EQ(r.epochs, K);
  // Epoch 0 (t = 0): no EKF output yet at or before t = 0.
  const EstimatorRecord& ekf = r.estimators.at(0);
  EXPECT_TRUE(std::isnan(ekf.err[0 * kStateChannels + ch::kX]));
  for (std::size_t k = 1; k < K; ++k) {
    const double* e = &ekf.err[k * kStateChannels];
    EXPECT_NEAR(e[ch::kX], 0.01, 1e-12) << k; // the error at the output's own time
    EXPECT_NEAR(e[ch::kY], 0.0, 1e-12) << k;
    EXPECT_NEAR(e[ch::kYaw], 0.002, 1e-9) << k; // wrapped across +-pi
    EXPECT_NEAR(e[ch::kRoll], 0.0, 1e-6) << k;  // truth interpolated between 2 kHz samples
    EXPECT_NEAR(r.cf_err[k * kCfChannels + ch::kCfRoll], -0.003, 1e-6) << k;
    EXPECT_NEAR(r.cf_err[k * kCfChannels + ch::kCfYaw], 0.0, 1e-9) << k;
    // Raw inclinometer: interpolated to t_k, error 4 mrad (+ interpolation of sin over 5 ms);
    // after the last sample (k = 30) it is held.
    if (k + 1 < K) {
      EXPECT_NEAR(r.raw_err[k * kRawChannels + ch::kRawRoll], 0.004, 1e-5) << k;
    }
    // NEES position: (0.01 / 0.01)^2 = 1.
    EXPECT_NEAR(ekf.nees[kNeesPosition][k], 1.0, 1e-9);
  }
  // Raw GNSS moved to the CG with the raw attitude: the 4 mrad inclinometer roll error
  // rotates the 1 m vertical lever, so the expected error is (R_true - R_raw) lever; the rest
  // (interpolating the antenna track between 5 Hz fixes) is below 1 mm here.
  for (std::size_t k = 1; k + 1 < K; ++k) {
    const auto x = truth(TimeNs(k) * 100'000'000).x;
    const Vector3d d =
        (core::R_nb(x(3), x(4), x(5)) - core::R_nb(x(3) + 0.004, x(4), x(5))) * lever;
    EXPECT_NEAR(r.raw_err[k * kRawChannels + ch::kRawX], d(0), 1e-3) << k;
    EXPECT_NEAR(r.raw_err[k * kRawChannels + ch::kRawY], d(1), 1e-3) << k;
    EXPECT_NEAR(r.raw_err[k * kRawChannels + ch::kRawYaw], 0.0, 1e-9) << k;
  }
  // NIS binned into (t_{k-1}, t_k]: of the 20 IMU outputs in a 100 ms bin, the last one (one
  // sample per run and epoch).
  // Bin 5 is (0.4, 0.5] s; its last output is at 0.49725 s.
  EXPECT_EQ(ekf.nis_count[kNisImu][5], 1u);
  EXPECT_DOUBLE_EQ(ekf.nis_sum[kNisImu][5], 6.0 + 0.49725);
}

TEST(RunEvaluator, RawBeforeFirstSampleIsMissing) {
  RunEvaluator ev(5, 10.0, Vector3d::Zero());
  for (TimeNs t = 0; t <= 400'000'000; t += 500'000)
    ev.add_truth(truth(t));
  ev.add_raw_inclinometer(250'000'000, 0.0, 0.0);
  const auto r = ev.finish();
  EXPECT_TRUE(std::isnan(r.raw_err[2 * kRawChannels + ch::kRawRoll]));
  EXPECT_FALSE(std::isnan(r.raw_err[3 * kRawChannels + ch::kRawRoll]));
  EXPECT_TRUE(std::isnan(r.estimators.at(0).err[4 * kStateChannels])); // no EKF output at all
}

// Outputs formed after the run (the smoother's nodes) carry the truth at their own epochs, kept
// by a TruthHistory: a node 60 ms before an epoch, beyond the evaluator's 10 ms window, is
// compared with the truth at the node, not at the epoch.
TEST(RunEvaluator, OutputsWithTheirOwnTruth) {
  const std::size_t K = 21; // 0 .. 2 s at 10 Hz
  RunEvaluator ev(K, 10.0, Vector3d::Zero(), 2);
  TruthHistory history(300'000'000);
  for (TimeNs t = 0; t <= 2 * kNsPerS; t += 500'000) {
    ev.add_truth(truth(t));
    history.add(truth(t));
  }
  // The history holds the last 0.3 s only, and interpolates between its samples.
  Eigen::Matrix<double, 24, 1> x = Eigen::Matrix<double, 24, 1>::Zero();
  EXPECT_FALSE(history.at(1'600'000'000, x));
  ASSERT_TRUE(history.at(1'800'000'250, x));
  EXPECT_NEAR(x(0), 1.80000025, 1e-12);
  EXPECT_NEAR(x(3), 0.1 * std::sin(1.80000025), 1e-9);
  // Nodes every 0.1 s at 40 ms past the epochs (so 60 ms before the next): 1 cm north.
  for (TimeNs t = 40'000'000; t <= 2 * kNsPerS; t += 100'000'000) {
    EstimatePoint e;
    e.t_ns = t;
    e.x = truth(t).x;
    e.x(0) += 0.01;
    e.sigma.setConstant(0.01);
    ev.add_estimate(0, e, truth(t).x);
    ev.add_estimate(1, e); // the same without its truth: compared with the epoch's
  }
  const RunRecord r = ev.finish();
  for (std::size_t k = 1; k < K; ++k) {
    EXPECT_NEAR(r.estimators[0].err[k * kStateChannels + ch::kX], 0.01, 1e-12) << k;
    EXPECT_NEAR(r.estimators[0].err[k * kStateChannels + ch::kY], 0.0, 1e-12) << k;
    // Without: 60 ms of the truth's 1 m/s north and 0.5 m/s east are in the error.
    EXPECT_NEAR(r.estimators[1].err[k * kStateChannels + ch::kX], 0.01 - 0.06, 1e-9) << k;
  }
}
