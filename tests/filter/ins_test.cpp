// The strapdown INS: its mechanisation against the closed-form motion it must reproduce, every
// Jacobian against central differences on the error state (x [+] dx = ins_inject), and the
// filter on a level table, with late fixes and bad input (DESIGN.md, "Tests").
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "asvnav/core/error.h"
#include "asvnav/core/random.h"
#include "asvnav/core/rotation.h"
#include "asvnav/core/units.h"
#include "asvnav/filter/ins.h"
#include "asvnav/filter/ins_models.h"
#include "asvnav/filter/smoother.h"
#include "asvnav/geo/normal_gravity.h"
#include "asvnav/vessel/actuation.h"
#include "asvnav/vessel/dynamics.h"

namespace asvnav::filter {
namespace {

using E = InsErrorID;
using S = StateID;

Vector3d random_vec(core::RandomStream& rs, double s) {
  return {rs.uniform(-s, s), rs.uniform(-s, s), rs.uniform(-s, s)};
}

InsState random_ins_state(core::RandomStream& rs, int i) {
  InsState x;
  for (int k = 0; k < 3; ++k) {
    x.p_n(k) = rs.uniform(-50.0, 50.0);
    x.v_n(k) = rs.uniform(-2.0, 2.0);
    x.b_g(k) = rs.uniform(-1e-3, 1e-3);
    x.b_a(k) = rs.uniform(-0.05, 0.05);
  }
  x.k_g = random_vec(rs, 2e-3);
  x.e_g = random_vec(rs, 0.05);
  x.m_g = Eigen::Vector4d(rs.uniform(-2e-3, 2e-3), rs.uniform(-2e-3, 2e-3), rs.uniform(-2e-3, 2e-3),
                          rs.uniform(-2e-3, 2e-3));
  for (int k = 0; k < 2; ++k) {
    x.c_n(k) = rs.uniform(-0.5, 0.5);
    x.nu_m(k) = rs.uniform(-2.0, 2.0);
    x.a_m(k) = rs.uniform(-0.05, 0.05);
  }
  const double yaw = i % 3 == 0   ? kPi - rs.uniform(0.0, 1e-3)
                     : i % 3 == 1 ? -kPi + rs.uniform(0.0, 1e-3)
                                  : rs.uniform(-kPi, kPi);
  x.q_nb = Eigen::Quaterniond(core::R_nb(rs.uniform(-deg2rad(30.0), deg2rad(30.0)),
                                         rs.uniform(-deg2rad(30.0), deg2rad(30.0)), yaw));
  return x;
}

// x1 [-] x0: the error state that takes x0 to x1.
InsErrorVector difference(const InsState& x1, const InsState& x0) {
  InsErrorVector d;
  d.segment<3>(E::kPos) = x1.p_n - x0.p_n;
  d.segment<3>(E::kVel) = x1.v_n - x0.v_n;
  const Eigen::AngleAxisd aa(x0.q_nb.conjugate() * x1.q_nb);
  d.segment<3>(E::kAtt) = aa.angle() * aa.axis();
  d.segment<3>(E::kGyroBias) = x1.b_g - x0.b_g;
  d.segment<3>(E::kAccelBias) = x1.b_a - x0.b_a;
  d.segment<2>(E::kCurrent) = x1.c_n - x0.c_n;
  d.segment<2>(E::kModelVel) = x1.nu_m - x0.nu_m;
  d.segment<2>(E::kModelAccel) = x1.a_m - x0.a_m;
  d.segment<3>(E::kGyroZColumn) = x1.k_g - x0.k_g;
  d.segment<4>(E::kGyroCross) = x1.m_g - x0.m_g;
  d.segment<3>(E::kGnssError) = x1.e_g - x0.e_g;
  return d;
}

InsState plus(const InsState& x, const InsErrorVector& dx) {
  InsState y = x;
  ins_inject(y, dx);
  return y;
}

// Central differences of f over the error state at x (h = 1e-6), `angle_row` wrapped.
template <int M>
InsJacobian<M>
numeric_jacobian(const std::function<Eigen::Matrix<double, M, 1>(const InsState&)>& f,
                 const InsState& x, int angle_row = -1) {
  InsJacobian<M> J;
  const double h = 1e-6;
  for (int k = 0; k < kInsErrorDim; ++k) {
    const InsErrorVector d = InsErrorVector::Unit(k) * h;
    Eigen::Matrix<double, M, 1> diff = f(plus(x, d)) - f(plus(x, -d));
    if (angle_row >= 0)
      diff(angle_row) = core::wrap_angle(diff(angle_row));
    J.col(k) = diff / (2.0 * h);
  }
  return J;
}

// Tolerance as in jacobian_test.cpp: central differences with h = 1e-6 are good to ~1e-10
// relative; 1e-6 relative to max(1, |J|) is far above that and far below a wrong term.
template <int M> void expect_close(const InsJacobian<M>& A, const InsJacobian<M>& N, int trial) {
  for (int r = 0; r < M; ++r)
    for (int c = 0; c < kInsErrorDim; ++c)
      ASSERT_NEAR(A(r, c), N(r, c), 1e-6 * std::max(1.0, std::abs(N(r, c))))
          << "trial " << trial << " row " << r << " col " << c;
}

constexpr int kJacobianTrials = 60;
const Vector3d kLever(0.4, -0.6, -1.2);

TEST(InsJacobians, Position) {
  core::RandomStream rs(41);
  for (int i = 0; i < kJacobianTrials; ++i) {
    const InsState x = random_ins_state(rs, i);
    // The correlated error's scale: none, RTK fixed, or a float fix's (sigma ratios ~4 and 10).
    const Vector3d sc = i % 3 == 0   ? Vector3d::Zero()
                        : i % 3 == 1 ? Vector3d::Ones()
                                     : Vector3d(4.2, 4.2, 10.0);
    InsJacobian<3> H;
    ins_h_position(x, kLever, &H, sc);
    expect_close<3>(
        H,
        numeric_jacobian<3>(
            [&](const InsState& s) { return ins_h_position(s, kLever, nullptr, sc); }, x),
        i);
  }
}

// The position a receiver with a correlated error reports: the error scaled per axis.
TEST(InsModels, PositionWithTheCorrelatedGnssError) {
  InsState x;
  x.p_n = Vector3d(1.0, 2.0, 3.0);
  x.e_g = Vector3d(0.01, -0.02, 0.03);
  const Vector3d h = ins_h_position(x, Vector3d::Zero(), nullptr, Vector3d(2.0, 2.0, 5.0));
  EXPECT_NEAR(h(0), 1.02, 1e-15);
  EXPECT_NEAR(h(1), 1.96, 1e-15);
  EXPECT_NEAR(h(2), 3.15, 1e-15);
  EXPECT_EQ(ins_h_position(x, Vector3d::Zero(), nullptr), x.p_n);
}

TEST(InsJacobians, Velocity) {
  core::RandomStream rs(42);
  for (int i = 0; i < kJacobianTrials; ++i) {
    const InsState x = random_ins_state(rs, i);
    const Vector3d w = random_vec(rs, 0.5);
    InsJacobian<2> H;
    ins_h_velocity(x, kLever, w, &H);
    expect_close<2>(
        H,
        numeric_jacobian<2>(
            [&](const InsState& s) { return ins_h_velocity(s, kLever, w, nullptr); }, x),
        i);
  }
}

TEST(InsJacobians, Heading) {
  core::RandomStream rs(43);
  for (int i = 0; i < kJacobianTrials; ++i) {
    const InsState x = random_ins_state(rs, i);
    InsJacobian<1> H;
    ins_h_heading(x, &H);
    expect_close<1>(H,
                    numeric_jacobian<1>(
                        [](const InsState& s) {
                          return Eigen::Matrix<double, 1, 1>(ins_h_heading(s, nullptr));
                        },
                        x, 0),
                    i);
  }
}

TEST(InsJacobians, Inclinometer) {
  core::RandomStream rs(44);
  for (int i = 0; i < kJacobianTrials; ++i) {
    const InsState x = random_ins_state(rs, i);
    const Vector3d w = random_vec(rs, 0.5);
    InsJacobian<2> H;
    ins_h_inclinometer(x, w, 9.81, &H);
    expect_close<2>(
        H,
        numeric_jacobian<2>(
            [&](const InsState& s) { return ins_h_inclinometer(s, w, 9.81, nullptr); }, x, 0),
        i);
  }
}

TEST(InsJacobians, ModelVelocity) {
  core::RandomStream rs(49);
  const Vector3d l_imu(0.3, 0.1, -0.4);
  for (int i = 0; i < kJacobianTrials; ++i) {
    const InsState x = random_ins_state(rs, i);
    const Vector3d w = random_vec(rs, 0.5);
    InsJacobian<2> H;
    ins_h_model_velocity(x, l_imu, w, &H);
    expect_close<2>(
        H,
        numeric_jacobian<2>(
            [&](const InsState& s) { return ins_h_model_velocity(s, l_imu, w, nullptr); }, x),
        i);
  }
}

TEST(InsModels, ModelVelocityIsTheSurgeAndSwayThroughTheWater) {
  // Heading east at 1.5 m/s over ground in a 0.5 m/s current from the south (flowing north):
  // through the water the vessel moves at 1.5 m/s east and 0.5 m/s south, i.e. surge 1.5 and
  // sway 0.5 (to starboard is south when heading east).
  InsState x;
  x.q_nb = Eigen::Quaterniond(core::R_nb(0.0, 0.0, kPi / 2));
  x.v_n = Vector3d(0.0, 1.5, 0.0);
  x.c_n = Vector2d(0.5, 0.0);
  const Vector2d v = ins_h_model_velocity(x, Vector3d::Zero(), Vector3d::Zero(), nullptr);
  EXPECT_NEAR(v(0), 1.5, 1e-12);
  EXPECT_NEAR(v(1), 0.5, 1e-12);
}

TEST(InsJacobians, InclinometerAgainstTheAccelerometer) {
  core::RandomStream rs(47);
  for (int i = 0; i < kJacobianTrials; ++i) {
    const InsState x = random_ins_state(rs, i);
    const Vector3d f = random_vec(rs, 3.0) + Vector3d(0, 0, -9.81);
    InsJacobian<2> H;
    ins_h_inclinometer_accel(x, f, &H);
    expect_close<2>(
        H,
        numeric_jacobian<2>(
            [&](const InsState& s) { return ins_h_inclinometer_accel(s, f, nullptr); }, x, 0),
        i);
  }
}

TEST(InsModels, HeadingAndInclinometerReadTheEulerAnglesAtRest) {
  InsState x;
  x.q_nb = Eigen::Quaterniond(core::R_nb(0.1, -0.2, 2.5));
  EXPECT_NEAR(ins_h_heading(x, nullptr), 2.5, 1e-12);
  const Vector2d rp = ins_h_inclinometer(x, Vector3d::Zero(), 9.81, nullptr);
  EXPECT_NEAR(rp(0), 0.1, 1e-12);
  EXPECT_NEAR(rp(1), -0.2, 1e-12);
  // The accelerometer at rest reads -R^T g.
  const Vector2d ra =
      ins_h_inclinometer_accel(x, -x.R_nb().transpose() * Vector3d(0, 0, 9.81), nullptr);
  EXPECT_NEAR(ra(0), 0.1, 1e-12);
  EXPECT_NEAR(ra(1), -0.2, 1e-12);
}

// The error transition against central differences of one mechanisation step. Phi = I + A dt
// leaves out the higher terms of exp(A dt): their size is at most (|A| dt)^2 / 2 (|A| bounded
// by the sum of its blocks' norms), so that is the tolerance; at dt = 1 ms it is ~1e-4, and a
// wrong sign in any block (entries of |f| dt ~ 1e-2, |w| dt ~ 1e-3) is far outside it.
TEST(InsJacobians, TransitionMatchesTheMechanisation) {
  core::RandomStream rs(45);
  const double dt = 1e-3;
  const Vector3d g_n(0, 0, 9.81), w_ie = geo::earth_rate_ned_rad_s(57.0);
  for (int i = 0; i < kJacobianTrials; ++i) {
    const InsState x = random_ins_state(rs, i);
    const Vector3d w = random_vec(rs, 1.0), f = random_vec(rs, 3.0) + Vector3d(0, 0, -9.81);
    const double rate = i % 2 == 0 ? 0.0 : 1.0 / rs.uniform(1.0, 100.0); // the GNSS error's 1/tau
    const InsCov Phi = ins_transition(x, w, f, dt, w_ie, Eigen::Matrix2d::Zero(), false, rate);
    InsState x1 = x;
    ins_mechanise(x1, w, f, dt, g_n, w_ie);
    ins_decay_gnss_error(x1, dt, rate);
    const InsJacobian<kInsErrorDim> N = numeric_jacobian<kInsErrorDim>(
        [&](const InsState& s) {
          InsState s1 = s;
          ins_mechanise(s1, w, f, dt, g_n, w_ie);
          ins_decay_gnss_error(s1, dt, rate);
          return difference(s1, x1);
        },
        x);
    const double normA = 1.0 + 2.0 * w_ie.norm() + f.norm() + 1.0 + w.norm() + 1.0 + rate;
    const double tol = 0.5 * normA * normA * dt * dt + 1e-8;
    for (int r = 0; r < kInsErrorDim; ++r)
      for (int c = 0; c < kInsErrorDim; ++c)
        ASSERT_NEAR(Phi(r, c), N(r, c), tol) << "trial " << i << " row " << r << " col " << c;
  }
}

// The estimate's pose covariance (P_pos, P_att and their cross-covariance P_pos_att, for the ROS
// node's joint pose covariance) is J P J^T with J the Jacobian of (CG position, Euler angles)
// over the error state, here by central differences of ins_estimate itself.
TEST(InsJacobians, EstimatePoseCovarianceIsTheFirstOrderMapOfP) {
  core::RandomStream rs(61);
  EkfOptions sh;
  sh.imu_lever_arm_b_m = Vector3d(0.3, -0.2, 0.5);
  ImuMeasurement imu;
  imu.gyro_rad_s = Vector3d(0.01, -0.02, 0.05);
  imu.accel_m_s2 = Vector3d(0.1, 0.2, -9.8);
  for (int i = 0; i < kJacobianTrials; ++i) {
    const InsState x = random_ins_state(rs, i);
    InsCov A;
    for (int r = 0; r < kInsErrorDim; ++r)
      for (int c = 0; c < kInsErrorDim; ++c)
        A(r, c) = rs.normal();
    const InsCov P = A * A.transpose();
    Estimate e;
    ins_estimate(x, P, imu, sh, e);
    const InsJacobian<6> J = numeric_jacobian<6>(
        [&](const InsState& s) {
          Estimate es;
          ins_estimate(s, P, imu, sh, es);
          Eigen::Matrix<double, 6, 1> y;
          y << es.x.segment<3>(S::kPos), es.x.segment<3>(S::kAtt);
          return y;
        },
        x, 5);
    const Eigen::Matrix<double, 6, 6> C = J * P * J.transpose();
    // The differences are good to ~1e-10 relative (expect_close); through P (entries ~24) and
    // two Jacobians, 1e-6 of the largest entry is far above that and far below a wrong block.
    const double tol = 1e-6 * (1.0 + C.cwiseAbs().maxCoeff());
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        ASSERT_NEAR(e.P_pos(r, c), C(r, c), tol) << "trial " << i;
        ASSERT_NEAR(e.P_att(r, c), C(3 + r, 3 + c), tol) << "trial " << i;
        ASSERT_NEAR(e.P_pos_att(r, c), C(r, 3 + c), tol) << "trial " << i;
      }
  }
}

TEST(InsModels, BlockCovariancePropagationIsTheDenseProduct) {
  core::RandomStream rs(48);
  for (int i = 0; i < kJacobianTrials; ++i) {
    const InsState x = random_ins_state(rs, i);
    const Vector3d w = random_vec(rs, 1.0), f = random_vec(rs, 3.0) + Vector3d(0, 0, -9.81);
    const Vector3d w_ie = geo::earth_rate_ned_rad_s(57.0);
    Eigen::Matrix<double, kInsErrorDim, kInsErrorDim> L;
    for (int k = 0; k < L.size(); ++k)
      L.data()[k] = rs.uniform(-1.0, 1.0);
    InsCov P = L * L.transpose();
    const Eigen::Matrix2d F =
        -Eigen::Vector2d(rs.uniform(0.05, 0.5), rs.uniform(0.05, 0.5)).asDiagonal().toDenseMatrix();
    const bool model = i % 2 == 0;
    const double rate = i % 3 == 0 ? 0.0 : 1.0 / rs.uniform(1.0, 100.0); // the GNSS error's 1/tau
    const InsCov Phi = ins_transition(x, w, f, 0.005, w_ie, F, model, rate);
    const InsCov dense = Phi * P * Phi.transpose();
    // The smoother's C Phi^T, for a C that is not symmetric.
    InsCov C = L;
    const InsCov dense_c = C * Phi.transpose();
    ins_times_transition_transpose(C, x, w, f, 0.005, w_ie, F, model, rate);
    ins_propagate_covariance(P, x, w, f, 0.005, w_ie, F, model, rate);
    // Rounding only: the entries are sums of ~15 terms of order |P| ~ 15.
    ASSERT_LT((P - dense).cwiseAbs().maxCoeff(), 1e-12 * dense.cwiseAbs().maxCoeff()) << i;
    ASSERT_LT((C - dense_c).cwiseAbs().maxCoeff(), 1e-12 * dense_c.cwiseAbs().maxCoeff()) << i;
  }
}

// The model's Jacobian against central differences of the hull model's surge and sway
// acceleration (vessel/dynamics.h) at zero rates, where it is exact.
TEST(InsJacobians, ModelDampingAtZeroRate) {
  const vessel::VesselParams p = vessel::falcon360t_defaults();
  const vessel::Dynamics dyn(p);
  core::RandomStream rs(50);
  for (int i = 0; i < kJacobianTrials; ++i) {
    const Vector2d nu_m(rs.uniform(-2.0, 2.0), rs.uniform(-0.5, 0.5));
    const Vector6d tau = vessel::thrust_tau(p, {rs.uniform(0.0, 90.0), rs.uniform(-0.5, 0.5)});
    auto acc = [&](const Vector2d& v) {
      Vector6d nu = Vector6d::Zero();
      nu.head<2>() = v;
      return Vector2d(
          dyn.nu_dot(Vector6d::Zero(), nu, tau, Vector3d::Zero(), Vector2d::Zero()).head<2>());
    };
    Eigen::Matrix2d N;
    for (int k = 0; k < 2; ++k) {
      const Vector2d d = Vector2d::Unit(k) * 1e-6;
      N.col(k) = (acc(nu_m + d) - acc(nu_m - d)) / 2e-6;
    }
    const Eigen::Matrix2d F = ins_model_jacobian(p, nu_m);
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c)
        ASSERT_NEAR(F(r, c), N(r, c), 1e-6 * std::max(1.0, std::abs(N(r, c)))) << i;
  }
}

