// Statistical tests of the simulation error models. Every test is seeded; tolerances come
// from the sampling distributions (chi-square 99 % intervals, Bartlett standard errors).
#include <gtest/gtest.h>

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <span>
#include <vector>

#include "asvnav/core/error.h"
#include "asvnav/core/random.h"
#include "asvnav/core/rotation.h"
#include "asvnav/core/units.h"
#include "asvnav/geo/normal_gravity.h"
#include "asvnav/sensors/gnss_model.h"
#include "asvnav/sensors/imu_compensation.h"
#include "asvnav/sensors/imu_model.h"
#include "asvnav/sim/sensor_emulator.h"

using namespace asvnav;
using namespace asvnav::sensors;

namespace {

// True if a sample variance s2 from `dof` degrees of freedom is consistent with sigma^2 at
// the two-sided 99 % level: dof s2 / sigma^2 ~ chi^2(dof).
// dof s2 / sigma2 inside the two-sided 1 - alpha interval of chi-square with dof degrees.
bool in_chi2(double s2, double sigma2, double dof, double alpha) {
  const boost::math::chi_squared chi(dof);
  const double x = dof * s2 / sigma2;
  return x > boost::math::quantile(chi, alpha / 2) && x < boost::math::quantile(chi, 1 - alpha / 2);
}
bool in_chi2_99(double s2, double sigma2, double dof) {
  return in_chi2(s2, sigma2, dof, 0.01);
}

ImuModelOptions noise_only() {
  ImuModelOptions o;
  o.gyro_bias_rw_rad_per_s_per_sqrt_s = 0;
  o.accel_bias_rw_m_per_s2_per_sqrt_s = 0;
  return o;
}

ImuTruth at_rest(std::int64_t k) {
  ImuTruth t;
  t.t_ns = k * 500'000;
  return t;
}

} // namespace

TEST(ImuModel, WhiteNoiseStdInChiSquareInterval) {
  const ImuModelOptions o = noise_only();
  ImuModel m(o, core::RandomStream(11, 0));
  const int n = 20000;
  double sg[3] = {}, sa[3] = {};
  for (int k = 0; k < n; ++k) {
    const auto s = m.step(at_rest(k));
    for (int i = 0; i < 3; ++i) {
      sg[i] += s.gyro_b[i] * s.gyro_b[i];
      const double ea = s.accel_b[i] - (i == 2 ? -kGravity : 0.0);
      sa[i] += ea * ea;
    }
  }
  // Known zero mean: n s^2 / sigma^2 ~ chi^2(n).
  const double sig_g = o.gyro_arw_rad_per_sqrt_s * std::sqrt(o.sample_rate_hz);
  const double sig_a = o.accel_vrw_m_per_s_per_sqrt_s * std::sqrt(o.sample_rate_hz);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(in_chi2_99(sg[i] / n, sig_g * sig_g, n)) << "gyro axis " << i;
    EXPECT_TRUE(in_chi2_99(sa[i] / n, sig_a * sig_a, n)) << "accel axis " << i;
  }
  // ARW 0.15 deg/sqrt(h) at 2 kHz: 0.0025 deg/s/sqrt(Hz) * sqrt(2000) = 0.1118 deg/s.
  EXPECT_NEAR(rad2deg(sig_g), 0.15 / 60.0 * std::sqrt(2000.0), 1e-12);
}

TEST(ImuModel, WhiteNoiseTestCanFail) {
  // The same check rejects noise 5 % too large (power of the test at n = 20000).
  ImuModel m(noise_only(), core::RandomStream(11, 0));
  const int n = 20000;
  double s = 0;
  for (int k = 0; k < n; ++k) {
    const double x = m.step(at_rest(k)).gyro_b.x();
    s += x * x;
  }
  const double sig = noise_only().gyro_arw_rad_per_sqrt_s * std::sqrt(2000.0) * 1.05;
  EXPECT_FALSE(in_chi2_99(s / n, sig * sig, n));
}

