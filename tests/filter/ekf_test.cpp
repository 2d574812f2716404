// EKF behaviour on model-matched simulated data (model_sim.h): bias estimation, GNSS outage
// and re-convergence, outlier gating, bad input, late measurements, initialisation.
#include <gtest/gtest.h>

#include <limits>

#include "asvnav/core/error.h"
#include "asvnav/filter/ekf.h"
#include "model_sim.h"
#include "test_support.h"

namespace asvnav::filter {
namespace {

using S = StateID;

TEST(Ekf, EstimatesConstantImuBiasesWithinThreeSigma) {
  // Gyro bias 10 deg/h and accelerometer bias 5 mg on every axis, initial bias estimate zero.
  EkfOptions o = test::matched_options();
  test::SimConfig c;
  c.duration_s = 120.0;
  c.seed = 4;
  c.disturbed = true;
  c.gyro_bias = Vector3d::Constant(deg_per_h_to_rad_per_s(10.0));
  c.accel_bias = Vector3d::Constant(mg_to_m_per_s2(5.0));
  o.gyro_bias_rw_rad_s_per_sqrt_s = 0.0; // the truth's biases are constant
  o.accel_bias_rw_m_s2_per_sqrt_s = 0.0;
  EkfOptions filter_opt = o;
  filter_opt.gyro_bias_rw_rad_s_per_sqrt_s = 5e-7;
  filter_opt.accel_bias_rw_m_s2_per_sqrt_s = 5e-5;
  const auto sim = test::simulate(o, c);
  Ekf f = test::start_ekf(filter_opt, sim[0], 4);
  for (std::size_t k = 1; k < sim.size(); ++k)
    test::feed(f, sim[k]);
  const Estimate e = f.estimate();
  for (int i = 0; i < 6; ++i) {
    const int s = S::kGyroBias + i;
    const double err = e.x(s) - sim.back().x(s);
    EXPECT_LT(std::abs(err), 3.0 * e.sigma(s)) << "bias state " << i;
    // The uncertainty must have shrunk well below the initial one (else "within 3 sigma" would
    // be empty).
    EXPECT_LT(e.sigma(s), 0.5 * std::sqrt(f.initial_covariance()(s, s))) << "bias state " << i;
  }
}

TEST(Ekf, OutageDeadReckonsInsideThreeSigmaAndReconverges) {
  EkfOptions o = test::matched_options();
  test::SimConfig c;
  c.duration_s = 60.0;
  c.seed = 5;
  c.outage_start_s = 15.0;
  c.outage_end_s = 45.0;
  const auto sim = test::simulate(o, c);
  Ekf f = test::start_ekf(o, sim[0], 5);
  double sigma_before = 0.0;
  bool saw_dr = false;
  int outside = 0, dr_epochs = 0;
  double reconverged_at = -1.0;
  for (std::size_t k = 1; k < sim.size(); ++k) {
    test::feed(f, sim[k]);
    const double t = ns_to_s(sim[k].t_ns);
    const Estimate e = f.estimate();
    const Vector2d err = (e.x - sim[k].x).segment<2>(S::kPos);
    if (t < c.outage_start_s)
      sigma_before = e.sigma(S::kPos);
    if (e.mode == Mode::kDeadReckoning) {
      saw_dr = true;
      ++dr_epochs;
      EXPECT_GT(e.time_since_fix_s, o.dead_reckoning_after_s);
      for (int i = 0; i < 2; ++i)
        outside += std::abs(err(i)) > 3.0 * e.sigma(S::kPos + i);
    }
    if (t >= c.outage_end_s && reconverged_at < 0 && e.mode == Mode::kAided &&
        e.sigma(S::kPos) < 2.0 * sigma_before && err.norm() < 3.0 * e.sigma(S::kPos) * 1.5)
      reconverged_at = t;
  }
  EXPECT_TRUE(saw_dr);
  EXPECT_EQ(f.counters().outages, 1u);
  EXPECT_NEAR(f.counters().outage_time_s, 30.0 - o.dead_reckoning_after_s, 0.3);
  // A 3-sigma bound per axis holds 99.7 % of the time for a consistent filter; allow 1 %.
  EXPECT_LT(outside, 0.01 * 2 * dr_epochs + 1);
  ASSERT_GT(reconverged_at, 0.0);
  EXPECT_LT(reconverged_at - c.outage_end_s, 5.0);
  EXPECT_EQ(f.counters().gnss_position.rejected_gate, 0u); // no lock-out after the outage
}

TEST(Ekf, GatesPositionAndHeadingOutliers) {
  EkfOptions o = test::matched_options();
  test::SimConfig c;
  c.duration_s = 20.0;
  c.seed = 6;
  auto sim = test::simulate(o, c);
  auto bad = sim;
  std::size_t k_pos = 0, k_head = 0;
  for (std::size_t k = 0; k < bad.size(); ++k) {
    const double t = ns_to_s(bad[k].t_ns);
    if (bad[k].has_gnss && k_pos == 0 && t > 10.0) {
      bad[k].gnss.p_n_m(0) += 10.0;
      k_pos = k;
    } else if (bad[k].has_gnss && k_head == 0 && t > 12.0) {
      bad[k].gnss.heading_rad = core::wrap_angle(bad[k].gnss.heading_rad + deg2rad(20.0));
      k_head = k;
    }
  }
  Ekf clean = test::start_ekf(o, sim[0], 6), dirty = test::start_ekf(o, bad[0], 6);
  for (std::size_t k = 1; k < sim.size(); ++k) {
    test::feed(clean, sim[k]);
    test::feed(dirty, bad[k]);
    if (k == k_pos || k == k_head) {
      const Estimate ec = clean.estimate(), ed = dirty.estimate();
      for (int i = 0; i < kModelStates; ++i)
        EXPECT_LT(std::abs(ed.x(i) - ec.x(i)), ed.sigma(i) + 1e-12) << "state " << i;
      EXPECT_GT(k == k_pos ? ed.nis_gnss_position : ed.nis_gnss_heading, 100.0);
    }
  }
  EXPECT_EQ(dirty.counters().gnss_position.rejected_gate, 1u);
  EXPECT_EQ(dirty.counters().gnss_heading.rejected_gate, 1u);
  EXPECT_EQ(clean.counters().gnss_position.rejected_gate, 0u);
  const Estimate e = dirty.estimate();
  EXPECT_LT(std::abs(e.x(S::kPos) - sim.back().x(S::kPos)), 3.0 * e.sigma(S::kPos));
}

TEST(Ekf, ZeroModelErrorSigmaFreezesThoseStatesAndKeepsUpdating) {
  // Model-error sigmas of zero switch the model-error states off (zero covariance): every
  // update must still be applied (a zero prior variance is no numerical failure), and the
  // frozen states stay exactly zero.
  EkfOptions o = test::matched_options();
  o.model_error_accel_sigma_m_s2 = 0.0;
  o.model_error_heave_sigma_m_s2 = 0.0;
  o.model_error_roll_pitch_sigma_rad_s2 = 0.0;
  o.model_error_yaw_sigma_rad_s2 = 0.0;
  test::SimConfig c;
  c.duration_s = 5.0;
  c.seed = 9;
  const auto sim = test::simulate(o, c);
  Ekf f = test::start_ekf(o, sim[0], 9);
  for (std::size_t k = 1; k < sim.size(); ++k)
    test::feed(f, sim[k]);
  EXPECT_EQ(f.counters().covariance_repairs, 0u);
  EXPECT_EQ(f.counters().imu.applied, sim.size() - 1);
  EXPECT_EQ(f.counters().gnss_position.rejected_invalid, 0u);
  for (int i = 0; i < kModelErrorStates; ++i) {
    // The initial draw (draw_initial regularises P0 by 1e-30 I) starts them at ~1e-15; the
    // filter only lets them decay.
    EXPECT_LT(std::abs(f.x()(S::kModelError + i)), 1e-14) << i;
    EXPECT_EQ(f.P()(S::kModelError + i, S::kModelError + i), 0.0) << i;
  }
}

TEST(Ekf, ReacquiresAfterPersistentJump) {
  // A persistent 10 m shift (e.g. a new RTK base) is rejected reacquire_after times, then
  // accepted: the gate must not lock out fixes for ever.
  EkfOptions o = test::matched_options();
  test::SimConfig c;
  c.duration_s = 20.0;
  c.seed = 7;
  auto sim = test::simulate(o, c);
  for (auto& e : sim)
    if (e.has_gnss && ns_to_s(e.t_ns) > 10.0)
      e.gnss.p_n_m(0) += 10.0;
  Ekf f = test::start_ekf(o, sim[0], 7);
  for (std::size_t k = 1; k < sim.size(); ++k)
    test::feed(f, sim[k]);
  EXPECT_EQ(f.counters().gnss_position.rejected_gate,
            static_cast<std::uint64_t>(o.reacquire_after));
  EXPECT_GE(f.counters().gnss_position.reacquisitions, 1u);
  const Estimate e = f.estimate();
  EXPECT_NEAR(e.x(S::kPos) - sim.back().x(S::kPos), 10.0, 3.0 * e.sigma(S::kPos) + 0.05);
}

TEST(Ekf, RejectsAndCountsBadInput) {
  EkfOptions o = test::matched_options();
  test::SimConfig c;
  c.duration_s = 5.0;
  c.seed = 8;
  const auto sim = test::simulate(o, c);
  Ekf f = test::start_ekf(o, sim[0], 8);
  std::uint64_t nan_imu = 0, back_imu = 0, dup_imu = 0, nan_gnss = 0, dup_gnss = 0, nan_incl = 0;
  for (std::size_t k = 1; k < sim.size(); ++k) {
    test::feed(f, sim[k]);
    if (k % 50 == 0) {
      ImuMeasurement m = sim[k].imu;
      EXPECT_EQ(f.process(m), Status::kRejectedTime); // duplicate
      ++dup_imu;
      m.t_ns -= 3 * s_to_ns(o.Ts_s);
      EXPECT_EQ(f.process(m), Status::kRejectedTime); // backwards
      ++back_imu;
      ImuMeasurement n = sim[k].imu;
      n.t_ns += 1;
      n.gyro_rad_s(1) = std::numeric_limits<double>::quiet_NaN();
      EXPECT_EQ(f.process(n), Status::kRejectedInvalid);
      ++nan_imu;
      n.gyro_rad_s(1) = 0;
      n.accel_m_s2(2) = std::numeric_limits<double>::infinity();
      EXPECT_EQ(f.process(n), Status::kRejectedInvalid);
      ++nan_imu;
      InclinometerMeasurement i = sim[k].incl;
      i.t_ns += 1;
      i.pitch_rad = std::numeric_limits<double>::quiet_NaN();
      EXPECT_EQ(f.process(i), Status::kRejectedInvalid);
      ++nan_incl;
    }
    if (sim[k].has_gnss && k % 200 == 0) {
      EXPECT_EQ(f.process(sim[k].gnss), Status::kRejectedTime); // duplicate
      ++dup_gnss;
      GnssMeasurement g = sim[k].gnss;
      g.t_ns += s_to_ns(0.1);
      g.has_heading = g.has_velocity = false;
      g.p_n_m(1) = std::numeric_limits<double>::quiet_NaN();
      EXPECT_EQ(f.process(g), Status::kRejectedInvalid);
      ++nan_gnss;
    }
  }
  const Counters& n = f.counters();
  EXPECT_EQ(n.imu.rejected_invalid, nan_imu);
  EXPECT_EQ(n.imu.rejected_time, back_imu + dup_imu);
  EXPECT_EQ(n.inclinometer.rejected_invalid, nan_incl);
  EXPECT_EQ(n.gnss_position.rejected_time, dup_gnss);
  EXPECT_EQ(n.gnss_position.rejected_invalid, nan_gnss);
  EXPECT_GT(dup_gnss, 0u);
  EXPECT_TRUE(f.x().allFinite());
  EXPECT_TRUE(f.P().allFinite());
  const Estimate e = f.estimate();
  EXPECT_LT((e.x - sim.back().x).segment<2>(S::kPos).norm(), 0.1);
}

TEST(Ekf, GatedImuSampleLeavesThePredictedPrior) {
  // The 200 Hz step predicts into the epoch buffer and the IMU update reads its prior from
  // there; a gated IMU sample must leave exactly the prediction (state and covariance), not the
  // previous epoch's posterior.
  EkfOptions o = test::matched_options();
  test::SimConfig c;
  c.duration_s = 3.0;
  c.seed = 12;
  const auto sim = test::simulate(o, c);
  Ekf f = test::start_ekf(o, sim[0], 12);
  const std::size_t k_spike = 400;
  for (std::size_t k = 1; k < k_spike; ++k)
    test::feed(f, sim[k]);
  StateVector x = f.x();
  StateCov P = f.P();
  const auto& u = sim[k_spike - 1].thruster;
  f.process_model().predict(x, P, vessel::ThrusterInput{u.f_N, u.alpha_rad});
  ImuMeasurement m = sim[k_spike].imu;
  m.accel_m_s2(2) += 50.0; // 5 g: far outside the gate
  EXPECT_EQ(f.process(m), Status::kRejectedGate);
  EXPECT_EQ(f.counters().imu.rejected_gate, 1u);
  EXPECT_TRUE(f.P() == P) << "max diff " << (f.P() - P).cwiseAbs().maxCoeff();
  EXPECT_TRUE(f.x() == x) << "max diff " << (f.x() - x).cwiseAbs().maxCoeff();
  // And the filter goes on from there.
  for (std::size_t k = k_spike + 1; k < sim.size(); ++k)
    test::feed(f, sim[k]);
  EXPECT_EQ(f.counters().imu.rejected_gate, 1u);
  EXPECT_LT((f.x() - sim.back().x).segment<2>(S::kPos).norm(), 0.1);
}

TEST(Ekf, LateGnssIsAppliedAtItsOwnTime) {
  // The same data, GNSS delivered on time and 100 ms (20 steps) late: the buffer replays the
  // late fix at its own epoch, so both end in the same state (same operations, same order).
  EkfOptions o = test::matched_options();
  test::SimConfig c;
  c.duration_s = 10.0;
  c.seed = 9;
  const auto sim = test::simulate(o, c);
  Ekf on_time = test::start_ekf(o, sim[0], 9), late = test::start_ekf(o, sim[0], 9);
  std::vector<GnssMeasurement> queue;
  for (std::size_t k = 1; k < sim.size(); ++k) {
    test::feed(on_time, sim[k]);
    late.process(sim[k].imu);
    late.process(sim[k].incl);
    if (k >= 20 && sim[k - 20].has_gnss) {
      EXPECT_EQ(late.process(sim[k - 20].gnss), Status::kAppliedLate);
    }
    late.process(sim[k].thruster);
  }
  // Fixes of the last 20 epochs have not been delivered to `late`; compare before them.
  EXPECT_GT(late.counters().replays, 0u);
  // Every fix arrived late (the first one at the initial epoch).
  EXPECT_EQ(late.counters().gnss_position.applied_late, late.counters().gnss_position.applied);
  EXPECT_GT(late.counters().gnss_position.applied, 40u);
  // States differ only by the undelivered last fixes; compare with a loose bound.
  const Estimate a = on_time.estimate(), b = late.estimate();
  for (int i = 0; i < 3; ++i)
    EXPECT_LT(std::abs(a.x(i) - b.x(i)), 3.0 * b.sigma(i));
}

// Runs two filters from the same start over the simulation to epoch kend (default 239):
// `on_time` gets every measurement on time, `late` the fix of epoch kg (default 200, t = 1 s)
// `delay` steps late (default 15), before the next fix. Returns on_time's wave-noise scale at
// the fix.
double run_with_a_late_fix(Ekf& on_time, Ekf& late, const std::vector<test::SimEpoch>& sim,
                           std::size_t kg = 200, std::size_t delay = 15, std::size_t kend = 239,
                           Status expected = Status::kAppliedLate) {
  EXPECT_TRUE(sim[kg].has_gnss);
  double scale_at_fix = 0.0;
  for (std::size_t k = 1; k <= kend; ++k) {
    test::feed(on_time, sim[k]);
    if (k == kg)
      scale_at_fix = on_time.wave_noise_scale();
    late.process(sim[k].imu);
    late.process(sim[k].incl);
    if (sim[k].has_gnss && k != kg)
      late.process(sim[k].gnss);
    if (k == kg + delay) {
      EXPECT_EQ(late.process(sim[kg].gnss), expected);
    }
    late.process(sim[k].thruster);
  }
  return scale_at_fix;
}

// P0 = D (A A^T / n + I) D with A standard normal and D the filter's configured initial sigmas:
// correlated, positive definite.
StateCov correlated_covariance(const Ekf& f, core::RandomStream& rs) {
  Eigen::Matrix<double, kStateDim, kStateDim> A;
  for (int i = 0; i < kStateDim; ++i)
    for (int j = 0; j < kStateDim; ++j)
      A(i, j) = rs.normal();
  const StateVector d = f.initial_covariance().diagonal().cwiseSqrt();
  const StateCov C = A * A.transpose() / kStateDim + StateCov::Identity();
  return d.asDiagonal() * C * d.asDiagonal();
}

// The update kernels (U = P H^T over H's nonzeros, K by substitutions with the Cholesky factor
// of S, the Joseph form P - K U^T - (U - K S) K^T on the lower triangle) against the textbook
// update of thesis eq. 4.14-4.17 with dense Eigen products, from a dense random covariance: the
// inclinometer (M = 2) and a GNSS position fix (M = 3). The tolerance is rounding: each entry
// is a sum of 35 products, S's condition is below 1e3 here, so the two evaluations agree to
// about 35 * 2.2e-16 * 1e3 < 1e-11 relative to the largest entry of P.
TEST(Ekf, UpdateEqualsTheTextbookFormula) {
  const EkfOptions o = test::matched_options();
  Ekf f(vessel::falcon360t_defaults(), o);
  core::RandomStream rs(21, 1);
  StateVector x0 = StateVector::Zero();
  x0.head<12>() << 3.0, -2.0, 0.1, 0.05, -0.03, 2.9, 1.2, 0.1, 0.02, 0.01, -0.02, 0.05;
  x0(S::kHeaveRef) = 0.08;
  const StateCov P0 = correlated_covariance(f, rs);
  // The filter's state after one update from (x0, P0), and the NIS it reported, against the
  // textbook update with the innovation y, Jacobian H and noise R.
  auto expect_textbook = [&](const auto& y, const auto& H, const auto& R, double nis) {
    const auto S_ = (H * P0 * H.transpose() + R).eval();
    const double nis_ref = y.dot(S_.inverse() * y);
    EXPECT_LT(std::abs(nis - nis_ref), 1e-11 * nis_ref) << nis << " " << nis_ref;
    const auto K = (P0 * H.transpose() * S_.inverse()).eval();
    const StateVector xr = x0 + K * y;
    StateCov Pr = (StateCov::Identity() - K * H) * P0;
    Pr = (0.5 * (Pr + Pr.transpose())).eval();
    const StateVector& x = f.x();
    const StateCov& P = f.P();
    const double tol = 1e-11 * Pr.cwiseAbs().maxCoeff();
    EXPECT_LT((P - Pr).cwiseAbs().maxCoeff(), tol);
    EXPECT_LT((x - xr).cwiseAbs().maxCoeff(), 1e-11 * x.cwiseAbs().maxCoeff());
    EXPECT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), 0.0); // exactly symmetric
  };
  const TimeNs t0 = s_to_ns(10.0);
  {
    f.initialise(t0, x0, P0);
    MeasJacobian<2> H;
    const Vector2d h = h_inclinometer(x0, f.inclinometer_model(), &H);
    InclinometerMeasurement m;
    m.t_ns = t0;
    m.roll_rad = h(0) + 0.002;
    m.pitch_rad = h(1) - 0.001;
    ASSERT_EQ(f.process(m), Status::kApplied);
    const double s2 = o.inclinometer_noise_rad * o.inclinometer_noise_rad;
    expect_textbook(Vector2d(0.002, -0.001), H,
                    Eigen::Matrix2d(Vector2d::Constant(s2).asDiagonal()),
                    f.estimate().nis_inclinometer);
  }
  {
    f.initialise(t0, x0, P0);
    MeasJacobian<3> H;
    const Vector3d h = h_gnss_position(x0, o.gnss_lever_arm_b_m, &H);
    GnssMeasurement m;
    m.t_ns = t0;
    m.quality = FixQuality::kRtkFixed;
    m.has_position = true;
    const Vector3d dy(0.03, -0.02, 0.05);
    m.p_n_m = h + dy;
    m.sigma_north_m = m.sigma_east_m = 0.05;
    m.sigma_down_m = 0.08;
    ASSERT_EQ(f.process(m), Status::kApplied);
    const Eigen::Matrix3d R = Vector3d(0.05 * 0.05, 0.05 * 0.05, 0.08 * 0.08).asDiagonal();
    expect_textbook(dy, H, R, f.estimate().nis_gnss_position);
  }
}