// The reset Jacobian: the covariance of the error about the new nominal state is G P G^T to
// first order; check G against the difference of x [+] (dx + e) and (x [+] dx) [+] G e.
TEST(InsJacobians, ResetJacobian) {
  core::RandomStream rs(46);
  for (int i = 0; i < kJacobianTrials; ++i) {
    const InsState x = random_ins_state(rs, i);
    InsErrorVector dx;
    for (int k = 0; k < kInsErrorDim; ++k)
      dx(k) = rs.uniform(-0.05, 0.05);
    InsState xr = x;
    const InsCov G = ins_inject(xr, dx);
    const InsJacobian<kInsErrorDim> N = numeric_jacobian<kInsErrorDim>(
        [&](const InsState& s) { return difference(s, xr); }, plus(x, dx));
    // N maps a perturbation about x [+] dx (to the right) onto the error about xr; it equals
    // the identity here, and G differs from it by the reset's first-order term, which
    // vanishes with dx: |G - I| = |dtheta| / 2.
    for (int r = 0; r < kInsErrorDim; ++r)
      for (int c = 0; c < kInsErrorDim; ++c)
        ASSERT_NEAR(N(r, c), r == c ? 1.0 : 0.0, 1e-6) << "trial " << i;
    // The reset of an error e about the old nominal x: (x [+] (dx + e)) [-] xr = G e + O(e^2).
    const InsJacobian<kInsErrorDim> Nr =
        numeric_jacobian<kInsErrorDim>([&](const InsState& s) { return difference(s, xr); }, x);
    // Nr is d/de of (x [+] e) [-] xr at e = 0; at e = dx it is G. Differences at dx:
    InsJacobian<kInsErrorDim> Ndx;
    for (int k = 0; k < kInsErrorDim; ++k) {
      const InsErrorVector d = InsErrorVector::Unit(k) * 1e-6;
      Ndx.col(k) = (difference(plus(x, dx + d), xr) - difference(plus(x, dx - d), xr)) / 2e-6;
    }
    (void)Nr;
    // G is that derivative to first order in dtheta: the terms left out are O(|dtheta|^2).
    const double th = dx.segment<3>(E::kAtt).norm();
    for (int r = 0; r < kInsErrorDim; ++r)
      for (int c = 0; c < kInsErrorDim; ++c)
        ASSERT_NEAR(G(r, c), Ndx(r, c), th * th + 1e-8) << "trial " << i << " " << r << "," << c;
  }
}