TEST(ImuModel, BiasRandomWalkVarianceGrowsLinearly) {
  ImuModelOptions o;
  o.gyro_arw_rad_per_sqrt_s = 0;
  o.accel_vrw_m_per_s_per_sqrt_s = 0;
  // Larger densities than the thesis's so that the quantities are far above rounding.
  o.gyro_bias_rw_rad_per_s_per_sqrt_s = 1e-4;
  o.accel_bias_rw_m_per_s2_per_sqrt_s = 2e-3;
  const int M = 400; // realisations
  const int checkpoints[] = {200, 800, 2000};
  std::vector<double> vg(3, 0.0), va(3, 0.0);
  for (int r = 0; r < M; ++r) {
    ImuModel m(o, core::RandomStream(77, r));
    int c = 0;
    for (int k = 1; k <= 2000; ++k) {
      m.step(at_rest(k));
      if (k == checkpoints[c]) {
        vg[c] += m.gyro_bias().x() * m.gyro_bias().x();
        va[c] += m.accel_bias().z() * m.accel_bias().z();
        ++c;
      }
    }
  }
  for (int c = 0; c < 3; ++c) {
    const double t = checkpoints[c] / 2000.0;
    const double qg = o.gyro_bias_rw_rad_per_s_per_sqrt_s, qa = o.accel_bias_rw_m_per_s2_per_sqrt_s;
    // Known zero mean, M independent realisations: M s^2 / (q^2 t) ~ chi^2(M).
    EXPECT_TRUE(in_chi2_99(vg[c] / M, qg * qg * t, M)) << "gyro t=" << t;
    EXPECT_TRUE(in_chi2_99(va[c] / M, qa * qa * t, M)) << "accel t=" << t;
  }
  // A constant-variance (non-growing) process would fail: the 1 s variance is far outside
  // the interval of the 0.1 s variance.
  EXPECT_FALSE(in_chi2_99(vg[2] / M, o.gyro_bias_rw_rad_per_s_per_sqrt_s * 1e-4 * 0.1, M));
}

TEST(ImuModel, TurnOnBiasSpreadAcrossRealisations) {
  ImuModelOptions o = noise_only();
  o.gyro_turn_on_bias_sigma_rad_per_s = deg_per_h_to_rad_per_s(10.0);
  const int M = 2000;
  double s = 0;
  for (int r = 0; r < M; ++r) {
    ImuModel m(o, core::RandomStream(5, r));
    s += m.gyro_bias().y() * m.gyro_bias().y();
  }
  const double sig = o.gyro_turn_on_bias_sigma_rad_per_s;
  EXPECT_TRUE(in_chi2_99(s / M, sig * sig, M));
}

TEST(ImuModel, SeededAndReproducible) {
  ImuModelOptions o;
  o.gyro_turn_on_bias_sigma_rad_per_s = 1e-4;
  ImuModel a(o, core::RandomStream(9, 1)), b(o, core::RandomStream(9, 1)),
      c(o, core::RandomStream(9, 2));
  bool differs = false;
  for (int k = 0; k < 100; ++k) {
    const auto sa = a.step(at_rest(k)), sb = b.step(at_rest(k)), sc = c.step(at_rest(k));
    EXPECT_EQ(sa.gyro_b, sb.gyro_b);
    EXPECT_EQ(sa.incl_b, sb.incl_b);
    differs |= sa.gyro_b != sc.gyro_b;
  }
  EXPECT_TRUE(differs);
}

TEST(ImuModel, InclinometerNoiseIsFirstOrderLowPass) {
  ImuModelOptions o = noise_only();
  o.gyro_arw_rad_per_sqrt_s = 0;
  ImuModel m(o, core::RandomStream(31, 0));
  const int n = 200000; // 100 s
  std::vector<double> x(n);
  for (int k = 0; k < n; ++k)
    x[k] = m.step(at_rest(k)).incl_b.x();
  const double a = std::exp(-1.0 / (o.sample_rate_hz * o.incl_time_constant_s));
  const double sig_in = o.incl_vrw_m_per_s_per_sqrt_s * std::sqrt(o.sample_rate_hz);
  const double var_theory = sig_in * sig_in * (1 - a) / (1 + a);
  double s2 = 0;
  for (double v : x)
    s2 += v * v;
  s2 /= n;
  // Var of the sample variance of an AR(1): (2 sigma^4 / n)(1 + a^2)/(1 - a^2); 3.3 SE ~ 99.9 %.
  const double se_var = var_theory * std::sqrt(2.0 / n * (1 + a * a) / (1 - a * a));
  EXPECT_NEAR(s2, var_theory, 3.3 * se_var);
  // Autocorrelation at lag 40 (thesis app. E: settles after ~40 samples) is a^40 = e^-3.
  for (int lag : {1, 10, 40}) {
    double c = 0;
    for (int k = 0; k + lag < n; ++k)
      c += x[k] * x[k + lag];
    const double r = c / (n - lag) / s2;
    const double ak = std::pow(a, lag);
    // Bartlett: var(r_k) = [(1+a^2)(1-a^2k)/(1-a^2) - 2k a^2k] / n.
    const double se =
        std::sqrt(((1 + a * a) * (1 - ak * ak) / (1 - a * a) - 2 * lag * ak * ak) / n);
    EXPECT_NEAR(r, ak, 3.3 * se + 1e-12) << "lag " << lag;
  }
  EXPECT_NEAR(std::pow(a, 40), std::exp(-3.0), 1e-12);
}

