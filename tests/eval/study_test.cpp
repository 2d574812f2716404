// The study reduction on synthetic runs whose error distributions are known.
#include <gtest/gtest.h>

#include <cmath>

#include "asvnav/core/error.h"
#include "asvnav/core/random.h"
#include "asvnav/core/units.h"
#include "asvnav/eval/montecarlo.h"
#include "asvnav/eval/study.h"

using namespace asvnav;
using namespace asvnav::eval;

namespace {
// Gaussian errors: EKF sigma s_ekf on every channel (in SI), raw 10 times larger; the EKF
// reports its sigma correctly, so NEES is chi-square(3).
RunRecord synthetic_run(std::size_t i, std::size_t K, double s_ekf) {
  auto rng = run_stream(99, i);
  RunRecord r;
  r.allocate(K);
  for (std::size_t k = 0; k < K; ++k) {
    double nees[3] = {0, 0, 0};
    for (int c = 0; c < kStateChannels; ++c) {
      const double e = rng.normal(0.0, s_ekf);
      r.estimators[0].err[k * kStateChannels + c] = e;
      r.estimators[0].sigma[k * kStateChannels + c] = s_ekf;
      if (c < 9)
        nees[c / 3] += (e / s_ekf) * (e / s_ekf);
    }
    r.estimators[0].cov_xy[k] = 0.0;
    // NEES blocks: position 0..2, attitude 3..5, velocity 6..8
    for (int b = 0; b < 3; ++b)
      r.estimators[0].nees[b][k] = nees[b];
    for (int c = 0; c < kCfChannels; ++c)
      r.cf_err[k * kCfChannels + c] = rng.normal(0.0, 3 * s_ekf);
    for (int c = 0; c < kRawChannels; ++c)
      r.raw_err[k * kRawChannels + c] = rng.normal(0.0, 10 * s_ekf);
    double nis = 0;
    for (int d = 0; d < 2; ++d)
      nis += std::pow(rng.normal(), 2);
    r.estimators[0].nis_sum[kNisInclinometer][k] = nis;
    r.estimators[0].nis_count[kNisInclinometer][k] = 1;
  }
  r.timing.filter_s = 1.0;
  r.counters = {{"gate_rejections", 2.0}};
  return r;
}
} // namespace

TEST(Study, ThuFromKnownGaussianErrors) {
  const std::size_t K = 100, N = 60;
  StudyOptions opt;
  opt.eval_rate_hz = 10.0;
  opt.convergence_time_s = 2.0; // k >= 20 pooled
  StudyAccumulator acc(opt, K, N);
  const double s = 1e-3; // 1 mm / 1 mrad
  for (std::size_t i = 0; i < N; ++i)
    acc.add(i, synthetic_run(i, K, s));
  const auto R = acc.finish();
  ASSERT_EQ(R.estimators.size(), 1u);
  const EstimatorResult& ekf = R.estimators[0];
  EXPECT_EQ(ekf.name, "ekf");
  EXPECT_EQ(R.runs, N);
  EXPECT_EQ(R.epochs, K);
  // Pooled |e| p95 of N(0, s^2): 1.95996 s, with n = 60 * 80 = 4800 samples, SE = sqrt(p (1-p)
  // / n) / (2 phi(1.96)) s = 0.0270 s; tolerance 4 SE.
  const double se = std::sqrt(0.95 * 0.05 / 4800.0) / (2 * 0.0584409443) * s;
  EXPECT_EQ(ekf.channels[ch::kRoll].summary.samples, 4800u);
  EXPECT_NEAR(ekf.thu.roll_p95_rad, 1.959964 * s, 4 * se);
  EXPECT_NEAR(ekf.channels[ch::kRoll].summary.predicted_sigma, s, 1e-15);
  // Horizontal |e| of an isotropic 2-D Gaussian: Rayleigh p95 = s sqrt(-2 ln 0.05) = 2.4477 s.
  EXPECT_NEAR(ekf.thu.horizontal_p95_m, 2.447747 * s, 0.1 * s);
  // THU95 is eq. 1.3 of the pooled p95 values.
  const auto t = thu(opt.geometry, ekf.thu.roll_p95_rad, ekf.thu.pitch_p95_rad,
                     ekf.thu.heading_p95_rad, ekf.thu.horizontal_p95_m);
  EXPECT_DOUBLE_EQ(ekf.thu.thu95.total_m, t.total_m);
  EXPECT_LT(ekf.thu.thu95.total_m, R.cf_thu.thu95.total_m);
  EXPECT_LT(R.cf_thu.thu95.total_m, R.raw_thu.thu95.total_m);
  // The covariance THU equals eq. 1.3 at z sigma for every epoch.
  const auto tc = thu_from_covariance(opt.geometry, s * s, s * s, s * s, s * s, s * s, 0, 0.95);
  EXPECT_NEAR(ekf.cov_thu95[50], tc.total_m, 1e-12);
  // Consistent synthetic filter: the NEES averages of N runs lie inside their 95 % bounds at
  // about 95 % of the 80 epochs (binomial SE 0.024; the smallest of three blocks within 4 SE).
  EXPECT_NEAR(ekf.nees_fraction_inside, 0.95, 0.1);
  EXPECT_NEAR(ekf.nis[kNisInclinometer].fraction_inside, 0.95, 0.1);
  EXPECT_NEAR(ekf.nees[kNeesPosition].overall_mean, 3.0, 4 * std::sqrt(6.0 / 4800));
  EXPECT_DOUBLE_EQ(ekf.estimated_fraction, 1.0);
  ASSERT_EQ(R.requirements.size(), 4u);
  EXPECT_TRUE(R.all_pass);
  EXPECT_DOUBLE_EQ(R.timing.filter_s, double(N));
  ASSERT_EQ(R.counters.size(), 1u);
  EXPECT_DOUBLE_EQ(R.counters[0].second, 2.0 * N);
  ASSERT_EQ(R.t_s.size(), K);
  EXPECT_DOUBLE_EQ(R.t_s[10], 1.0);
}