// The 200 Hz step (prediction, then the 6-row IMU update, the kernels' hottest instantiation)
// against F P F^T + Q and the textbook update .
TEST(Ekf, ImuStepEqualsTheTextbookFormula) {
  EkfOptions o = test::matched_options();
  o.adaptive_wave_noise = false; // Q stays the model's
  Ekf f(vessel::falcon360t_defaults(), o);
  core::RandomStream rs(22, 1);
  StateVector x0 = StateVector::Zero();
  x0.head<18>() << 3.0, -2.0, 0.1, 0.05, -0.03, 2.9, 1.2, 0.1, 0.02, 0.01, -0.02, 0.05, 0.1, -0.05,
      0.02, 0.01, 0.02, -0.01;
  const StateCov P0 = correlated_covariance(f, rs);
  const TimeNs t0 = s_to_ns(10.0);
  f.initialise(t0, x0, P0);
  // The prior: one step of the model with the filter's input (none received: zero).
  StateVector xp;
  StateCov F;
  f.process_model().step(x0, vessel::ThrusterInput{}, xp, &F);
  xp(S::kYaw) = core::wrap_angle(xp(S::kYaw));
  const StateCov Pp = F * P0 * F.transpose() + f.process_model().Q();
  MeasJacobian<6> H;
  const Eigen::Matrix<double, 6, 1> h =
      h_imu(xp, o.imu_lever_arm_b_m, o.gravity_m_s2, o.earth_rate_n_rad_s, &H);
  Eigen::Matrix<double, 6, 1> y;
  y << 2e-4, -3e-4, 1e-4, 0.01, -0.005, 0.008;
  ImuMeasurement m;
  m.t_ns = t0 + s_to_ns(o.Ts_s);
  m.gyro_rad_s = h.head<3>() + y.head<3>();
  m.accel_m_s2 = h.tail<3>() + y.tail<3>();
  ASSERT_EQ(f.process(m), Status::kApplied);
  Eigen::Matrix<double, 6, 1> r;
  r.head<3>().setConstant(o.gyro_noise_rad_s * o.gyro_noise_rad_s);
  r.tail<3>().setConstant(o.accel_noise_m_s2 * o.accel_noise_m_s2);
  const Eigen::Matrix<double, 6, 6> S_ =
      H * Pp * H.transpose() + Eigen::Matrix<double, 6, 6>(r.asDiagonal());
  const double nis_ref = y.dot(S_.inverse() * y);
  EXPECT_LT(std::abs(f.estimate().nis_imu - nis_ref), 1e-10 * nis_ref);
  const Eigen::Matrix<double, kStateDim, 6> K = Pp * H.transpose() * S_.inverse();
  const StateVector xr = xp + K * y;
  StateCov Pr = (StateCov::Identity() - K * H) * Pp;
  Pr = (0.5 * (Pr + Pr.transpose())).eval();
  // Relative 1e-10: the dense reference's own rounding, through S^-1 of condition ~1e4.
  EXPECT_LT((f.P() - Pr).cwiseAbs().maxCoeff(), 1e-10 * Pr.cwiseAbs().maxCoeff());
  StateVector dxe = f.x() - xr;
  dxe(S::kYaw) = core::wrap_angle(dxe(S::kYaw));
  EXPECT_LT(dxe.cwiseAbs().maxCoeff(), 1e-10 * xr.cwiseAbs().maxCoeff());
  EXPECT_EQ((f.P() - f.P().transpose()).cwiseAbs().maxCoeff(), 0.0);
}