TEST(InsModels, AnInsAtRestOnTheRotatingEarthStaysWhereItIs) {
  // A level IMU at rest: the gyro reads the Earth's rate in {b}, the accelerometer minus
  // gravity. The mechanisation must hold position, velocity and attitude.
  const double lat = 57.05;
  const Vector3d w_ie = geo::earth_rate_ned_rad_s(lat);
  const Vector3d g_n(0, 0, 9.8167);
  InsState x;
  x.q_nb = Eigen::Quaterniond(core::R_nb(0.02, -0.01, 1.0));
  const Matrix3d R = x.R_nb();
  const Vector3d w_b = R.transpose() * w_ie, f_b = -R.transpose() * g_n;
  for (int k = 0; k < 200 * 600; ++k) // 10 minutes at 200 Hz
    ins_mechanise(x, w_b, f_b, 0.005, g_n, w_ie);
  EXPECT_LT(x.p_n.norm(), 1e-6);
  EXPECT_LT(x.v_n.norm(), 1e-8);
  EXPECT_LT(Eigen::AngleAxisd(x.q_nb.conjugate() * Eigen::Quaterniond(R)).angle(), 1e-9);
}

TEST(InsModels, AConstantTurnAtConstantSpeedIsACircle) {
  // Flat Earth without rotation: a vessel at speed V turning at r: after a full turn it is back
  // where it started, with its velocity (the accelerometer reads the centripetal r V sideways).
  const double V = 1.5, r = 0.1, dt = 0.005;
  const Vector3d g_n(0, 0, 9.81);
  InsState x;
  x.v_n = Vector3d(V, 0, 0);
  const Vector3d w(0, 0, r), f(0, r * V, -9.81);
  const int n = static_cast<int>(std::lround(2.0 * kPi / r / dt));
  for (int k = 0; k < n; ++k)
    ins_mechanise(x, w, f, dt, g_n, Vector3d::Zero());
  // The steps' count rounds the turn's period 2 pi / r by up to dt / 2: up to V dt / 2 apart.
  EXPECT_LT(x.p_n.norm(), V * dt);
  EXPECT_LT((x.v_n - Vector3d(V, 0, 0)).norm(), r * V * dt);
}