TEST(Study, LargeErrorsFailTheRequirements) {
  StudyOptions opt;
  StudyAccumulator acc(opt, 200, 10);
  for (std::size_t i = 0; i < 10; ++i)
    acc.add(i, synthetic_run(i, 200, deg2rad(0.5)));
  const auto R = acc.finish();
  EXPECT_FALSE(R.all_pass);
  EXPECT_FALSE(R.requirements[1].pass); // THU
  EXPECT_FALSE(R.requirements[2].pass); // roll/pitch
}

TEST(Study, RejectsOutOfOrderAndMisshapenRuns) {
  StudyOptions opt;
  StudyAccumulator acc(opt, 10, 3);
  EXPECT_THROW(acc.add(1, synthetic_run(1, 10, 1e-3)), DomainError);
  EXPECT_THROW(acc.add(0, synthetic_run(0, 11, 1e-3)), DomainError);
  acc.add(0, synthetic_run(0, 10, 1e-3));
}

TEST(Study, MissingEstimatesCountAgainstRequirementA) {
  StudyOptions opt;
  opt.convergence_time_s = 0.0;
  StudyAccumulator acc(opt, 10, 1);
  auto r = synthetic_run(0, 10, 1e-3);
  r.estimators[0].err[3 * kStateChannels + ch::kYaw] = std::nan("");
  acc.add(0, std::move(r));
  const auto R = acc.finish();
  EXPECT_DOUBLE_EQ(R.estimators[0].estimated_fraction, 0.9);
  EXPECT_DOUBLE_EQ(R.requirements[0].value, 0.9);
  EXPECT_FALSE(R.requirements[0].pass);
}

// The outage figures on a made-up error history at 10 Hz: 2 cm before the outage (20-50 s),
// growing by 1 cm per epoch inside it, then 5 cm falling 1.5 cm per epoch to 2 cm. The drift
// is the last epoch inside the outage (49.9 s: 2 + 299 cm); the error is back within twice the
// level before (4 cm) at 50.1 s (3.5 cm), 0.1 s after the outage's end.
TEST(Study, OutageDriftAndReconvergence) {
  const double rate = 10.0;
  std::vector<double> h(1000);
  for (std::size_t k = 0; k < h.size(); ++k) {
    const double t = static_cast<double>(k) / rate;
    if (t < 20.0 - 1e-9)
      h[k] = 0.02;
    else if (t < 50.0 - 1e-9)
      h[k] = 0.02 + 0.01 * static_cast<double>(k - 200);
    else
      h[k] = std::max(0.02, 0.05 - 0.015 * static_cast<double>(k - 500));
  }
  const auto r = outage_results(h, rate, {sim::TimeWindow{20.0, 50.0}});
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(r[0].drift_m, 0.02 + 2.99, 1e-12);
  EXPECT_NEAR(r[0].reconvergence_s, 0.1, 1e-9);
  // Never back within the run: NaN; an outage beyond the run: no figures.
  std::vector<double> stuck = h;
  for (std::size_t k = 500; k < stuck.size(); ++k)
    stuck[k] = 1.0;
  EXPECT_TRUE(std::isnan(outage_results(stuck, rate, {{20.0, 50.0}})[0].reconvergence_s));
  const auto beyond = outage_results(h, rate, {{200.0, 260.0}});
  EXPECT_TRUE(std::isnan(beyond[0].drift_m));
}

