// The INS's smoothed solution as a full estimator of the Monte Carlo (docs/evaluation.md,
// "Estimators"): evaluated after each run at the smoother's nodes, against the truth at the
// nodes' epochs, with the statistics of the forward INS but the NIS.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <string>

#include "asvnav/eval/mc_run.h"
#include "asvnav/eval/study.h"
#include "asvnav/io/montecarlo_output.h"
#include "default_setup.h"

using namespace asvnav;
using namespace asvnav::eval;

namespace {

constexpr std::size_t kSmoothedRuns = 16;
constexpr double kOutageStart = 15.0, kOutageEnd = 23.0;

// 16 runs of the 30 s reference scenario with a GNSS outage of 8 s, evaluated for the EKF, the
// INS and its smoothed solution.
const StudyResult& smoothed_study() {
  static const StudyResult R = [] {
    MonteCarloSetup S = asvnav::testing::default_setup(ASVNAV_TEST_DATA_DIR "/montecarlo-30s.yaml");
    S.scenario.gnss_outages = {{kOutageStart, kOutageEnd}};
    S.study.gnss_outages = S.scenario.gnss_outages;
    S.study.estimators = {"ekf", "ins", "smoothed"};
    return asvnav::testing::run_study_here(S, kSmoothedRuns);
  }();
  return R;
}

double counter(const StudyResult& R, const std::string& name) {
  for (const auto& [k, v] : R.counters)
    if (k == name)
      return v;
  ADD_FAILURE() << "no counter " << name;
  return kNaN;
}

// The mean over runs of a column of csv/runs.csv.
double run_column_mean(const StudyResult& R, const std::string& column) {
  for (std::size_t c = 0; c < R.run_columns.size(); ++c)
    if (R.run_columns[c] == column) {
      double s = 0.0;
      for (const auto& row : R.run_rows)
        s += row.at(c);
      return s / static_cast<double>(R.run_rows.size());
    }
  ADD_FAILURE() << "no column " << column;
  return kNaN;
}

} // namespace

// Every node of every run is evaluated against the truth at its own epoch, and every epoch
// after the convergence time has a smoothed estimate (a node every 0.1 s, epochs at 10 Hz).
TEST(SmoothedEstimator, EveryNodeIsEvaluated) {
  const StudyResult& R = smoothed_study();
  ASSERT_EQ(R.estimators.size(), 3u);
  EXPECT_EQ(R.estimators[2].name, "smoothed");
  const EstimatorResult* s = asvnav::testing::estimator_result(R, "smoothed");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->estimated_fraction, 1.0);
  EXPECT_EQ(counter(R, "smoothed_nodes_without_truth"), 0.0);
  // A node every 0.1 s from the initialisation on, plus the two at the end: at least one per
  // epoch after the convergence time, at most one per 0.1 s of the run and three.
  EXPECT_GE(counter(R, "smoothed_nodes"), double(kSmoothedRuns) * (30.0 - 10.0) / 0.1);
  EXPECT_LE(counter(R, "smoothed_nodes"), double(kSmoothedRuns) * (30.0 / 0.1 + 3.0));
}

// The smoother has all the data the forward pass had and more: its covariance is never larger
// (P_s = D + G P_s' G^T <= P_f), and on the same runs its errors are smaller; in the outage it
// has the fixes after it too, so its drift at the outage's end is smaller than the forward
// pass's.
TEST(SmoothedEstimator, IsMoreAccurateThanTheForwardPass) {
  const StudyResult& R = smoothed_study();
  const EstimatorResult* s = asvnav::testing::estimator_result(R, "smoothed");
  const EstimatorResult* f = asvnav::testing::estimator_result(R, "ins");
  ASSERT_NE(s, nullptr);
  ASSERT_NE(f, nullptr);
  EXPECT_LT(s->thu.roll_p95_rad, f->thu.roll_p95_rad);
  EXPECT_LT(s->thu.pitch_p95_rad, f->thu.pitch_p95_rad);
  EXPECT_LT(s->thu.heading_p95_rad, f->thu.heading_p95_rad);
  EXPECT_LT(s->thu.horizontal_p95_m, f->thu.horizontal_p95_m);
  EXPECT_LT(s->thu.thu95.total_m, f->thu.thu95.total_m);
  for (int c : {ch::kX, ch::kY, ch::kRoll, ch::kPitch, ch::kYaw})
    EXPECT_LT(s->channels[c].summary.predicted_sigma, f->channels[c].summary.predicted_sigma)
        << s->channels[c].spec.name;
  EXPECT_EQ(R.outages, kSmoothedRuns);
  ASSERT_TRUE(std::isfinite(s->outage_drift_p95_m));
  EXPECT_LT(s->outage_drift_p95_m, f->outage_drift_p95_m);
  EXPECT_LT(s->outage_drift_max_m, f->outage_drift_max_m);
}

// Consistency: the fraction of (run, epoch) samples after the convergence time whose NEES lies
// inside the two-sided 95 % chi-square(3) interval, pooled over the runs. Within a run the
// epochs are correlated over an unknown time, but the runs are independent and each run's
// fraction X lies in [0, 1], so Var(X) <= E[X] (1 - E[X]) (Bhatia-Davis): the mean over N runs
// of a consistent estimator has a standard deviation of at most sqrt(0.95 * 0.05 / N) = 0.054
// for N = 16, and lies above 0.95 - 3 * 0.054 = 0.79 but with probability ~0.1 % per block.
TEST(SmoothedEstimator, NeesIsConsistent) {
  const StudyResult& R = smoothed_study();
  const double bound = 0.95 - 3.0 * std::sqrt(0.95 * 0.05 / double(kSmoothedRuns));
  for (const char* block : {"position", "attitude", "velocity"})
    EXPECT_GE(run_column_mean(R, std::string("smoothed_nees_") + block + "_fraction_inside"), bound)
        << block;
  const EstimatorResult* s = asvnav::testing::estimator_result(R, "smoothed");
  ASSERT_NE(s, nullptr);
  ASSERT_EQ(s->nees.size(), 3u);
  EXPECT_TRUE(s->nis.empty()); // a smoother has no innovations of its own
}

// The summary has the smoothed estimator's figures under its prefix, and no NIS of it.
TEST(SmoothedEstimator, SummaryKeysHaveItsPrefix) {
  const StudyResult& R = smoothed_study();
  const io::Json j = io::montecarlo_summary(R, io::MonteCarloMeta{}, {});
  for (const char* k : {"smoothed_thu95_m", "smoothed_thu99_m", "smoothed_roll_error_p95_deg",
                        "smoothed_pitch_error_p95_deg", "smoothed_heading_error_p95_deg",
                        "smoothed_horizontal_error_p95_m", "smoothed_nees_fraction_inside",
                        "smoothed_outage_drift_p95_m", "smoothed_outage_drift_max_m"})
    EXPECT_TRUE(j.contains(k) && j[k].is_number()) << k;
  EXPECT_TRUE(j["smoothed_states"].is_array());
  EXPECT_EQ(j["smoothed_nees"].size(), 3u);
  EXPECT_FALSE(j.contains("smoothed_nis"));
  EXPECT_TRUE(j.contains("ins_nis"));
  ASSERT_EQ(j["estimators"].size(), 3u);
  EXPECT_EQ(j["estimators"][2], "smoothed");
}