TEST(ImuModel, SpecificForceAndInclinometerTiltInTurn) {
  // Steady turn at rest attitude: u = 2 m/s, r = 0.2 rad/s gives omega x v = (0, u r, 0):
  // the inclinometer reads a roll of atan(-u r / g)... as a real boat's does.
  ImuModelOptions o;
  o.gyro_arw_rad_per_sqrt_s = o.accel_vrw_m_per_s_per_sqrt_s = o.incl_vrw_m_per_s_per_sqrt_s = 0;
  o.gyro_bias_rw_rad_per_s_per_sqrt_s = o.accel_bias_rw_m_per_s2_per_sqrt_s = 0;
  ImuModel m(o, core::RandomStream(1));
  ImuTruth t;
  t.v_b = Vector3d(2.0, 0, 0);
  t.omega_b = Vector3d(0, 0, 0.2);
  ImuRawSample s;
  for (int k = 0; k < 100; ++k)
    s = m.step(t);
  EXPECT_NEAR(s.accel_b.y(), 0.4, 1e-12);
  EXPECT_NEAR(s.accel_b.z(), -kGravity, 1e-12);
  EXPECT_NEAR(roll_from_specific_force(s.incl_b), std::atan2(-0.4, kGravity), 1e-9);
  // At a tilt with a mounting bias, the inclinometer reads attitude + bias.
  ImuModelOptions ob = o;
  ob.incl_roll_bias_rad = deg2rad(-0.4);
  ob.incl_pitch_bias_rad = deg2rad(-0.2539);
  ImuModel mb(ob, core::RandomStream(1));
  ImuTruth level;
  const auto sl = mb.step(level);
  EXPECT_NEAR(roll_from_specific_force(sl.incl_b), deg2rad(-0.4), 1e-12);
  EXPECT_NEAR(pitch_from_specific_force(sl.incl_b), deg2rad(-0.2539), 1e-12);
}

TEST(ImuModel, LeverArmTermsOfEq221) {
  ImuTruth t;
  t.omega_b = Vector3d(0.1, -0.2, 0.3);
  t.omega_dot_b = Vector3d(0.5, 0.0, -0.4);
  const Vector3d r(0.3, 0.2, -0.1);
  const Vector3d d = specific_force(t, r, kGravity) - specific_force(t, Vector3d::Zero(), kGravity);
  EXPECT_LT((d - (t.omega_dot_b.cross(r) + t.omega_b.cross(t.omega_b.cross(r)))).norm(), 1e-15);
}

TEST(ImuModel, SaturationAndStartupFlags) {
  ImuModelOptions o = noise_only();
  o.startup_invalid_s = 0.005; // 10 samples
  ImuModel m(o, core::RandomStream(2));
  ImuTruth t;
  t.omega_b = Vector3d(deg2rad(500), 0, 0);
  for (int k = 0; k < 12; ++k) {
    const auto s = m.step(t);
    EXPECT_DOUBLE_EQ(s.gyro_b.x(), deg2rad(400));
    EXPECT_TRUE(s.flags & kImuOverload);
    EXPECT_EQ(bool(s.flags & kImuStartup), k < 10);
    EXPECT_FALSE(s.valid);
    EXPECT_EQ(s.counter, k);
  }
}

