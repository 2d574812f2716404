// Vessel model and truth simulator speed (docs/performance.md). Target: the 120 s reference
// scenario sampled at 2 kHz (RK4 at 200 Hz and its dense output) with truth.csv at 200 Hz in
// <= 0.24 s (500 x real time) on one core.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "asvnav/core/units.h"
#include "asvnav/io/truth_csv.h"
#include "asvnav/sim/truth.h"
#include "asvnav/vessel/actuation.h"
#include "asvnav/vessel/discrete_model.h"
#include "asvnav/vessel/dynamics.h"

using namespace asvnav;

namespace {

void BM_DynamicsEvaluation(benchmark::State& st) {
  const vessel::Dynamics dyn(vessel::falcon360t_defaults());
  vessel::Vector12d x;
  x << 1, 2, 0.01, 0.05, -0.02, 2.5, 0.6, 0.1, 0.01, 0.02, -0.01, 0.05;
  const Vector6d tau = vessel::thrust_tau(dyn.params(), {30.0, kPi / 5});
  const Vector3d cur(0.3, 0.2, 0.0);
  const Vector2d slope(0.01, -0.02);
  for (auto _ : st) {
    benchmark::DoNotOptimize(x);
    vessel::Vector12d xd = dyn.derivative(x, tau, cur, slope);
    benchmark::DoNotOptimize(xd);
  }
}
BENCHMARK(BM_DynamicsEvaluation);

// One 2 kHz truth sample with `rk4_rate_hz` RK4 steps per second.
void truth_sample(benchmark::State& st, double rk4_rate_hz) {
  const vessel::VesselParams p = vessel::falcon360t_defaults();
  sim::Scenario s = sim::reference_calm();
  s.duration_s = 1e6; // never done within the benchmark
  s.rk4_rate_hz = rk4_rate_hz;
  sim::TruthSimulator sim(p, s, 1);
  for (auto _ : st)
    benchmark::DoNotOptimize(sim.step());
}

/// One RK4 step per 2 kHz sample.
void BM_Rk4Step(benchmark::State& st) {
  truth_sample(st, 2000.0);
}
BENCHMARK(BM_Rk4Step);

/// One 2 kHz sample of the default truth: a tenth of a 200 Hz RK4 step and the interpolant.
void BM_TruthSample(benchmark::State& st) {
  truth_sample(st, sim::Scenario{}.rk4_rate_hz);
}
BENCHMARK(BM_TruthSample);

void BM_DiscreteModelStepWithJacobian(benchmark::State& st) {
  const vessel::DiscreteModel m(vessel::falcon360t_defaults());
  vessel::ModelVector x = vessel::ModelVector::Constant(0.05);
  vessel::ModelVector xn;
  vessel::ModelJacobian F;
  for (auto _ : st) {
    m.step_with_jacobian(x, {30.0, 0.6}, xn, F);
    benchmark::DoNotOptimize(xn);
    benchmark::DoNotOptimize(F);
  }
}
BENCHMARK(BM_DiscreteModelStepWithJacobian);

/// The whole 120 s reference scenario sampled at 2 kHz, truth.csv at 200 Hz (as `asvnav
/// simulate`).
void scenario(benchmark::State& st, const sim::Scenario& s) {
  const vessel::VesselParams p = vessel::falcon360t_defaults();
  const std::string path = "/tmp/asvnav_bench_truth.csv";
  for (auto _ : st) {
    io::TruthCsvWriter csv(path);
    sim::TruthSimulator sim(p, s, s.seed);
    csv.write(sim.current());
    while (!sim.done()) {
      const sim::TruthSample& x = sim.step();
      if (sim.steps_done() % 10 == 0)
        csv.write(x);
    }
    csv.close();
  }
  std::remove(path.c_str());
  st.counters["sim_s"] = s.duration_s;
}

void BM_ReferenceCalm120s(benchmark::State& st) {
  scenario(st, sim::reference_calm());
}
BENCHMARK(BM_ReferenceCalm120s)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ReferenceDisturbed120s(benchmark::State& st) {
  sim::Scenario s = sim::reference_calm();
  s.current_n_m_per_s = Vector3d(0.3, 0.2, 0.0);
  s.waves.components = 6;
  s.waves.period_min_s = 1.5;
  s.waves.period_max_s = 4.0;
  s.waves.slope_amplitude_min_rad = deg2rad(0.8);
  s.waves.slope_amplitude_max_rad = deg2rad(2.4);
  scenario(st, s);
}
BENCHMARK(BM_ReferenceDisturbed120s)->Unit(benchmark::kMillisecond)->UseRealTime();

} // namespace

BENCHMARK_MAIN();