namespace {
// THU of eq. 1.1-1.3 written out (docs/evaluation.md, "THU"): tilt d tan(S/2 + |a|) - d tan(S/2)
// per axis, heading chord 2 d tan(S/2) tan(|b| / 2), plus the horizontal error.
double thu_by_hand(const SurveyGeometry& g, double roll, double pitch, double heading,
                   double horizontal) {
  const double d = g.depth_m, half = g.swath_angle_rad / 2;
  const auto tilt = [&](double a) { return d * std::tan(half + std::abs(a)) - d * std::tan(half); };
  return std::hypot(tilt(roll), tilt(pitch)) + 2 * d * std::tan(half) * std::tan(heading / 2) +
         horizontal;
}

// Two full estimators in one run of K = 101 epochs at 10 Hz: "ekf" is perfect (zero errors,
// sigma 1 mm / 1 mrad, NEES and inclinometer NIS 0), "ins" has the error k u at epoch k on roll
// and pitch, 2 k u on yaw, 3 k u north and 4 k u east (horizontal 5 k u), with alternating
// signs, sigma 2 mm / 2 mrad, every NEES block 3 and inclinometer NIS 2.
constexpr std::size_t kTwoK = 101;
constexpr double kU = 1e-4;
RunRecord two_estimator_run() {
  RunRecord r;
  r.allocate(kTwoK, 2);
  EstimatorRecord& ekf = r.estimators[0];
  EstimatorRecord& ins = r.estimators[1];
  for (std::size_t k = 0; k < kTwoK; ++k) {
    const double sign = k % 2 ? -1.0 : 1.0, e = sign * static_cast<double>(k) * kU;
    for (int c = 0; c < kStateChannels; ++c) {
      ekf.err[k * kStateChannels + c] = 0.0;
      ekf.sigma[k * kStateChannels + c] = 1e-3;
      ins.err[k * kStateChannels + c] = 0.0;
      ins.sigma[k * kStateChannels + c] = 2e-3;
    }
    double* ie = &ins.err[k * kStateChannels];
    ie[ch::kX] = 3 * e;
    ie[ch::kY] = 4 * e;
    ie[ch::kRoll] = e;
    ie[ch::kPitch] = e;
    ie[ch::kYaw] = 2 * e;
    ekf.cov_xy[k] = ins.cov_xy[k] = 0.0;
    for (int b = 0; b < kNeesBlocks; ++b) {
      ekf.nees[b][k] = 0.0;
      ins.nees[b][k] = 3.0;
    }
    ekf.nis_sum[kNisInclinometer][k] = 0.0;
    ins.nis_sum[kNisInclinometer][k] = 2.0;
    ekf.nis_count[kNisInclinometer][k] = ins.nis_count[kNisInclinometer][k] = 1;
  }
  return r;
}

StudyOptions two_estimator_options(const std::string& verdict) {
  StudyOptions opt;
  opt.eval_rate_hz = 10.0;
  opt.convergence_time_s = 0.0; // every epoch pooled
  opt.estimators = {std::string("ekf"), std::string("ins")};
  opt.verdict_estimator = verdict;
  opt.gnss_outages = {sim::TimeWindow{2.0, 5.0}};
  return opt;
}
} // namespace