TEST(GnssModel, PositionNoisePerFixTypeAndSchedule) {
  GnssModelOptions o;
  o.antenna_lever_b = Vector3d::Zero();
  o.schedule = {{10.0, 20.0, FixQuality::kAutonomous}, {30.0, 32.0, FixQuality::kNone}};
  GnssModel m(o, core::RandomStream(44));
  const int n = 5000; // epochs in each regime (sampled at the regime's times)
  double s_rtk[3] = {}, s_aut[3] = {}, s_h = 0, s_v = 0;
  int none = 0;
  for (int k = 0; k < n; ++k) {
    GnssTruth t;
    t.t_ns = s_to_ns(0.001 * k); // inside [0, 10): RTK fixed
    const auto a = m.measure(t);
    ASSERT_EQ(a.fix, FixQuality::kRtkFixed);
    t.t_ns = s_to_ns(10.0 + 0.001 * k);
    const auto b = m.measure(t);
    ASSERT_EQ(b.fix, FixQuality::kAutonomous);
    for (int i = 0; i < 3; ++i) {
      s_rtk[i] += a.p_n[i] * a.p_n[i];
      s_aut[i] += b.p_n[i] * b.p_n[i];
    }
    const double dh = a.heading_rad > kPi ? a.heading_rad - 2 * kPi : a.heading_rad;
    s_h += dh * dh;
    s_v += a.v_ne.x() * a.v_ne.x();
    t.t_ns = s_to_ns(30.0 + 0.0003 * k);
    none += m.measure(t).fix == FixQuality::kNone;
  }
  EXPECT_EQ(none, n);
  // Eight variance checks of one draw: each at 0.01 / 8, so that all eight together wrongly
  // fail with probability at most 0.01 (Bonferroni).
  const double alpha = 0.01 / 8;
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(in_chi2(s_rtk[i] / n, o.sigma_ned[4][i] * o.sigma_ned[4][i], n, alpha)) << i;
    EXPECT_TRUE(in_chi2(s_aut[i] / n, o.sigma_ned[1][i] * o.sigma_ned[1][i], n, alpha)) << i;
  }
  EXPECT_NEAR(o.sigma_ned[1][0] * o.sigma_ned[1][0], 0.146, 1e-12); // app. F
  EXPECT_TRUE(in_chi2(s_h / n, o.heading_sigma_rad * o.heading_sigma_rad, n, alpha));
  EXPECT_TRUE(in_chi2(s_v / n, o.velocity_sigma_m_per_s * o.velocity_sigma_m_per_s, n, alpha));
}

TEST(GnssModel, LeverArmAndLatency) {
  GnssModelOptions o;
  o.sigma_ned[4] = Vector3d::Zero();
  o.heading_sigma_rad = 0;
  o.velocity_sigma_m_per_s = 0;
  o.antenna_lever_b = Vector3d(1.0, 0.5, -1.0);
  GnssModel m(o, core::RandomStream(3));
  GnssTruth t;
  t.t_ns = 1'000'000'000;
  t.p_n = Vector3d(10, 20, 0);
  t.yaw_rad = kPi / 2;
  t.R_nb = core::R_nb(0, 0, kPi / 2);
  t.omega_b = Vector3d(0, 0, 0.1);
  const auto g = m.measure(t);
  EXPECT_EQ(g.t_output_ns - g.t_valid_ns, 20'000'000);
  EXPECT_LT((g.p_n - Vector3d(10 - 0.5, 21, -1)).norm(), 1e-12);
  // v_ant_b = omega x r = (-0.05, 0.1, 0); rotated by yaw 90 deg: n = -0.1, e = -0.05.
  EXPECT_NEAR(g.v_ne.x(), -0.1, 1e-12);
  EXPECT_NEAR(g.v_ne.y(), -0.05, 1e-12);
  EXPECT_NEAR(g.heading_rad, kPi / 2, 1e-12);
}

// The simulated world's gravity (docs/deviations.md): WGS84 normal gravity at the emulator's
// origin unless SensorEmulatorOptions::gravity_m_s2 sets it; the IMU's specific force at rest
// is then exactly -g.
TEST(SensorEmulatorGravity, NormalGravityAtTheOriginUnlessConfigured) {
  sim::SensorEmulatorOptions o;
  o.gnss.origin_lat_deg = 10.0;
  o.gnss.origin_alt_msl_m = 200.0;
  o.gnss.geoid_separation_m = 30.0;
  auto sink = [](sim::RawDevice, TimeNs, std::span<const std::uint8_t>) {};
  const sim::SensorEmulator e(o, 1, sink);
  const double g = geo::normal_gravity_m_s2({10.0, o.gnss.origin_lon_deg, 230.0});
  EXPECT_EQ(e.imu_model().options().gravity_m_s2, g);
  EXPECT_EQ(specific_force(ImuTruth{}, Vector3d::Zero(), g), Vector3d(0, 0, -g));
  o.gravity_m_s2 = 9.81;
  EXPECT_EQ(sim::SensorEmulator(o, 1, sink).imu_model().options().gravity_m_s2, 9.81);
}