// ---- The filter ----------------------------------------------------------------------------

EkfOptions table_options() {
  EkfOptions o;
  o.gravity_m_s2 = 9.8167;
  o.earth_rate_n_rad_s = geo::earth_rate_ned_rad_s(57.05);
  o.gnss_lever_arm_b_m = Vector3d(0.3, 0.2, -1.0);
  o.init_sigma_gyro_bias_rad_s = deg_per_h_to_rad_per_s(10.0);
  o.init_sigma_accel_bias_m_s2 = mg_to_m_per_s2(0.5);
  return o;
}

struct Truth {
  Vector3d p_cg = Vector3d(3.0, -2.0, 0.0);
  Vector3d euler = Vector3d(deg2rad(2.0), deg2rad(-1.0), deg2rad(40.0));
  Vector3d b_g = Vector3d::Zero(), b_a = Vector3d::Zero();
};

// A level table: IMU samples at 200 Hz, inclinometer with them, GNSS at 5 Hz; the fix is
// delivered `gnss_delay_s` after its time of validity. Returns the filter after T seconds.
void run_table(Ins& ins, const EkfOptions& o, const Truth& tr, std::uint64_t seed, double T,
               double gnss_delay_s, const std::function<void()>& after_imu = {},
               int gnss_every = 40) {
  core::RandomStream rs(seed);
  const Matrix3d R = core::R_nb(tr.euler);
  const Vector3d g_n(0, 0, o.gravity_m_s2);
  const TimeNs Ts = s_to_ns(o.Ts_s);
  const int n = static_cast<int>(T / o.Ts_s);
  std::vector<GnssMeasurement> queue;
  for (int k = 1; k <= n; ++k) {
    const TimeNs t = k * Ts;
    ImuMeasurement m;
    m.t_ns = t;
    for (int i = 0; i < 3; ++i) {
      m.gyro_rad_s(i) = rs.normal(0.0, o.gyro_noise_rad_s);
      m.accel_m_s2(i) = rs.normal(0.0, o.accel_noise_m_s2);
    }
    m.gyro_rad_s += R.transpose() * o.earth_rate_n_rad_s + tr.b_g;
    m.accel_m_s2 += -R.transpose() * g_n + tr.b_a;
    ins.process(m);
    if (after_imu)
      after_imu();
    InclinometerMeasurement c;
    c.t_ns = t;
    c.roll_rad = tr.euler(0) + rs.normal(0.0, o.inclinometer_noise_rad);
    c.pitch_rad = tr.euler(1) + rs.normal(0.0, o.inclinometer_noise_rad);
    ins.process(c);
    if (k % gnss_every == 0) {
      GnssMeasurement g;
      g.t_ns = t;
      g.quality = FixQuality::kRtkFixed;
      g.has_position = g.has_heading = g.has_velocity = true;
      const auto& q = o.gnss_position_noise[static_cast<int>(FixQuality::kRtkFixed)];
      g.p_n_m = tr.p_cg + R * o.gnss_lever_arm_b_m +
                Vector3d(rs.normal(0.0, q.horizontal_m), rs.normal(0.0, q.horizontal_m),
                         rs.normal(0.0, q.vertical_m));
      g.heading_rad = tr.euler(2) + rs.normal(0.0, o.gnss_heading_noise_rad);
      g.v_n_m_s = Vector2d(rs.normal(0.0, o.gnss_velocity_noise_m_s),
                           rs.normal(0.0, o.gnss_velocity_noise_m_s));
      queue.push_back(g);
    }
    // The first fix starts the filter on time, so that runs with other delays start alike.
    while (!queue.empty() &&
           (!ins.initialised() || queue.front().t_ns + s_to_ns(gnss_delay_s) <= t)) {
      ins.process(queue.front());
      queue.erase(queue.begin());
    }
  }
  for (const GnssMeasurement& g : queue) // the fixes still in flight arrive
    ins.process(g);
}