// Options built in code are checked as the loader's are: the Ekf constructor throws a
// ConfigError naming the bad option (NaN, negative noise, an unusable gate, a zero time
// constant, a NaN lever arm), and nothing else is wrong with the defaults.
TEST(Ekf, ConstructorRejectsBadOptionsByName) {
  const vessel::VesselParams v = vessel::falcon360t_defaults();
  EXPECT_NO_THROW(Ekf(v, EkfOptions{}));
  EXPECT_NO_THROW(validate(test::matched_options()));
  struct Case {
    const char* name;
    void (*bad)(EkfOptions&);
  };
  const Case cases[] = {
      {"Ts_s", [](EkfOptions& o) { o.Ts_s = kNaN; }},
      {"Ts_s", [](EkfOptions& o) { o.Ts_s = 0.0; }},
      {"pos_noise_m_per_sqrt_s", [](EkfOptions& o) { o.pos_noise_m_per_sqrt_s = -1e-3; }},
      {"rate_noise_rad_s_per_sqrt_s",
       [](EkfOptions& o) {
         o.rate_noise_rad_s_per_sqrt_s = std::numeric_limits<double>::infinity();
       }},
      {"model_error_roll_pitch_time_s",
       [](EkfOptions& o) { o.model_error_roll_pitch_time_s = 0.0; }},
      {"wave_noise_min_scale", [](EkfOptions& o) { o.wave_noise_min_scale = 0.0; }},
      {"gyro_noise_rad_s", [](EkfOptions& o) { o.gyro_noise_rad_s = 0.0; }},
      {"gnss_position_noise", [](EkfOptions& o) { o.gnss_position_noise[4].vertical_m = kNaN; }},
      {"gate_probability_imu", [](EkfOptions& o) { o.gate_probability_imu = 1.0; }},
      {"gate_probability_gnss", [](EkfOptions& o) { o.gate_probability_gnss = kNaN; }},
      {"reacquire_after", [](EkfOptions& o) { o.reacquire_after = 0; }},
      {"buffer_s", [](EkfOptions& o) { o.buffer_s = -0.1; }},
      {"gnss_lever_arm_b_m", [](EkfOptions& o) { o.gnss_lever_arm_b_m(1) = kNaN; }},
      {"inclinometer_colored_rate_per_s",
       [](EkfOptions& o) { o.inclinometer_colored_rate_per_s = -1.0; }},
      {"init_sigma_yaw_rad", [](EkfOptions& o) { o.init_sigma_yaw_rad = 0.0; }},
      {"gnss_min_quality", [](EkfOptions& o) { o.gnss_min_quality = FixQuality::kNone; }},
  };
  for (const Case& c : cases) {
    EkfOptions o;
    c.bad(o);
    try {
      Ekf f(v, o);
      ADD_FAILURE() << c.name << ": accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(c.name), std::string::npos) << e.what();
    }
  }
}

