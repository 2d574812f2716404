// EKF step costs: one predict + IMU update, the 200 Hz step (with the inclinometer update), one
// GNSS update (position + heading + velocity), and the prediction alone. Target: the 200 Hz step
// under 10 us (docs/performance.md). The INS's step and its average aided epoch.
#include <benchmark/benchmark.h>

#include "asvnav/core/random.h"
#include "asvnav/filter/ekf.h"
#include "asvnav/filter/ins.h"
#include "asvnav/filter/measurement_models.h"
#include "asvnav/geo/normal_gravity.h"

namespace {

using namespace asvnav;
using namespace asvnav::filter;

Ekf make_filter() {
  Ekf f(vessel::falcon360t_defaults());
  StateVector x0 = StateVector::Zero();
  x0(StateID::kYaw) = 0.5;
  x0(StateID::kVel) = 1.0;
  f.initialise(0, x0, f.initial_covariance());
  f.process(ThrusterMeasurement{0, 30.0, kPi / 5});
  return f;
}

ImuMeasurement imu_at(TimeNs t) {
  ImuMeasurement m;
  m.t_ns = t;
  m.gyro_rad_s = Vector3d(0.001, -0.002, 0.01);
  m.accel_m_s2 = Vector3d(0.05, 0.02, -9.81);
  return m;
}

// An RTK-fixed epoch with position, heading and velocity (time set by the caller).
GnssMeasurement rtk_fix() {
  GnssMeasurement g;
  g.quality = FixQuality::kRtkFixed;
  g.has_position = g.has_heading = g.has_velocity = true;
  g.p_n_m = Vector3d(0.01, 0.0, 0.0);
  g.heading_rad = 0.5;
  g.v_n_m_s = Vector2d(0.9, 0.5);
  return g;
}

void BM_PredictPlusImuUpdate(benchmark::State& st) {
  Ekf f = make_filter();
  TimeNs t = 0;
  for (auto _ : st) {
    t += 5'000'000;
    benchmark::DoNotOptimize(f.process(imu_at(t)));
  }
}
BENCHMARK(BM_PredictPlusImuUpdate);

// The full 200 Hz step as the pipeline runs it: prediction, IMU update (with Earth's rotation)
// and the inclinometer update (specific-force row with its colored states, the sensor-file
// configuration).
void BM_Step200Hz(benchmark::State& st) {
  EkfOptions o;
  o.earth_rate_n_rad_s = geo::earth_rate_ned_rad_s(57.05);
  o.inclinometer_colored = true;
  o.inclinometer_colored_rate_per_s = 122.6;
  o.inclinometer_colored_sigma_rad = 1e-3;
  o.inclinometer_noise_rad = 3.3e-4;
  Ekf f(vessel::falcon360t_defaults(), o);
  StateVector x0 = StateVector::Zero();
  x0(StateID::kYaw) = 0.5;
  x0(StateID::kVel) = 1.0;
  f.initialise(0, x0, f.initial_covariance());
  f.process(ThrusterMeasurement{0, 30.0, kPi / 5});
  TimeNs t = 0;
  for (auto _ : st) {
    t += 5'000'000;
    benchmark::DoNotOptimize(f.process(imu_at(t)));
    benchmark::DoNotOptimize(f.process(InclinometerMeasurement{t, 0.001, -0.002}));
  }
}
BENCHMARK(BM_Step200Hz);

void BM_Predict(benchmark::State& st) {
  Ekf f = make_filter();
  StateVector x = f.x();
  StateCov P = f.P();
  const vessel::ThrusterInput u{30.0, kPi / 5};
  for (auto _ : st) {
    f.process_model().predict(x, P, u);
    benchmark::DoNotOptimize(P.data());
    if (!(P(0, 0) < 1e6))
      P = f.initial_covariance();
  }
}
BENCHMARK(BM_Predict);

void BM_GnssUpdate(benchmark::State& st) {
  // Position, heading and velocity of one fix at the current epoch; P restored between
  // iterations by re-initialising outside the timed region.
  Ekf f = make_filter();
  TimeNs t = 5'000'000;
  f.process(imu_at(t));
  GnssMeasurement g = rtk_fix();
  for (auto _ : st) {
    st.PauseTiming();
    t += 5'000'000;
    f.process(imu_at(t));
    g.t_ns = t;
    st.ResumeTiming();
    benchmark::DoNotOptimize(f.process(g));
  }
}
BENCHMARK(BM_GnssUpdate);

// The 200 Hz step with a GNSS fix (position, heading, velocity) at every epoch, without the
// timer pauses of BM_GnssUpdate: the GNSS update's cost is this less BM_PredictPlusImuUpdate.
void BM_PredictImuGnss(benchmark::State& st) {
  Ekf f = make_filter();
  TimeNs t = 0;
  GnssMeasurement g = rtk_fix();
  for (auto _ : st) {
    t += 5'000'000;
    benchmark::DoNotOptimize(f.process(imu_at(t)));
    g.t_ns = t;
    benchmark::DoNotOptimize(f.process(g));
  }
}
BENCHMARK(BM_PredictImuGnss);

// The strapdown INS (filter/ins.h). Target: one 200 Hz step, mechanisation and covariance
// propagation, under 1 us (docs/performance.md).
Ins make_ins() {
  EkfOptions o;
  o.earth_rate_n_rad_s = geo::earth_rate_ned_rad_s(57.05);
  Ins f(o);
  InsState x0;
  x0.q_nb = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Vector3d::UnitZ()));
  x0.v_n = Vector3d(0.9, 0.5, 0.0);
  f.initialise(0, x0, f.initial_covariance());
  return f;
}

void BM_InsStep200Hz(benchmark::State& st) {
  Ins f = make_ins();
  TimeNs t = 0;
  for (auto _ : st) {
    t += 5'000'000;
    benchmark::DoNotOptimize(f.process(imu_at(t)));
  }
}
BENCHMARK(BM_InsStep200Hz);

// The step with the inclinometer update of every fourth epoch (its default interval, 20 ms)
// and a GNSS fix (position, heading, velocity) every 40th (5 Hz): the INS's average epoch.
void BM_InsEpochWithAiding(benchmark::State& st) {
  Ins f = make_ins();
  TimeNs t = 0;
  GnssMeasurement g = rtk_fix();
  long k = 0;
  for (auto _ : st) {
    t += 5'000'000;
    ++k;
    benchmark::DoNotOptimize(f.process(imu_at(t)));
    benchmark::DoNotOptimize(f.process(InclinometerMeasurement{t, 0.005, 0.002}));
    if (k % 40 == 0) {
      g.t_ns = t;
      g.p_n_m = Vector3d(0.9, 0.5, 0.0) * 0.005 * static_cast<double>(k);
      benchmark::DoNotOptimize(f.process(g));
    }
  }
}
BENCHMARK(BM_InsEpochWithAiding);

} // namespace

namespace {
void BM_VesselStepWithJacobian(benchmark::State& st) {
  const asvnav::vessel::DiscreteModel m(asvnav::vessel::falcon360t_defaults());
  asvnav::vessel::ModelVector x = asvnav::vessel::ModelVector::Constant(0.1), xn;
  asvnav::vessel::ModelJacobian F;
  for (auto _ : st) {
    m.step_with_jacobian(x, {30.0, 0.6}, xn, F);
    benchmark::DoNotOptimize(F.data());
    benchmark::DoNotOptimize(xn.data());
  }
}
BENCHMARK(BM_VesselStepWithJacobian);
} // namespace
BENCHMARK_MAIN();