// Roll, pitch and the gyro biases converge on a level table, and their errors are inside the
// filter's sigmas, with either inclinometer model: over 8 seeds and two models, the 5
// normalised errors each (80) exceed 3 sigma with probability 0.0027 each if the filter is
// consistent; P(3 or more of 80) = 0.2 %.
TEST(Ins, LevelTableConvergesRollPitchAndGyroBiasesWithinTheirSigmas) {
  EkfOptions o = table_options();
  int outside = 0;
  for (const bool from_accel : {true, false}) {
    InsOptions io;
    io.inclinometer_from_accelerometer = from_accel;
    io.inclinometer_acceleration_sigma_m_s2 = 0.0; // at rest there is none
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      core::RandomStream rb(1000 + seed);
      Truth tr;
      for (int i = 0; i < 3; ++i) {
        tr.b_g(i) = rb.normal(0.0, o.init_sigma_gyro_bias_rad_s);
        tr.b_a(i) = rb.normal(0.0, o.init_sigma_accel_bias_m_s2);
      }
      Ins ins(o, io);
      run_table(ins, o, tr, seed, 300.0, 0.0);
      ASSERT_TRUE(ins.initialised());
      const Estimate e = ins.estimate();
      const double err[5] = {e.x(S::kRoll) - tr.euler(0), e.x(S::kPitch) - tr.euler(1),
                             e.x(S::kGyroBias) - tr.b_g(0), e.x(S::kGyroBias + 1) - tr.b_g(1),
                             e.x(S::kGyroBias + 2) - tr.b_g(2)};
      const double sig[5] = {e.sigma(S::kRoll), e.sigma(S::kPitch), e.sigma(S::kGyroBias),
                             e.sigma(S::kGyroBias + 1), e.sigma(S::kGyroBias + 2)};
      for (int i = 0; i < 5; ++i)
        outside += std::abs(err[i]) > 3.0 * sig[i];
      // Converged: the gyro biases at least halved from their turn-on spread; with the
      // centripetal model (the attitude measured directly), roll and pitch at least as well as
      // the inclinometer alone holds a tilt that the gyro's angle random walk q moves,
      // sigma^2 = q s sqrt(dt) (the steady state of a random walk measured with noise s every
      // dt, for q^2 dt << s^2): the INS has the inclinometer and more.
      EXPECT_LT(sig[2], 0.5 * o.init_sigma_gyro_bias_rad_s);
      EXPECT_LT(sig[3], 0.5 * o.init_sigma_gyro_bias_rad_s);
      if (!from_accel) {
        const double q = o.gyro_noise_rad_s * std::sqrt(o.Ts_s);
        const double rp_bound =
            std::sqrt(q * o.inclinometer_noise_rad * std::sqrt(io.inclinometer_interval_s));
        EXPECT_LT(sig[0], rp_bound);
        EXPECT_LT(sig[1], rp_bound);
      }
      EXPECT_EQ(e.mode, Mode::kAided);
    }
  }
  EXPECT_LE(outside, 2);
}