TEST(Ekf, LateReplayMatchesOnTimeExactly) {
  EkfOptions o = test::matched_options();
  test::SimConfig c;
  c.duration_s = 3.0;
  c.seed = 10;
  const auto sim = test::simulate(o, c);
  Ekf on_time = test::start_ekf(o, sim[0], 10), late = test::start_ekf(o, sim[0], 10);
  run_with_a_late_fix(on_time, late, sim);
  EXPECT_LT((on_time.x() - late.x()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((on_time.P() - late.P()).cwiseAbs().maxCoeff(), 1e-15);
}

// The same with the wave noise adapting during the replayed epochs (calm truth, a short window
// so the scale moves within the test): the replay recomputes the sea-state estimate epoch by
// epoch as the on-time run had it.
TEST(Ekf, LateReplayMatchesOnTimeExactlyWhileTheWaveNoiseAdapts) {
  EkfOptions o = test::matched_options();
  o.wave_noise_window_s = 0.2;
  EkfOptions truth = o;
  truth.model_error_roll_pitch_sigma_rad_s2 = 0.0;
  test::SimConfig c;
  c.duration_s = 3.0;
  c.seed = 10;
  const auto sim = test::simulate(truth, c);
  Ekf on_time = test::start_ekf(o, sim[0], 10), late = test::start_ekf(o, sim[0], 10);
  const double scale_at_fix = run_with_a_late_fix(on_time, late, sim);
  EXPECT_LT(scale_at_fix, 1.0);
  EXPECT_GT(scale_at_fix, o.wave_noise_min_scale); // still moving
  EXPECT_EQ(on_time.wave_noise_scale(), late.wave_noise_scale());
  EXPECT_LT((on_time.x() - late.x()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((on_time.P() - late.P()).cwiseAbs().maxCoeff(), 1e-15);
}

// A fix 15 epochs late and one at the oldest epoch the buffer still takes (100 epochs late)
// replay to exactly the on-time result; one epoch older is too late.
TEST(Ekf, LateReplayMatchesOnTimeExactlyUpToTheBufferLength) {
  EkfOptions o = test::matched_options();
  o.buffer_s = 0.5; // 101 epochs open to late measurements
  test::SimConfig c;
  c.duration_s = 3.0;
  c.seed = 13;
  c.gnss_period_s = 1.005; // fixes at epochs 0, 201, ...
  const auto sim = test::simulate(o, c);
  std::size_t kg = 1;
  while (!sim[kg].has_gnss)
    ++kg;
  for (std::size_t delay : {15u, 100u}) {
    SCOPED_TRACE(delay);
    Ekf on_time = test::start_ekf(o, sim[0], 13), late = test::start_ekf(o, sim[0], 13);
    run_with_a_late_fix(on_time, late, sim, kg, delay, kg + delay + 20);
    EXPECT_GT(late.counters().replays, 0u);
    EXPECT_LT((on_time.x() - late.x()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((on_time.P() - late.P()).cwiseAbs().maxCoeff(), 1e-15);
  }
  Ekf on_time = test::start_ekf(o, sim[0], 13), late = test::start_ekf(o, sim[0], 13);
  run_with_a_late_fix(on_time, late, sim, kg, 101, kg + 121, Status::kRejectedTooLate);
  EXPECT_EQ(late.counters().gnss_position.rejected_too_late, 1u);
  EXPECT_EQ(late.counters().replays, 0u);
}

// In real time every fix comes late. The filter keeps the prior at every fourth buffered epoch
// (Ekf::kCheckpointEvery), so a late fix replays from the checkpoint at or before its epoch:
// fixes every 41 epochs, each delivered 7 epochs late, replay 8 epochs each and the 0 to 3
// before them back to the checkpoint. The result is the on-time run's, exactly.
TEST(Ekf, LateFixReplaysFromTheCheckpointAtOrBeforeItsEpoch) {
  const EkfOptions o = test::matched_options();
  test::SimConfig c;
  c.duration_s = 3.0;
  c.seed = 14;
  c.gnss_period_s = 0.205; // fixes at epochs 41, 82, 123, ...
  const auto sim = test::simulate(o, c);
  constexpr std::size_t kDelay = 7;
  Ekf on_time = test::start_ekf(o, sim[0], 14), late = test::start_ekf(o, sim[0], 14);
  std::size_t n_fix = 0;
  std::uint64_t expected_replayed = 0;
  for (std::size_t k = 1; k < sim.size(); ++k) {
    test::feed(on_time, sim[k]);
    late.process(sim[k].imu);
    late.process(sim[k].incl);
    if (k > kDelay && sim[k - kDelay].has_gnss) {
      const std::size_t kf = k - kDelay;
      ++n_fix;
      expected_replayed += kDelay + 1 + kf % Ekf::kCheckpointEvery; // epoch kf is sim[kf]'s
      EXPECT_EQ(late.process(sim[kf].gnss), Status::kAppliedLate) << kf;
    }
    late.process(sim[k].thruster);
  }
  ASSERT_EQ(n_fix, 14u);
  EXPECT_EQ(late.counters().replays, 14u);
  EXPECT_EQ(late.counters().replayed_epochs, expected_replayed);
  EXPECT_GT(expected_replayed, 14u * (kDelay + 1)); // some fixes fall between checkpoints
  EXPECT_LT((on_time.x() - late.x()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((on_time.P() - late.P()).cwiseAbs().maxCoeff(), 1e-15);
}

// Inclinometer samples held back for 100 epochs (while fixes arrive on time at 20 Hz) and then
// delivered in order: each replays from the checkpoint at or before its own epoch, and the result
// is the on-time run's.
TEST(Ekf, LateSamplesReplayFromTheirOwnEpochs) {
  const EkfOptions o = test::matched_options();
  test::SimConfig c;
  c.duration_s = 1.0;
  c.seed = 15;
  c.gnss_period_s = 0.05;
  const auto sim = test::simulate(o, c);
  constexpr std::size_t kLate = 30, kAt = 130;
  ASSERT_TRUE(sim[kLate].has_gnss);
  Ekf on_time = test::start_ekf(o, sim[0], 15), late = test::start_ekf(o, sim[0], 15);
  for (std::size_t k = 1; k < sim.size(); ++k) {
    test::feed(on_time, sim[k]);
    late.process(sim[k].imu);
    if (k < kLate || k > kAt)
      late.process(sim[k].incl);
    if (k == kAt) {
      EXPECT_EQ(late.process(sim[kLate].incl), Status::kAppliedLate);
      EXPECT_EQ(late.counters().replayed_epochs, kAt - kLate + 1 + kLate % Ekf::kCheckpointEvery);
      for (std::size_t j = kLate + 1; j <= kAt; ++j)
        EXPECT_NE(late.process(sim[j].incl), Status::kRejectedTooLate) << j;
    }
    if (sim[k].has_gnss)
      late.process(sim[k].gnss);
    late.process(sim[k].thruster);
  }
  EXPECT_EQ(late.counters().replays, kAt - kLate);
  EXPECT_LT((on_time.x() - late.x()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((on_time.P() - late.P()).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Ekf, RejectsMeasurementOlderThanBuffer) {
  EkfOptions o = test::matched_options();
  o.buffer_s = 0.5;
  test::SimConfig c;
  c.duration_s = 3.0;
  c.seed = 11;
  const auto sim = test::simulate(o, c);
  Ekf f = test::start_ekf(o, sim[0], 11);
  for (std::size_t k = 1; k < sim.size(); ++k) {
    f.process(sim[k].imu);
    f.process(sim[k].thruster);
  }
  GnssMeasurement g = sim[200].gnss; // 2 s old
  ASSERT_TRUE(sim[200].has_gnss);
  EXPECT_EQ(f.process(g), Status::kRejectedTooLate);
  EXPECT_EQ(f.counters().gnss_position.rejected_too_late, 1u);
}

TEST(Ekf, InitialisesFromFirstFixHeadingAndInclinometer) {
  EkfOptions o = test::matched_options();
  test::SimConfig c;
  c.duration_s = 3.0;
  c.seed = 12;
  c.initial_yaw_rad = -3.1;
  const auto sim = test::simulate(o, c);
  Ekf f(vessel::falcon360t_defaults(), o);
  EXPECT_FALSE(f.initialised());
  EXPECT_EQ(f.process(sim[0].imu), Status::kNotInitialised);
  GnssMeasurement no_heading = sim[0].gnss;
  no_heading.has_heading = false;
  EXPECT_EQ(f.process(no_heading), Status::kNotInitialised); // no inclinometer yet
  EXPECT_EQ(f.process(sim[0].incl), Status::kNotInitialised);
  GnssMeasurement g = sim[40].gnss;
  ASSERT_TRUE(sim[40].has_gnss);
  g.has_heading = false;
  EXPECT_EQ(f.process(g), Status::kNotInitialised); // heading required
  g = sim[80].gnss;
  ASSERT_TRUE(sim[80].has_gnss);
  EXPECT_EQ(f.process(g), Status::kApplied);
  EXPECT_TRUE(f.initialised());
  EXPECT_NEAR(core::wrap_angle(f.x()(S::kYaw) - sim[80].x(S::kYaw)), 0.0,
              5 * o.gnss_heading_noise_rad);
  EXPECT_NEAR(f.x()(S::kRoll), sim[0].x(S::kRoll), 5 * o.inclinometer_noise_rad);
  for (std::size_t k = 1; k < sim.size(); ++k) {
    test::feed(f, sim[k]);
  }
  const Estimate e = f.estimate();
  EXPECT_EQ(e.mode, Mode::kAided);
  EXPECT_LT(std::abs(core::wrap_angle(e.x(S::kYaw) - sim.back().x(S::kYaw))), 3 * e.sigma(S::kYaw));
}

TEST(Ekf, FixQualitySetsPositionNoise) {
  // A float fix 0.5 m off is accepted with float noise; the same offset with fixed-RTK noise
  // is gated (innovation ~25 sigma).
  EkfOptions o = test::matched_options();
  test::SimConfig c;
  c.duration_s = 5.0;
  c.seed = 13;
  const auto sim = test::simulate(o, c);
  for (FixQuality q : {FixQuality::kRtkFloat, FixQuality::kRtkFixed}) {
    Ekf f = test::start_ekf(o, sim[0], 13);
    for (std::size_t k = 1; k < 520; ++k)
      test::feed(f, sim[k]);
    ASSERT_TRUE(sim[520].has_gnss);
    GnssMeasurement g = sim[520].gnss;
    g.quality = q;
    g.has_heading = g.has_velocity = false;
    g.p_n_m(0) += 0.5;
    f.process(sim[520].imu);
    const Status s = f.process(g);
    EXPECT_EQ(s, q == FixQuality::kRtkFloat ? Status::kApplied : Status::kRejectedGate);
  }
}

// A state at the Euler angles' singularity (pitch 90 deg) cannot be predicted: the EKF drops
// the estimate, counts a restart and starts again from the next fix with a heading, as at
// power-up, instead of stopping the system.
TEST(Ekf, PitchAtNinetyDegreesRestartsTheFilter) {
  const EkfOptions o = test::matched_options();
  Ekf f(vessel::falcon360t_defaults(), o);
  StateVector x0 = StateVector::Zero();
  x0(S::kPitch) = 0.5 * kPi;
  const TimeNs t0 = s_to_ns(1.0);
  f.initialise(t0, x0, f.initial_covariance());
  ImuMeasurement m;
  m.t_ns = t0 + s_to_ns(o.Ts_s);
  m.accel_m_s2 = Vector3d(0.0, 0.0, -o.gravity_m_s2);
  EXPECT_EQ(f.process(m), Status::kRejectedInvalid);
  EXPECT_FALSE(f.initialised());
  EXPECT_EQ(f.counters().restarts, 1u);
  // Level again: an inclinometer sample and a fix with heading initialise it.
  m.t_ns += s_to_ns(o.Ts_s);
  EXPECT_EQ(f.process(m), Status::kNotInitialised);
  EXPECT_EQ(f.process(InclinometerMeasurement{m.t_ns, 0.0, 0.0}), Status::kNotInitialised);
  EXPECT_EQ(f.process(test::fix_with_heading(m.t_ns)), Status::kApplied);
  EXPECT_TRUE(f.initialised());
  EXPECT_TRUE(f.estimate().x.allFinite());
}

} // namespace
} // namespace asvnav::filter
