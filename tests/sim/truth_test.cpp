// Truth simulator: free decays against their analytic solutions (thesis B.17, B.24-B.28,
// B.33), steady speed against the force balance, RK4 convergence order, determinism.
#include "asvnav/sim/truth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "asvnav/core/error.h"
#include "asvnav/core/units.h"
#include "asvnav/vessel/actuation.h"

using namespace asvnav;
using namespace asvnav::sim;

namespace {

Scenario quiet(double duration_s, double rate_hz) {
  Scenario s;
  s.duration_s = duration_s;
  s.rate_hz = rate_hz;
  return s;
}

} // namespace

TEST(Truth, FreeRollDecayMatchesDampedFrequencyAndDecayRate) {
  // Released from 5 deg: phi(t) = k e^{-sigma t} cos(omega_d t) with sigma = d_phi / 2 and
  // omega_d = sqrt(B_phi - sigma^2) (thesis eq. B.17, B.25-B.28).
  const vessel::VesselParams p = vessel::falcon360t_defaults();
  Scenario s = quiet(8.0, 2000.0);
  s.eta0(3) = deg2rad(5.0);
  TruthSimulator sim(p, s, 1);
  std::vector<double> t{0.0}, phi{s.eta0(3)};
  while (!sim.done()) {
    const TruthSample& x = sim.step();
    t.push_back(ns_to_s(x.t_ns));
    phi.push_back(x.eta(3));
  }
  // Downward zero crossings (linear interpolation) and maxima (parabolic interpolation).
  std::vector<double> zc, pk_t, pk_a;
  for (std::size_t i = 1; i + 1 < phi.size(); ++i) {
    if (phi[i - 1] > 0.0 && phi[i] <= 0.0)
      zc.push_back(t[i - 1] + (t[i] - t[i - 1]) * phi[i - 1] / (phi[i - 1] - phi[i]));
    if (phi[i] > phi[i - 1] && phi[i] >= phi[i + 1] && phi[i] > 0.0) {
      const double a = phi[i - 1], b = phi[i], c = phi[i + 1];
      const double d = 0.5 * (a - c) / (a - 2 * b + c);
      pk_t.push_back(t[i] + d * (t[1] - t[0]));
      pk_a.push_back(b - 0.25 * (a - c) * d);
    }
  }
  ASSERT_GE(zc.size(), 5u);
  ASSERT_GE(pk_a.size(), 4u);
  const double Td = (zc.back() - zc.front()) / static_cast<double>(zc.size() - 1);
  const double sigma_meas = std::log(pk_a.front() / pk_a.back()) / (pk_t.back() - pk_t.front());
  const double sigma = p.d_phi_per_s / 2.0;
  const double omega_d = std::sqrt(p.B_phi_per_s2 - sigma * sigma);
  EXPECT_NEAR(2.0 * kPi / Td, omega_d, 0.02 * omega_d);
  EXPECT_NEAR(sigma_meas, sigma, 0.02 * sigma);
}

TEST(Truth, SurgeCoastDownFollowsB33) {
  // u_dot = -(d_x + d_x,nl |u|) u (thesis eq. B.33) integrated analytically:
  // u(t) = a u0 e^{-a t} / (a + b u0 (1 - e^{-a t})), x(t) = ln(1 + b u0 (1 - e^{-a t}) / a) / b.
  const vessel::VesselParams p = vessel::falcon360t_defaults();
  Scenario s = quiet(30.0, 200.0);
  const double u0 = 2.0;
  s.nu0(0) = u0;
  TruthSimulator sim(p, s, 1);
  const double a = p.d_x_per_s, b = p.d_x_nl_per_m;
  int checked = 0;
  while (!sim.done()) {
    const TruthSample& x = sim.step();
    if (sim.steps_done() % 200 != 0)
      continue;
    const double t = ns_to_s(x.t_ns), e = std::exp(-a * t);
    const double u = a * u0 * e / (a + b * u0 * (1.0 - e));
    const double xn = std::log(1.0 + b * u0 * (1.0 - e) / a) / b;
    // RK4 at 5 ms on a 9 s time constant: local error ~ (a h)^5 ~ 1e-17, global << 1e-9.
    ASSERT_NEAR(x.nu(0), u, 1e-9) << "t = " << t;
    ASSERT_NEAR(x.eta(0), xn, 1e-8) << "t = " << t;
    ++checked;
  }
  EXPECT_EQ(checked, 30);
}