// The same table run with its fixes on time and 0.12 s (24 epochs) late, within the 1 s buffer:
// the estimates agree to rounding, and every late fix is applied.
void expect_late_fixes_match_on_time(std::uint64_t seed, int gnss_every) {
  const EkfOptions o = table_options();
  Truth tr;
  tr.b_g = Vector3d(1e-5, -2e-5, 3e-5);
  tr.b_a = Vector3d(1e-3, 2e-3, -1e-3);
  Ins on_time(o), late(o);
  run_table(on_time, o, tr, seed, 30.0, 0.0, {}, gnss_every);
  run_table(late, o, tr, seed, 30.0, 0.12, {}, gnss_every);
  const Estimate a = on_time.estimate(), b = late.estimate();
  for (int i = 0; i < 24; ++i)
    EXPECT_NEAR(a.x(i), b.x(i), 1e-9 * std::max(1.0, std::abs(a.x(i)))) << i;
  EXPECT_GT(late.counters().gnss_position.applied_late, 100u);
  EXPECT_EQ(late.counters().gnss_position.rejected_too_late, 0u);
}

TEST(Ins, LateFixesGiveTheSameEstimateAsFixesOnTime) {
  expect_late_fixes_match_on_time(7, 40);
}

// The replay starts from the checkpoint at or before a late fix's epoch (Ins::kCheckpointEvery):
// fixes every 41 epochs fall between checkpoints three times in four.
TEST(Ins, LateFixesBetweenCheckpointsGiveTheSameEstimateAsFixesOnTime) {
  expect_late_fixes_match_on_time(8, 41);
}