// The correlated error is the Gauss-Markov recursion: x_k+1 - a x_k is white with variance
// (1 - a^2) sigma^2 (N of them: mean square within the chi-square bounds, 1 +- 4 sqrt(2/N)),
// and it starts stationary (x_0 over 400 seeds: mean square within 1 +- 4 sqrt(2/400)). Its
// sigma scales with the fix type's sigma over RTK fixed's.
TEST(GnssModel, CorrelatedErrorIsGaussMarkov) {
  GnssModelOptions o;
  o.antenna_lever_b = Vector3d::Zero();
  for (auto& s : o.sigma_ned)
    s = Vector3d::Constant(1e-12); // white noise negligible
  o.sigma_ned[static_cast<int>(FixQuality::kDgps)] = Vector3d::Constant(2e-12);
  o.correlated_sigma_horizontal_m = 0.02;
  o.correlated_sigma_vertical_m = 0.04;
  o.correlated_time_constant_s = 10.0;
  const double a = std::exp(-1.0 / (o.rate_hz * o.correlated_time_constant_s));
  const int n = 20000;
  GnssModel m(o, core::RandomStream(5));
  Vector3d prev = Vector3d::Zero(), ms = Vector3d::Zero();
  for (int k = 0; k < n + 1; ++k) {
    GnssTruth t;
    t.t_ns = s_to_ns(k / o.rate_hz);
    const Vector3d x = m.measure(t).p_n;
    if (k > 0)
      ms += (x - a * prev).cwiseAbs2() / (1.0 - a * a) / n;
    prev = x;
  }
  const double tol = 4.0 * std::sqrt(2.0 / n);
  EXPECT_NEAR(ms(0) / (0.02 * 0.02), 1.0, tol);
  EXPECT_NEAR(ms(1) / (0.02 * 0.02), 1.0, tol);
  EXPECT_NEAR(ms(2) / (0.04 * 0.04), 1.0, tol);
  double s0 = 0.0;
  for (int seed = 0; seed < 400; ++seed) {
    GnssModel g(o, core::RandomStream(1000 + seed));
    s0 += std::pow(g.measure(GnssTruth{}).p_n(0) / 0.02, 2) / 400.0;
  }
  EXPECT_NEAR(s0, 1.0, 4.0 * std::sqrt(2.0 / 400));
  // DGPS: twice RTK fixed's sigma in the table, so twice the correlated error, same draws.
  GnssModelOptions d = o;
  d.default_fix = FixQuality::kDgps;
  GnssModel m_rtk(o, core::RandomStream(9)), m_dgps(d, core::RandomStream(9));
  for (int k = 0; k < 10; ++k) {
    GnssTruth t;
    t.t_ns = s_to_ns(k / o.rate_hz);
    const Vector3d r = m_rtk.measure(t).p_n, g = m_dgps.measure(t).p_n;
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(g(i), 2.0 * r(i), 1e-9) << k;
  }
}