TEST(Truth, SteadySpeedMatchesForceBalance) {
  // Straight ahead with the lever at 40 deg (table C.1: 32.905 N): at steady state
  // M_11 (d_x + d_x,nl u) u = f. The thrust moment trims the bow up by theta ~ 5.6e-4 rad; to
  // keep z constant the body heave velocity is w = u tan(theta), whose heave damping is carried
  // by the heave spring, and that spring force tilted by theta acts along the body x axis:
  // theta^2 M_33 d_z u ~ 9e-4 N, i.e. 3e-5 of f. Allow 1e-4 relative.
  const vessel::VesselParams p = vessel::falcon360t_defaults();
  Scenario s = quiet(200.0, 200.0);
  InputSegment g;
  g.mode = InputSegment::Mode::kLever;
  g.lever_rad = deg2rad(40.0);
  s.inputs = {g};
  TruthSimulator sim(p, s, 1);
  while (!sim.done())
    sim.step();
  const double f = 32.905, M11 = p.total_inertia()(0);
  const double a = p.d_x_per_s, b = p.d_x_nl_per_m;
  const double u_ss = (-a + std::sqrt(a * a + 4.0 * b * f / M11)) / (2.0 * b);
  EXPECT_NEAR(sim.current().u.f_N, f, 1e-12);
  // 200 s = 22 time constants: transient e^-22 ~ 3e-10 of u_ss.
  EXPECT_NEAR(sim.current().nu(0), u_ss, 1e-4 * u_ss);
  EXPECT_NEAR(sim.current().nu_dot(0), 0.0, 1e-7);
  EXPECT_GT(sim.current().eta(4), 0.0); // bow-up trim from thrust below the CG
}

TEST(Truth, Rk4ErrorDropsBySixteenWhenStepHalves) {
  const vessel::VesselParams p = vessel::falcon360t_defaults();
  Scenario s = quiet(4.0, 100.0);
  InputSegment g;
  g.thrust_N = 60.0;
  g.thruster_angle_rad = kPi / 5;
  s.inputs = {g};
  s.eta0(3) = deg2rad(8.0);
  s.eta0(4) = deg2rad(-4.0);
  s.nu0(0) = 0.8;
  s.nu0(5) = 0.2;
  s.current_n_m_per_s = Vector3d(0.2, 0.1, 0.0);
  s.waves.components = 4;
  s.waves.period_min_s = 2.0;
  s.waves.period_max_s = 4.0;
  s.waves.slope_amplitude_min_rad = 0.02;
  s.waves.slope_amplitude_max_rad = 0.04;
  auto final_state = [&](double rate) {
    Scenario r = s;
    r.rate_hz = rate;
    r.rk4_rate_hz = rate; // one RK4 step per sample
    TruthSimulator sim(p, r, 3);
    while (!sim.done())
      sim.step();
    Eigen::Matrix<double, 12, 1> x;
    x << sim.current().eta, sim.current().nu;
    return x;
  };
  const auto ref = final_state(6400.0);
  const double e1 = (final_state(100.0) - ref).cwiseAbs().maxCoeff();
  const double e2 = (final_state(200.0) - ref).cwiseAbs().maxCoeff();
  ASSERT_GT(e2, 0.0);
  // Fourth order: e(h) / e(h/2) -> 2^4 = 16 as h -> 0.
  EXPECT_NEAR(e1 / e2, 16.0, 3.0) << "e1 " << e1 << " e2 " << e2;
}