// Late measurements are taken up to buffer_s old, not older, although the ring keeps the few
// epochs before that window for its checkpoints: a fix 1.0 s late (200 epochs, inside the 1 s
// buffer) is applied, one 1.015 s late (203 epochs) is too late (all but the first, on time, and
// the few still in flight at the end of the run, which arrive less late).
TEST(Ins, TheLateWindowIsTheBuffer) {
  const EkfOptions o = table_options();
  ASSERT_EQ(o.buffer_s, 1.0);
  const Truth tr;
  Ins inside(o), outside(o);
  run_table(inside, o, tr, 9, 10.0, 1.0, {}, 41);
  run_table(outside, o, tr, 9, 10.0, 1.015, {}, 41);
  EXPECT_GT(inside.counters().gnss_position.applied_late, 40u);
  EXPECT_EQ(inside.counters().gnss_position.rejected_too_late, 0u);
  EXPECT_GT(outside.counters().gnss_position.rejected_too_late, 40u);
}

// ---- The smoother's forward pass (filter/smoother.h; its algebra: smoother_test.cpp) -------

struct SmoothedRun {
  std::vector<SmootherNode> nodes;
  std::vector<SmoothedError> smoothed;
  std::vector<Estimate> filtered; // the filter's output at each epoch
  InsState x_end;
  InsCov P_end;
};

SmoothedRun smoothed_table(const EkfOptions& o, const Truth& tr, std::uint64_t seed, double T,
                           double gnss_delay_s) {
  SmoothedRun r;
  Ins ins(o);
  ins.enable_smoothing([&r](const SmootherNode& n) { r.nodes.push_back(n); });
  run_table(ins, o, tr, seed, T, gnss_delay_s, [&] {
    if (ins.initialised())
      r.filtered.push_back(ins.estimate());
  });
  ins.finish_smoothing();
  r.smoothed = rts_smooth(r.nodes);
  r.x_end = ins.state();
  r.P_end = ins.P();
  return r;
}

Estimate smoothed_at(const SmoothedRun& r, std::size_t i, const EkfOptions& o) {
  return smoothed_estimate(r.nodes[i], r.smoothed[i], o);
}

// A late fix is applied at its own epoch and the epochs after it run again (the replay): the
// nodes they close are closed again, so the nodes are those of the fixes on time.
TEST(Ins, SmootherNodesAreTheSameWithLateFixes) {
  const EkfOptions o = table_options();
  Truth tr;
  tr.b_g = Vector3d(1e-5, -2e-5, 3e-5);
  tr.b_a = Vector3d(1e-3, 2e-3, -1e-3);
  const SmoothedRun a = smoothed_table(o, tr, 7, 20.0, 0.0);
  const SmoothedRun b = smoothed_table(o, tr, 7, 20.0, 0.12);
  // A node every 0.1 s from the start, the node followed at the end and the last node.
  ASSERT_GE(a.nodes.size(), 190u);
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    ASSERT_EQ(a.nodes[i].t_ns, b.nodes[i].t_ns) << i;
    EXPECT_LT((a.nodes[i].dx - b.nodes[i].dx).norm(), 1e-9 * (1.0 + a.nodes[i].dx.norm())) << i;
    EXPECT_LT((a.nodes[i].G - b.nodes[i].G).norm(), 1e-7 * (1.0 + a.nodes[i].G.norm())) << i;
    EXPECT_LT((a.nodes[i].D - b.nodes[i].D).norm(), 1e-9 * a.nodes[i].D.norm()) << i;
    EXPECT_LT((a.smoothed[i].dx - b.smoothed[i].dx).norm(), 1e-7 * (1.0 + a.smoothed[i].dx.norm()));
  }
}

// The smoothed covariance is never larger than the filter's at the same epoch (the smoother
// has all the data the filter had, and more), and at the last epoch the smoothed state is the
// filter's.
TEST(Ins, SmoothedSigmasAreNeverLargerAndTheLastNodeIsTheFilter) {
  const EkfOptions o = table_options();
  Truth tr;
  tr.b_g = Vector3d(2e-5, 1e-5, -3e-5);
  tr.b_a = Vector3d(-1e-3, 1e-3, 2e-3);
  const SmoothedRun r = smoothed_table(o, tr, 11, 30.0, 0.05);
  std::size_t f = 0, compared = 0;
  for (std::size_t i = 0; i < r.nodes.size(); ++i) {
    while (f < r.filtered.size() && r.filtered[f].t_ns < r.nodes[i].t_ns)
      ++f;
    if (f == r.filtered.size() || r.filtered[f].t_ns != r.nodes[i].t_ns)
      continue;
    const Estimate s = smoothed_at(r, i, o);
    for (int k : {int{S::kPos}, S::kPos + 2, int{S::kRoll}, int{S::kPitch}, int{S::kYaw},
                  S::kGyroBias + 2, S::kAccelBias + 2})
      EXPECT_LE(s.sigma(k), r.filtered[f].sigma(k) * (1.0 + 1e-9)) << "node " << i << " " << k;
    ++compared;
  }
  EXPECT_GT(compared, 250u);
  InsState x;
  InsCov P;
  smoothed_state(r.nodes.back(), r.smoothed.back(), x, P);
  EXPECT_EQ(r.nodes.back().t_ns, r.nodes.back().t_next_ns); // the last node
  EXPECT_EQ(r.nodes[r.nodes.size() - 2].t_next_ns, r.nodes.back().t_ns);
  EXPECT_EQ((x.p_n - r.x_end.p_n).norm(), 0.0);
  EXPECT_EQ(x.q_nb.angularDistance(r.x_end.q_nb), 0.0);
  EXPECT_EQ((x.b_g - r.x_end.b_g).norm(), 0.0);
  EXPECT_EQ((P - r.P_end).norm(), 0.0);
}

