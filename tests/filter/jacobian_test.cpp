// Every analytic Jacobian of the filter against central differences at random states with
// roll/pitch up to 30 deg and heading near +-180 deg (DESIGN.md, "Tests").
// Tolerance: central differences with h = 1e-6 have truncation error ~h^2 |f'''| ~ 1e-12 and
// rounding error ~eps |f| / h ~ 1e-10 |f|; 1e-6 (relative to max(1, |J|)) is far above both
// and far below any real mistake (a wrong sign or term is O(1) of the entry).
#include <gtest/gtest.h>

#include "asvnav/filter/measurement_models.h"
#include "asvnav/filter/process_model.h"
#include "test_support.h"

namespace asvnav::filter {
namespace {

using S = StateID;
constexpr int kTrials = 60;

template <int M>
void expect_close(const Eigen::Matrix<double, M, kStateDim>& A,
                  const Eigen::Matrix<double, M, kStateDim>& N, const char* what, int trial) {
  for (int r = 0; r < M; ++r) {
    for (int c = 0; c < kStateDim; ++c) {
      const double tol = 1e-6 * std::max(1.0, std::abs(N(r, c)));
      ASSERT_NEAR(A(r, c), N(r, c), tol)
          << what << " trial " << trial << " row " << r << " col " << c;
    }
  }
}

TEST(MeasurementJacobians, GnssPosition) {
  core::RandomStream rs(12);
  const Vector3d lever(0.4, -0.6, -1.2);
  for (int i = 0; i < kTrials; ++i) {
    const StateVector x = test::random_state(rs, i);
    MeasJacobian<3> H;
    h_gnss_position(x, lever, &H);
    const auto N = test::numeric_jacobian<3>(
        [&](const StateVector& s) { return h_gnss_position(s, lever, nullptr); }, x);
    expect_close<3>(H, N, "gnss position", i);
  }
}

TEST(MeasurementJacobians, GnssHeading) {
  core::RandomStream rs(13);
  for (int i = 0; i < kTrials; ++i) {
    const StateVector x = test::random_state(rs, i);
    MeasJacobian<1> H;
    h_gnss_heading(x, &H);
    const auto N = test::numeric_jacobian<1>(
        [&](const StateVector& s) {
          Eigen::Matrix<double, 1, 1> z;
          z(0) = h_gnss_heading(s, nullptr);
          return z;
        },
        x, {0});
    expect_close<1>(H, N, "gnss heading", i);
  }
}

TEST(MeasurementJacobians, HeadingInnovationWrapsAcrossPi) {
  StateVector x = StateVector::Zero();
  x(S::kYaw) = kPi - 0.01;
  const double z = -kPi + 0.01; // 0.02 rad away across the cut
  const double y = core::wrap_angle(z - h_gnss_heading(x, nullptr));
  EXPECT_NEAR(y, 0.02, 1e-12);
}

TEST(MeasurementJacobians, GnssVelocity) {
  core::RandomStream rs(14);
  const Vector3d lever(0.4, -0.6, -1.2);
  for (int i = 0; i < kTrials; ++i) {
    const StateVector x = test::random_state(rs, i);
    MeasJacobian<2> H;
    h_gnss_velocity(x, lever, &H);
    const auto N = test::numeric_jacobian<2>(
        [&](const StateVector& s) { return h_gnss_velocity(s, lever, nullptr); }, x);
    expect_close<2>(H, N, "gnss velocity", i);
  }
}

TEST(MeasurementJacobians, Inclinometer) {
  core::RandomStream rs(15);
  for (bool sf : {false, true}) {
    for (bool colored : {false, true}) {
      InclinometerModel m;
      m.specific_force = sf;
      m.colored = colored;
      m.colored_gain_now = 0.53; // the exact block-noise model's weights (both states used)
      m.colored_gain_previous = 0.43;
      m.r_b_m = sf ? Vector3d(0.3, -0.2, -0.5) : Vector3d::Zero();
      m.delay_s = sf ? 0.05 : 0.0; // exaggerated, so a wrong delay term shows
      for (int i = 0; i < kTrials; ++i) {
        const StateVector x = test::random_state(rs, i);
        MeasJacobian<2> H;
        h_inclinometer(x, m, &H);
        const auto N = test::numeric_jacobian<2>(
            [&](const StateVector& s) { return h_inclinometer(s, m, nullptr); }, x);
        expect_close<2>(H, N, "inclinometer", i);
      }
    }
  }
}

TEST(MeasurementModels, InclinometerSeesTheTurnAsTilt) {
  // Level, surging at v = 1.5 m/s while yawing at r = 0.1 rad/s: the centripetal specific
  // force omega x v = (0, r u, 0) tilts the measured roll by atan(r u / g), with no
  // change of the true attitude (the effect the thesis's identity row ignores).
  StateVector x = StateVector::Zero();
  x(StateID::kVel) = 1.5;
  x(StateID::kRate + 2) = 0.1;
  InclinometerModel m;
  const Vector2d z = h_inclinometer(x, m, nullptr);
  EXPECT_NEAR(z(0), std::atan2(-0.15, m.g_m_s2), 1e-12);
  EXPECT_NEAR(z(1), 0.0, 1e-12);
  m.specific_force = false;
  EXPECT_EQ(h_inclinometer(x, m, nullptr), Vector2d::Zero());
  // At rest the angles of -R^T g are the attitude itself (the inverse of the driver's atan2).
  StateVector y = StateVector::Zero();
  y(StateID::kRoll) = 0.4;
  y(StateID::kPitch) = -0.3;
  y(StateID::kYaw) = 2.0;
  m.specific_force = true;
  const Vector2d zr = h_inclinometer(y, m, nullptr);
  EXPECT_NEAR(zr(0), 0.4, 1e-12);
  EXPECT_NEAR(zr(1), -0.3, 1e-12);
}

TEST(MeasurementModels, InclinometerDelayReadsTheEarlierAttitude) {
  // Rolling at p = 0.5 rad/s through phi = 0.3, a sensor delay tau reads the angle of
  // tau ago, phi - tau p, to first order.
  StateVector x = StateVector::Zero();
  x(StateID::kRoll) = 0.3;
  x(StateID::kPitch) = 0.1;
  x(StateID::kRate) = 0.5;
  InclinometerModel m;
  m.delay_s = 0.01;
  const Vector2d z = h_inclinometer(x, m, nullptr);
  StateVector earlier = x;
  earlier(StateID::kRoll) -= m.delay_s * 0.5; // phi_dot = p for q = r = 0 (eq. 2.29 T)
  m.delay_s = 0.0;
  const Vector2d z0 = h_inclinometer(earlier, m, nullptr);
  // First order in tau p = 5e-3 rad: the neglected terms are (tau p)^2 ~ 2.5e-5 rad.
  EXPECT_NEAR(z(0), z0(0), 5e-5);
  EXPECT_NEAR(z(1), z0(1), 5e-5);
  EXPECT_GT(std::abs(z(0) - x(StateID::kRoll)), 4e-3); // the delay does show
}

TEST(MeasurementJacobians, GyroAndAccelerometer) {
  core::RandomStream rs(16);
  const Vector3d r_imu(0.3, 0.2, -0.5);
  // An Earth rate some thousand times the real one, so that its attitude columns are as large
  // as the others (the model is linear in it).
  for (const Vector3d& w_ie : {Vector3d::Zero().eval(), Vector3d(0.03, -0.02, 0.05)}) {
    for (int i = 0; i < kTrials; ++i) {
      const StateVector x = test::random_state(rs, i);
      MeasJacobian<6> H;
      h_imu(x, r_imu, kGravity, w_ie, &H);
      const auto N = test::numeric_jacobian<6>(
          [&](const StateVector& s) { return h_imu(s, r_imu, kGravity, w_ie, nullptr); }, x);
      expect_close<6>(H, N, "imu", i);
    }
  }
}

// Each model's Jacobian is zero outside the state block the update multiplies by
// (measurement_models.h): at random states, every lever arm nonzero, the inclinometer with its
// specific-force row, delay and colored states (the widest configuration).
template <int M> bool zero_outside(const MeasJacobian<M>& H, StateBlock b) {
  MeasJacobian<M> E = H;
  E.middleCols(b.first, b.size).setZero();
  return E.isZero(0.0);
}

TEST(MeasurementJacobians, ZeroOutsideTheirStateBlocks) {
  core::RandomStream rs(19);
  const Vector3d lever(0.4, -0.6, -1.2), imu(0.1, 0.2, -0.3);
  InclinometerModel im;
  im.colored = true;
  im.colored_gain_now = 0.7;
  im.colored_gain_previous = 0.2;
  im.r_b_m = imu;
  im.delay_s = 0.02;
  for (int i = 0; i < kTrials; ++i) {
    const StateVector x = test::random_state(rs, i);
    MeasJacobian<3> Hp;
    h_gnss_position(x, lever, &Hp);
    EXPECT_TRUE(zero_outside<3>(Hp, kGnssPositionBlock));
    MeasJacobian<1> Hh;
    h_gnss_heading(x, &Hh);
    EXPECT_TRUE(zero_outside<1>(Hh, kGnssHeadingBlock));
    MeasJacobian<2> Hv;
    h_gnss_velocity(x, lever, &Hv);
    EXPECT_TRUE(zero_outside<2>(Hv, kGnssVelocityBlock));
    MeasJacobian<6> Hi;
    h_imu(x, imu, 9.81, Vector3d(1e-5, 0.0, -2e-5), &Hi);
    EXPECT_TRUE(zero_outside<6>(Hi, kImuBlock));
    MeasJacobian<2> Hc;
    h_inclinometer(x, im, &Hc);
    EXPECT_TRUE(zero_outside<2>(Hc, kInclinometerBlock));
  }
}

TEST(MeasurementModels, AccelerometerAtRestReadsMinusGravityInBody) {
  // Level and at rest the specific force is -g along z_b (z down). Rolled by phi > 0 the
  // starboard (y) axis tips down by phi, so the upward reaction -g has a component
  // -g sin(phi) along y_b: f = (0, -g sin(phi), -g cos(phi)).
  StateVector x = StateVector::Zero();
  Vector3d f = h_accel(x, Vector3d::Zero(), kGravity, nullptr);
  EXPECT_NEAR(f(2), -kGravity, 1e-12);
  x(S::kRoll) = 0.3;
  f = h_accel(x, Vector3d::Zero(), kGravity, nullptr);
  EXPECT_NEAR(f(0), 0.0, 1e-12);
  EXPECT_NEAR(f(1), -kGravity * std::sin(0.3), 1e-12);
  EXPECT_NEAR(f(2), -kGravity * std::cos(0.3), 1e-12);
}

class ProcessJacobian : public ::testing::TestWithParam<bool> {};

TEST_P(ProcessJacobian, MatchesCentralDifferences) {
  EkfOptions o;
  o.inclinometer_colored = GetParam();
  const ProcessModel pm(vessel::falcon360t_defaults(), o);
  core::RandomStream rs(17);
  for (int i = 0; i < kTrials; ++i) {
    const StateVector x = test::random_state(rs, i);
    const vessel::ThrusterInput u{rs.uniform(0.0, 94.0), rs.uniform(-0.7, 0.7)};
    StateVector xn;
    StateCov F;
    pm.step(x, u, xn, &F);
    const auto N = test::numeric_jacobian<kStateDim>(
        [&](const StateVector& s) {
          StateVector out;
          pm.step(s, u, out, nullptr);
          return out;
        },
        x, {S::kYaw});
    expect_close<kStateDim>(F, N, "process", i);
  }
}

// predict()'s block products against the dense F P F^T + Q with the full F of step() (which
// ProcessJacobian.MatchesNumerical checks against central differences). Tolerance: rounding of
// sums of up to 37 products of entries below 1e2, relative 1e-9.
TEST_P(ProcessJacobian, BlockPredictEqualsDenseProduct) {
  EkfOptions o;
  o.inclinometer_colored = GetParam();
  const ProcessModel pm(vessel::falcon360t_defaults(), o);
  core::RandomStream rs(18);
  for (int i = 0; i < 10; ++i) {
    StateVector x = test::random_state(rs, i);
    const vessel::ThrusterInput u{30.0, kPi / 5};
    Eigen::Matrix<double, kStateDim, kStateDim> A;
    for (int r = 0; r < kStateDim; ++r)
      for (int c = 0; c < kStateDim; ++c)
        A(r, c) = rs.normal();
    StateCov P = A * A.transpose() + StateCov::Identity();
    StateVector xn;
    StateCov F;
    pm.step(x, u, xn, &F);
    const StateCov expected = F * P * F.transpose() + pm.Q();
    pm.predict(x, P, u);
    EXPECT_LT((P - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff());
    EXPECT_TRUE(P == P.transpose()) << "the predicted covariance is not exactly symmetric";
    EXPECT_NEAR(core::wrap_angle(x(S::kYaw) - xn(S::kYaw)), 0.0, 1e-12);
    EXPECT_LT((x - xn).tail<kStateDim - 6>().cwiseAbs().maxCoeff(), 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(Colored, ProcessJacobian, ::testing::Bool());

TEST(ProcessModel, QFromDensities) {
  // Q = q^2 Ts for the random walks (thesis eq. 5.21), Gauss-Markov variance
  // sigma^2 (1 - exp(-2 beta Ts)) for the colored states.
  EkfOptions o;
  o.inclinometer_colored = true;
  const ProcessModel pm(vessel::falcon360t_defaults(), o);
  EXPECT_DOUBLE_EQ(pm.Q_independent()(S::kGyroBias),
                   o.gyro_bias_rw_rad_s_per_sqrt_s * o.gyro_bias_rw_rad_s_per_sqrt_s * o.Ts_s);
  const double d = std::exp(-o.inclinometer_colored_rate_per_s * o.Ts_s);
  EXPECT_DOUBLE_EQ(pm.colored_decay(), d);
  EXPECT_NEAR(pm.Q_independent()(S::kInclRoll),
              std::pow(o.inclinometer_colored_sigma_rad, 2) * (1 - d * d), 1e-20);
  // The lag states are a copy: no noise of their own.
  EXPECT_EQ(pm.Q_independent()(S::kInclRollPrev), 0.0);
  EXPECT_EQ(pm.Q_independent()(S::kInclPitchPrev), 0.0);
  o.inclinometer_colored = false;
  const ProcessModel pm0(vessel::falcon360t_defaults(), o);
  EXPECT_EQ(pm0.Q_independent()(S::kInclRoll), 0.0);
  EXPECT_EQ(pm0.colored_decay(), 0.0);
}

// The water level (tide, draught) lifts the floating hull with it: its random walk moves the
// down position and the heave equilibrium together, so z - z_eq, on which the stiff restoring
// acts, and the heave velocity see none of it. With the level as the only noise, from P = 0 at
// rest, var(z - z_eq) and P_ww stay zero (to rounding), while each of z and z_eq walks.
TEST(ProcessModel, TheWaterLevelMovesTheHullWithoutHeavingIt) {
  EkfOptions o;
  o.pos_noise_m_per_sqrt_s = o.pos_noise_down_m_per_sqrt_s = o.att_noise_rad_per_sqrt_s = 0.0;
  o.vel_noise_m_s_per_sqrt_s = o.rate_noise_rad_s_per_sqrt_s = 0.0;
  o.accel_disturbance_m_s2 = o.ang_accel_disturbance_rad_s2 = 0.0;
  o.model_error_accel_sigma_m_s2 = o.model_error_heave_sigma_m_s2 = 0.0;
  o.model_error_roll_pitch_sigma_rad_s2 = o.model_error_yaw_sigma_rad_s2 = 0.0;
  o.gyro_bias_rw_rad_s_per_sqrt_s = o.accel_bias_rw_m_s2_per_sqrt_s = 0.0;
  o.current_rw_m_s_per_sqrt_s = 0.0;
  o.heave_reference_rw_m_per_sqrt_s = 1e-3;
  const ProcessModel pm(vessel::falcon360t_defaults(), o);
  StateVector x = StateVector::Zero();
  StateCov P = StateCov::Zero();
  const int n = 200;
  for (int k = 0; k < n; ++k)
    pm.predict(x, P, vessel::ThrusterInput{0.0, 0.0});
  constexpr int z = S::kPos + 2, zr = S::kHeaveRef, w = S::kVel + 2;
  const double walk =
      n * o.heave_reference_rw_m_per_sqrt_s * o.heave_reference_rw_m_per_sqrt_s * o.Ts_s;
  EXPECT_NEAR(P(zr, zr), walk, 1e-12 * walk);
  EXPECT_NEAR(P(z, z), walk, 1e-12 * walk);
  EXPECT_LT(std::abs(P(z, z) + P(zr, zr) - 2 * P(z, zr)), 1e-12 * walk);
  EXPECT_LT(std::abs(P(w, w)), 1e-12 * walk);
}

} // namespace
} // namespace asvnav::filter