TEST(Truth, SamplesCarryInputScheduleAndConsistentDerivative) {
  const vessel::VesselParams p = vessel::falcon360t_defaults();
  Scenario s = reference_calm();
  s.duration_s = 50.01;
  TruthSimulator sim(p, s, 1);
  EXPECT_EQ(sim.dt_ns(), 500000);
  EXPECT_EQ(sim.current().u.f_N, 30.0);
  EXPECT_NEAR(sim.current().lever_rad, vessel::lever_from_thrust(p, 30.0), 1e-15);
  const vessel::Dynamics dyn(p);
  bool switched = false;
  while (!sim.done()) {
    const TruthSample& x = sim.step();
    if (x.t_ns == 50 * kNsPerS) {
      EXPECT_EQ(x.u.f_N, 0.0);
      EXPECT_NEAR(x.lever_rad, deg2rad(45.0), 1e-15);
      const Vector6d nd = dyn.nu_dot(x.eta, x.nu, x.u, vessel::Disturbances{}, 50.0);
      EXPECT_LT((nd - x.nu_dot).norm(), 1e-15);
      switched = true;
    } else if (x.t_ns < 50 * kNsPerS) {
      ASSERT_EQ(x.u.f_N, 30.0);
    }
  }
  EXPECT_TRUE(switched);
}

TEST(Truth, SameSeedSameTruthOtherSeedOtherWaves) {
  const vessel::VesselParams p = vessel::falcon360t_defaults();
  Scenario s = reference_calm();
  s.duration_s = 5.0;
  s.waves.components = 3;
  s.waves.slope_amplitude_min_rad = 0.01;
  s.waves.slope_amplitude_max_rad = 0.02;
  const auto a = simulate(p, s, 42, 200.0), b = simulate(p, s, 42, 200.0),
             c = simulate(p, s, 43, 200.0);
  ASSERT_EQ(a.size(), 1001u);
  bool differ = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].eta, b[i].eta);
    ASSERT_EQ(a[i].nu_dot, b[i].nu_dot);
    differ = differ || a[i].eta != c[i].eta;
  }
  EXPECT_TRUE(differ);
  EXPECT_THROW(simulate(p, s, 1, 300.0), ConfigError);
}

// Wave heave: a single deep-water component of slope amplitude s and frequency omega raises
// the surface by A = s g / omega^2, and the hull, a damped spring on the displacement from the
// surface, follows with the heave transfer function H = w_n^2 / (w_n^2 - omega^2 + 2 j zeta
// w_n omega), w_n^2 = k_z / M_33 (docs/model.md, "Waves"). The steady-state amplitude and phase
// of the simulated z against -A |H| cos(omega t + phase - arg H); the slope torques couple into
// heave only through cos(phi) cos(theta) (1e-3 at these angles).
TEST(Truth, WaveHeaveFollowsTheSurfaceThroughTheHeaveTransferFunction) {
  const vessel::VesselParams p = vessel::falcon360t_defaults();
  Scenario s = quiet(40.0, 1000.0);
  s.waves.components = 1;
  s.waves.period_min_s = s.waves.period_max_s = 3.0;
  s.waves.slope_amplitude_min_rad = s.waves.slope_amplitude_max_rad = 0.03;
  s.waves.heave_force = true;
  TruthSimulator sim(p, s, 4);
  const vessel::WaveComponent c = sim.waves().components().at(0);
  const double w = c.omega_rad_per_s, A = c.slope_amplitude_rad * kGravity / (w * w);
  EXPECT_NEAR(c.elevation_amplitude_m, A, 1e-12);
  // Least-squares fit z = a cos(w t + phase) + b sin(w t + phase) over the last 20 s.
  double cc = 0, ss = 0, cs = 0, zc = 0, zs = 0;
  while (!sim.done()) {
    const TruthSample& x = sim.step();
    const double t = ns_to_s(x.t_ns);
    if (t < 20.0)
      continue;
    const double ct = std::cos(w * t + c.phase_rad), st = std::sin(w * t + c.phase_rad);
    cc += ct * ct, ss += st * st, cs += ct * st, zc += x.eta(2) * ct, zs += x.eta(2) * st;
  }
  const double det = cc * ss - cs * cs;
  const double a = (zc * ss - zs * cs) / det, b = (zs * cc - zc * cs) / det;
  const double wn2 = p.heave_B_per_s2(), d = p.heave_d_per_s();
  const std::complex<double> H = wn2 / std::complex<double>(wn2 - w * w, d * w);
  // z = -A Re(H e^{j psi}) = -A (Re H cos psi - Im H sin psi).
  EXPECT_NEAR(a, -A * H.real(), 0.01 * A * std::abs(H));
  EXPECT_NEAR(b, A * H.imag(), 0.01 * A * std::abs(H));
  EXPECT_GT(A, 0.05); // a heave of decimetres, the case the test is about
}
