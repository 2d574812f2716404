#pragma once
// A model-matched simulation for the EKF's machinery tests: the truth follows the filter's own
// process model with process noise drawn from Q, and the sensors add noise drawn from R. On
// such data a correct EKF is consistent by construction, so NEES/NIS tests check the
// implementation (not the model). Tests against the full 6-DOF truth simulator are separate.
#include <cmath>
#include <cstdint>
#include <vector>

#include "asvnav/core/random.h"
#include "asvnav/core/rotation.h"
#include "asvnav/filter/ekf.h"
#include "asvnav/filter/measurement_models.h"
#include "asvnav/vessel/params.h"

namespace asvnav::filter::test {

struct SimConfig {
  double duration_s = 30.0;
  std::uint64_t seed = 1;
  std::uint64_t run = 0;
  bool disturbed = false; ///< oscillating thrust angle (excites roll/yaw) instead of constant
  Vector3d gyro_bias = Vector3d::Zero();
  Vector3d accel_bias = Vector3d::Zero();
  double gnss_period_s = 0.2;                    ///< 5 Hz
  double outage_start_s = -1, outage_end_s = -1; ///< no GNSS in [start, end)
  FixQuality quality = FixQuality::kRtkFixed;
  double initial_yaw_rad = 1.0;
};

struct SimEpoch {
  TimeNs t_ns = 0;
  StateVector x; ///< truth
  ImuMeasurement imu;
  InclinometerMeasurement incl;
  ThrusterMeasurement thruster;
  bool has_gnss = false;
  GnssMeasurement gnss;
};

/// Options for model-matched tests. The configured acceleration noise (EkfOptions defaults)
/// stands for the correlated error of the vessel model on real water, far larger than the
/// white disturbance a model-matched truth should be driven by; these tests draw the truth
/// with the earlier moderate values and a fixed heave reference (the truth's equilibrium).
/// The inclinometer row is the thesis's (eq. 5.13): with the specific-force row the calm
/// attitude NEES is conservative (mean 2.6 for 3 dof, 89.6 % of epochs inside); that row is
/// checked by its Jacobian test and on the full truth simulator (tests/eval).
inline EkfOptions matched_options() {
  EkfOptions o;
  o.accel_disturbance_m_s2 = 0.3;
  o.ang_accel_disturbance_rad_s2 = 1.0;
  o.inclinometer_specific_force = false;
  return o;
}

inline vessel::ThrusterInput sim_input(const SimConfig& c, double t) {
  // Reference scenario of thesis 5.6.1: alpha = pi/5, f = 30 N for t < 50 s, then 0.
  vessel::ThrusterInput u{t < 50.0 ? 30.0 : 0.0, kPi / 5};
  if (c.disturbed) {
    u.f_N = 40.0 + 20.0 * std::sin(0.5 * t);
    u.alpha_rad = 0.6 * std::sin(0.9 * t);
  }
  return u;
}

inline std::vector<SimEpoch> simulate(const EkfOptions& o, const SimConfig& c) {
  using S = StateID;
  const ProcessModel pm(vessel::falcon360t_defaults(), o);
  core::RandomStream rs(c.seed, c.run);
  const StateVector q_sd = pm.Q_independent().cwiseSqrt();
  const double level_sd = std::sqrt(pm.Q_level());
  const int n = static_cast<int>(std::lround(c.duration_s / o.Ts_s));
  const int gnss_every = static_cast<int>(std::lround(c.gnss_period_s / o.Ts_s));
  StateVector x = StateVector::Zero();
  x(S::kYaw) = c.initial_yaw_rad;
  x.segment<3>(S::kGyroBias) = c.gyro_bias;
  x.segment<3>(S::kAccelBias) = c.accel_bias;
  std::vector<SimEpoch> out;
  out.reserve(static_cast<std::size_t>(n + 1));
  const auto& gq = o.gnss_position_noise[static_cast<int>(c.quality)];
  for (int k = 0; k <= n; ++k) {
    const double t = k * o.Ts_s;
    if (k > 0) {
      StateVector xn;
      pm.step(x, sim_input(c, t - o.Ts_s), xn, nullptr);
      for (int i = 0; i < kStateDim; ++i)
        xn(i) += q_sd(i) * rs.normal();
      const double level = level_sd * rs.normal(); // the water level moves the hull with it
      xn(S::kPos + 2) += level;
      xn(S::kHeaveRef) += level;
      xn(S::kYaw) = core::wrap_angle(xn(S::kYaw));
      x = xn;
    }
    SimEpoch e;
    e.t_ns = s_to_ns(t);
    e.x = x;
    const auto z = h_imu(x, o.imu_lever_arm_b_m, o.gravity_m_s2, o.earth_rate_n_rad_s, nullptr);
    e.imu.t_ns = e.t_ns;
    for (int i = 0; i < 3; ++i) {
      e.imu.gyro_rad_s(i) = z(i) + o.gyro_noise_rad_s * rs.normal();
      e.imu.accel_m_s2(i) = z(3 + i) + o.accel_noise_m_s2 * rs.normal();
    }
    InclinometerModel im;
    im.specific_force = o.inclinometer_specific_force;
    im.colored = o.inclinometer_colored;
    im.r_b_m = o.imu_lever_arm_b_m;
    im.g_m_s2 = o.gravity_m_s2;
    const Vector2d zi = h_inclinometer(x, im, nullptr);
    e.incl.t_ns = e.t_ns;
    e.incl.roll_rad = zi(0) + o.inclinometer_noise_rad * rs.normal();
    e.incl.pitch_rad = zi(1) + o.inclinometer_noise_rad * rs.normal();
    const auto u = sim_input(c, t);
    e.thruster = {e.t_ns, u.f_N, u.alpha_rad};
    const bool in_outage = t >= c.outage_start_s && t < c.outage_end_s;
    if (k % gnss_every == 0 && !in_outage) {
      e.has_gnss = true;
      GnssMeasurement& g = e.gnss;
      g.t_ns = e.t_ns;
      g.quality = c.quality;
      g.has_position = g.has_heading = g.has_velocity = true;
      const Vector3d p = h_gnss_position(x, o.gnss_lever_arm_b_m, nullptr);
      g.p_n_m = p + Vector3d(gq.horizontal_m * rs.normal(), gq.horizontal_m * rs.normal(),
                             gq.vertical_m * rs.normal());
      g.heading_rad =
          core::wrap_angle(h_gnss_heading(x, nullptr) + o.gnss_heading_noise_rad * rs.normal());
      const Vector2d v = h_gnss_velocity(x, o.gnss_lever_arm_b_m, nullptr);
      g.v_n_m_s = v + o.gnss_velocity_noise_m_s * Vector2d(rs.normal(), rs.normal());
    }
    out.push_back(e);
  }
  return out;
}

/// Initial state drawn from N(truth, P0), so that NEES is chi-square from the first epoch.
inline StateVector draw_initial(const StateVector& truth, const StateCov& P0,
                                core::RandomStream& rs) {
  const Eigen::LLT<StateCov> llt(P0 + 1e-30 * StateCov::Identity());
  StateVector n;
  for (int i = 0; i < kStateDim; ++i)
    n(i) = rs.normal();
  StateVector x = truth + StateCov(llt.matrixL()) * n;
  x(StateID::kYaw) = core::wrap_angle(x(StateID::kYaw));
  return x;
}

/// An EKF started at the first epoch, its states drawn around the truth from its initial
/// covariance and its biases at their configured initial estimates.
inline Ekf start_ekf(const EkfOptions& o, const SimEpoch& e0, std::uint64_t seed) {
  using S = StateID;
  Ekf f(vessel::falcon360t_defaults(), o);
  core::RandomStream rs(seed, 99);
  const StateCov P0 = f.initial_covariance();
  StateVector x0 = e0.x;
  x0.segment<3>(S::kGyroBias) = o.initial_gyro_bias_rad_s;
  x0.segment<3>(S::kAccelBias) = o.initial_accel_bias_m_s2;
  // Truth biases lie inside P0, so draw the other states around the truth.
  StateVector xd = draw_initial(e0.x, P0, rs);
  xd.segment<6>(S::kGyroBias) = x0.segment<6>(S::kGyroBias);
  f.initialise(e0.t_ns, xd, P0);
  return f;
}

/// Feeds one epoch: the IMU sample advances the filter to t_k, then the epoch's other
/// measurements; the thruster input of t_k drives the prediction to t_{k+1} (as in the sim).
inline void feed(Estimator& f, const SimEpoch& e) {
  f.process(e.imu);
  f.process(e.incl);
  if (e.has_gnss)
    f.process(e.gnss);
  f.process(e.thruster);
}

} // namespace asvnav::filter::test