// Multipath outliers come at their probability (binomial bound) and are metres; the latency
// jitter stays in [latency, latency + jitter) with the uniform's mean; neither changes the
// white noise of the main stream (the velocity noise is the same draw for draw).
TEST(GnssModel, MultipathOutliersAndLatencyJitter) {
  GnssModelOptions o;
  o.antenna_lever_b = Vector3d::Zero();
  o.multipath_probability = 0.1;
  o.multipath_sigma_m = 100.0;
  o.latency_jitter_s = 0.05;
  GnssModelOptions plain;
  plain.antenna_lever_b = Vector3d::Zero();
  GnssModel m(o, core::RandomStream(21)), ref(plain, core::RandomStream(21));
  const int n = 5000;
  int outliers = 0;
  double lat_sum = 0.0;
  for (int k = 0; k < n; ++k) {
    GnssTruth t;
    t.t_ns = s_to_ns(k / o.rate_hz);
    const GnssMeasurement g = m.measure(t), r = ref.measure(t);
    EXPECT_EQ(g.v_ne, r.v_ne);
    outliers += g.p_n.head<2>().norm() > 1.0; // RTK white noise: about 1 cm
    const double lat = ns_to_s(g.t_output_ns - g.t_valid_ns);
    ASSERT_GE(lat, o.latency_s - 1e-9);
    ASSERT_LT(lat, o.latency_s + o.latency_jitter_s + 1e-9);
    lat_sum += lat;
  }
  // An outlier of 100 m sigma is below 1 m with probability 5e-5: the count is binomial(n, p).
  EXPECT_NEAR(outliers, n * 0.1, 4.0 * std::sqrt(n * 0.1 * 0.9));
  EXPECT_NEAR(lat_sum / n, o.latency_s + 0.5 * o.latency_jitter_s,
              4.0 * o.latency_jitter_s / std::sqrt(12.0 * n));
  GnssModelOptions bad = o;
  bad.latency_jitter_s = 0.3; // more than one 5 Hz period
  EXPECT_THROW(GnssModel(bad, core::RandomStream(1)), ConfigError);
  bad = o;
  bad.multipath_probability = 1.5;
  EXPECT_THROW(GnssModel(bad, core::RandomStream(1)), ConfigError);
  bad = o;
  bad.correlated_time_constant_s = 0.0;
  EXPECT_THROW(GnssModel(bad, core::RandomStream(1)), ConfigError);
}

// Earth's rotation (WGS84 Omega = 7.292115e-5 rad/s, NIMA TR8350.2; 15.041 deg/h): in NED at
// latitude phi it is Omega (cos phi, 0, -sin phi). At rest the noise-free gyros read it in
// {b}; moving north at v the accelerometers read the Coriolis term 2 w_ie x v, to the west
// (-2 Omega v sin phi on y): the hull pushes the boat west to keep it from turning east.
TEST(ImuModel, MeasuresEarthRotationAndItsCoriolisTerm) {
  EXPECT_NEAR(rad2deg(geo::kEarthRate_rad_s) * 3600.0, 15.041, 1e-3);
  for (double lat : {0.0, 45.0, 63.43, -33.9, 90.0}) {
    const Vector3d w = geo::earth_rate_ned_rad_s(lat);
    EXPECT_NEAR(w.norm(), geo::kEarthRate_rad_s, 1e-18) << lat;
    EXPECT_NEAR(w.x(), geo::kEarthRate_rad_s * std::cos(deg2rad(lat)), 1e-18) << lat;
    EXPECT_NEAR(w.z(), -geo::kEarthRate_rad_s * std::sin(deg2rad(lat)), 1e-18) << lat;
    EXPECT_EQ(w.y(), 0.0);
  }
  ImuModelOptions o;
  o.gyro_arw_rad_per_sqrt_s = o.accel_vrw_m_per_s_per_sqrt_s = 0.0;
  o.gyro_bias_rw_rad_per_s_per_sqrt_s = o.accel_bias_rw_m_per_s2_per_sqrt_s = 0.0;
  o.incl_vrw_m_per_s_per_sqrt_s = 0.0;
  const double lat = 57.05;
  o.earth_rate_n_rad_s = geo::earth_rate_ned_rad_s(lat);
  ImuModel m(o, core::RandomStream(1));
  ImuTruth t = at_rest(0);
  t.R_nb = core::R_nb(0.1, -0.05, 2.0); // any attitude: the rate in {b} is R^T w_ie
  const ImuRawSample s = m.step(t);
  EXPECT_LT((s.gyro_b - t.R_nb.transpose() * o.earth_rate_n_rad_s).norm(), 1e-18);
  ImuTruth north = at_rest(1);
  north.v_b = Vector3d(1.5, 0.0, 0.0); // heading north, level
  const ImuRawSample c = m.step(north);
  const double coriolis_y = -2.0 * geo::kEarthRate_rad_s * 1.5 * std::sin(deg2rad(lat));
  EXPECT_NEAR(c.accel_b.y(), coriolis_y, 1e-12);
  EXPECT_NEAR(c.accel_b.z(), -o.gravity_m_s2, 1e-12);
}