// Each estimator's figures come from its own errors. The INS's |errors| are 0, 1, ..., 100
// times their step: the type-7 p95 of 101 equally spaced values is the value of index
// 100 * 0.95 = 95, the p99 that of index 99.
TEST(Study, TwoEstimatorsKeepTheirOwnFigures) {
  const StudyOptions opt = two_estimator_options("ekf");
  StudyAccumulator acc(opt, kTwoK, 1);
  acc.add(0, two_estimator_run());
  const StudyResult R = acc.finish();
  ASSERT_EQ(R.estimators.size(), 2u);
  const EstimatorResult& ekf = R.estimators[0];
  const EstimatorResult& ins = R.estimators[1];
  EXPECT_EQ(ekf.name, "ekf");
  EXPECT_EQ(ins.name, "ins");
  ASSERT_EQ(ins.channels.size(), std::size_t(kStateChannels));

  // The perfect EKF.
  EXPECT_EQ(ekf.thu.roll_p95_rad, 0.0);
  EXPECT_EQ(ekf.thu.horizontal_p95_m, 0.0);
  EXPECT_EQ(ekf.thu.thu95.total_m, 0.0);
  EXPECT_EQ(ekf.channels[ch::kX].summary.abs_max, 0.0);

  // The INS.
  const double tol = 1e-12;
  EXPECT_NEAR(ins.thu.roll_p95_rad, 95 * kU, tol);
  EXPECT_NEAR(ins.thu.pitch_p95_rad, 95 * kU, tol);
  EXPECT_NEAR(ins.thu.heading_p95_rad, 2 * 95 * kU, tol);
  EXPECT_NEAR(ins.thu.horizontal_p95_m, 5 * 95 * kU, tol);
  EXPECT_NEAR(ins.thu.roll_p99_rad, 99 * kU, tol);
  EXPECT_NEAR(ins.horizontal.abs_max, 5 * 100 * kU, tol);
  EXPECT_NEAR(ins.channels[ch::kX].summary.abs_max, 3 * 100 * kU, tol);
  EXPECT_NEAR(ins.thu.thu95.total_m,
              thu_by_hand(opt.geometry, 95 * kU, 95 * kU, 2 * 95 * kU, 5 * 95 * kU), 1e-9);
  EXPECT_NEAR(ins.thu.thu99.total_m,
              thu_by_hand(opt.geometry, 99 * kU, 99 * kU, 2 * 99 * kU, 5 * 99 * kU), 1e-9);

  // Covariance THU95 of each estimator from its own sigma s: roll, pitch, heading at 1.95996 s,
  // horizontal (isotropic) at s sqrt(-2 ln 0.05) = 2.44775 s. Tolerance: the quantiles to 6
  // digits.
  for (const auto& [E, s] : {std::pair{&ekf, 1e-3}, std::pair{&ins, 2e-3}}) {
    const double z = 1.959964, r = std::sqrt(-2 * std::log(0.05));
    EXPECT_NEAR(E->cov_thu95[50], thu_by_hand(opt.geometry, z * s, z * s, z * s, r * s), 1e-5)
        << E->name;
    EXPECT_NEAR(E->channels[ch::kRoll].summary.predicted_sigma, s, 1e-15) << E->name;
  }

  // NEES and NIS: one run, so the bounds are those of one chi-square(n) value, [0.216, 9.35]
  // for n = 3 and [0.0506, 7.38] for n = 2 at 95 %: 0 lies outside, 3 and 2 inside.
  EXPECT_EQ(ekf.nees_fraction_inside, 0.0);
  EXPECT_EQ(ins.nees_fraction_inside, 1.0);
  EXPECT_EQ(ekf.nees[kNeesVelocity].overall_mean, 0.0);
  EXPECT_EQ(ins.nees[kNeesVelocity].overall_mean, 3.0);
  EXPECT_EQ(ekf.nis[kNisInclinometer].fraction_inside, 0.0);
  EXPECT_EQ(ins.nis[kNisInclinometer].fraction_inside, 1.0);
  EXPECT_EQ(ins.nis[kNisInclinometer].overall_mean, 2.0);

  // The outage 2-5 s: the drift is the error at its last epoch (49); the INS never comes back
  // within twice the p95 of its errors before the outage (an infinite re-convergence time), the
  // perfect EKF at once.
  EXPECT_EQ(R.outages, 1u);
  EXPECT_EQ(ekf.outage_drift_p95_m, 0.0);
  EXPECT_NEAR(ins.outage_drift_p95_m, 5 * 49 * kU, tol);
  EXPECT_NEAR(ins.outage_drift_max_m, 5 * 49 * kU, tol);
  EXPECT_EQ(ekf.outage_reconvergence_p95_s, 0.0);
  EXPECT_EQ(ins.outage_reconvergence_p95_s, kInf);

  // runs.csv: each estimator's columns under its prefix, in the estimators' order.
  ASSERT_EQ(R.run_rows.size(), 1u);
  const auto column = [&](const std::string& name) {
    for (std::size_t c = 0; c < R.run_columns.size(); ++c)
      if (R.run_columns[c] == name)
        return R.run_rows[0].at(c);
    ADD_FAILURE() << "no column " << name;
    return kNaN;
  };
  EXPECT_EQ(R.run_columns.front(), "run");
  EXPECT_EQ(R.run_columns.size(), 1u + 2 * (8 + 3 + 2));
  EXPECT_EQ(column("ekf_horizontal_error_max_m"), 0.0);
  EXPECT_NEAR(column("ins_horizontal_error_max_m"), 5 * 100 * kU, tol);
  EXPECT_NEAR(column("ins_roll_error_p95_deg"), rad2deg(95 * kU), 1e-10);
  EXPECT_EQ(column("ekf_nees_position_fraction_inside"), 0.0);
  EXPECT_EQ(column("ins_nees_velocity_fraction_inside"), 1.0);
  EXPECT_NEAR(column("ins_outage_drift_max_m"), 5 * 49 * kU, tol);
  EXPECT_EQ(column("ins_outage_reconvergence_max_s"), kInf);
  EXPECT_EQ(column("ekf_outage_reconvergence_max_s"), 0.0);

  // The verdict is the EKF's: everything zero passes.
  EXPECT_EQ(R.verdict, 0u);
  EXPECT_EQ(R.verdict_estimator().name, "ekf");
  ASSERT_EQ(R.requirements.size(), 4u);
  EXPECT_EQ(R.requirements[1].value, 0.0);
  EXPECT_TRUE(R.all_pass);
}