// Early in the run the smoother knows what the filter learns later: the gyro biases' sigmas at
// 20 s are smaller than the filter's, and the smoothed roll, pitch and gyro-bias errors are
// inside their sigmas: over 8 seeds the 5 normalised errors each (40) exceed 3 sigma with
// probability 0.0027 each for a consistent smoother; P(2 or more of 40) = 0.5 %.
TEST(Ins, SmoothedErrorsEarlyInTheRunAreInsideSmallerSigmas) {
  const EkfOptions o = table_options();
  int outside = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    core::RandomStream rb(2000 + seed);
    Truth tr;
    for (int i = 0; i < 3; ++i) {
      tr.b_g(i) = rb.normal(0.0, o.init_sigma_gyro_bias_rad_s);
      tr.b_a(i) = rb.normal(0.0, o.init_sigma_accel_bias_m_s2);
    }
    const SmoothedRun r = smoothed_table(o, tr, seed, 60.0, 0.0);
    std::size_t i = 0;
    while (i < r.nodes.size() && ns_to_s(r.nodes[i].t_ns) < 20.0)
      ++i;
    ASSERT_LT(i, r.nodes.size());
    std::size_t f = 0;
    while (f < r.filtered.size() && r.filtered[f].t_ns < r.nodes[i].t_ns)
      ++f;
    ASSERT_LT(f, r.filtered.size());
    const Estimate s = smoothed_at(r, i, o);
    const Estimate& fe = r.filtered[f];
    for (int k = 0; k < 3; ++k)
      EXPECT_LT(s.sigma(S::kGyroBias + k), 0.9 * fe.sigma(S::kGyroBias + k)) << seed << " " << k;
    const double err[5] = {s.x(S::kRoll) - tr.euler(0), s.x(S::kPitch) - tr.euler(1),
                           s.x(S::kGyroBias) - tr.b_g(0), s.x(S::kGyroBias + 1) - tr.b_g(1),
                           s.x(S::kGyroBias + 2) - tr.b_g(2)};
    const double sig[5] = {s.sigma(S::kRoll), s.sigma(S::kPitch), s.sigma(S::kGyroBias),
                           s.sigma(S::kGyroBias + 1), s.sigma(S::kGyroBias + 2)};
    for (int k = 0; k < 5; ++k)
      outside += std::abs(err[k]) > 3.0 * sig[k];
  }
  EXPECT_LE(outside, 1);
}

TEST(Ins, BadInputIsRejectedAndCounted) {
  const EkfOptions o = table_options();
  Truth tr;
  tr.b_g.setZero();
  tr.b_a.setZero();
  Ins ins(o);
  ImuMeasurement m;
  m.t_ns = 1000;
  EXPECT_EQ(ins.process(m), Status::kNotInitialised);
  m.gyro_rad_s(1) = kNaN;
  EXPECT_EQ(ins.process(m), Status::kRejectedInvalid);
  GnssMeasurement g;
  g.t_ns = 5;
  g.quality = FixQuality::kRtkFixed;
  g.has_position = true;
  g.p_n_m = Vector3d(kNaN, 0, 0);
  EXPECT_EQ(ins.process(g), Status::kRejectedInvalid);
  EXPECT_EQ(ins.counters().gnss_position.rejected_invalid, 1u);
  EXPECT_FALSE(ins.initialised());

  run_table(ins, o, tr, 3, 5.0, 0.0);
  ASSERT_TRUE(ins.initialised());
  ImuMeasurement back;
  back.t_ns = ins.time_ns() - 1;
  EXPECT_EQ(ins.process(back), Status::kRejectedTime);
  InclinometerMeasurement c;
  c.t_ns = ins.time_ns() + s_to_ns(1.0);
  c.roll_rad = 2.0; // beyond 90 deg
  EXPECT_EQ(ins.process(c), Status::kRejectedInvalid);
  GnssMeasurement old;
  old.t_ns = 1;
  old.quality = FixQuality::kRtkFixed;
  old.has_position = true;
  EXPECT_EQ(ins.process(old), Status::kRejectedTime);
  // A fix 20 m off is gated, not applied.
  GnssMeasurement off;
  off.t_ns = ins.time_ns() + 1000;
  off.quality = FixQuality::kRtkFixed;
  off.has_position = true;
  off.p_n_m = tr.p_cg + Vector3d(20.0, 0, 0);
  EXPECT_EQ(ins.process(off), Status::kRejectedGate);
  const Estimate e = ins.estimate();
  EXPECT_TRUE(e.x.allFinite());
  EXPECT_LT((e.x.segment<3>(S::kPos) - tr.p_cg).norm(), 0.1);
}

TEST(Ins, OptionsOutOfRangeAreAConfigError) {
  InsOptions io;
  io.inclinometer_interval_s = -1.0;
  EXPECT_THROW(Ins(EkfOptions{}, io), ConfigError);
  io = InsOptions{};
  io.inclinometer_acceleration_sigma_m_s2 = kNaN;
  EXPECT_THROW(Ins(EkfOptions{}, io), ConfigError);
}

} // namespace
} // namespace asvnav::filter