// With the INS as verdict estimator the requirements take its figures: tilt p95 95 u = 0.544
// deg > 0.3438 deg, heading p95 190 u = 1.09 deg > 0.25 deg and THU95 (about 2.2 m: 0.93 m per
// tilt axis, 0.79 m heading) > 1 m fail; every epoch has an estimate (A passes).
TEST(Study, VerdictFollowsTheChosenEstimator) {
  const StudyOptions opt = two_estimator_options("ins");
  StudyAccumulator acc(opt, kTwoK, 1);
  acc.add(0, two_estimator_run());
  const StudyResult R = acc.finish();
  EXPECT_EQ(R.verdict, 1u);
  EXPECT_EQ(R.verdict_estimator().name, "ins");
  ASSERT_EQ(R.requirements.size(), 4u);
  EXPECT_EQ(R.requirements[0].value, 1.0);
  EXPECT_TRUE(R.requirements[0].pass);
  EXPECT_NEAR(R.requirements[1].value,
              thu_by_hand(opt.geometry, 95 * kU, 95 * kU, 2 * 95 * kU, 5 * 95 * kU), 1e-9);
  EXPECT_FALSE(R.requirements[1].pass);
  EXPECT_NEAR(R.requirements[2].value, rad2deg(95 * kU), 1e-10);
  EXPECT_FALSE(R.requirements[2].pass);
  EXPECT_NEAR(R.requirements[3].value, rad2deg(2 * 95 * kU), 1e-10);
  EXPECT_FALSE(R.requirements[3].pass);
  EXPECT_FALSE(R.all_pass);
  // The estimators' own figures do not depend on which one decides.
  EXPECT_EQ(R.estimators[0].thu.thu95.total_m, 0.0);
}

TEST(Study, RejectsAnUnknownVerdictEstimatorAndMissingEstimatorRecords) {
  EXPECT_THROW(StudyAccumulator(two_estimator_options("smoothed"), kTwoK, 1), DomainError);
  StudyAccumulator acc(two_estimator_options("ekf"), kTwoK, 1);
  RunRecord one;
  one.allocate(kTwoK, 1); // the study has two estimators
  EXPECT_THROW(acc.add(0, std::move(one)), DomainError);
}
