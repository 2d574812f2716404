// The filter's discrete model (thesis eq. 5.1-5.11): analytic Jacobian against central
// differences, and physical checks (signs of the actuation, restoring, steady speed, stability).
#include "asvnav/vessel/discrete_model.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "asvnav/core/random.h"
#include "asvnav/core/rotation.h"
#include "asvnav/core/units.h"
#include "asvnav/vessel/dynamics.h"

using namespace asvnav;
using namespace asvnav::vessel;

namespace {

ModelVector random_state(core::RandomStream& rng) {
  ModelVector x;
  for (int i = 0; i < 3; ++i)
    x(i) = rng.uniform(-100.0, 100.0);
  x(3) = rng.uniform(-deg2rad(30.0), deg2rad(30.0));
  x(4) = rng.uniform(-deg2rad(30.0), deg2rad(30.0));
  // Heading near +-180 deg, where wrapping happens.
  x(5) = (rng.uniform() < 0.5 ? -1.0 : 1.0) * (kPi - rng.uniform(0.0, 0.05));
  // Surge away from 0 where |u| is not differentiable; both signs.
  x(6) = (rng.uniform() < 0.5 ? -1.0 : 1.0) * rng.uniform(0.1, 3.0);
  for (int i = 7; i < 12; ++i)
    x(i) = rng.uniform(-1.0, 1.0);
  for (int i = 12; i < 18; ++i)
    x(i) = rng.uniform(-2.0, 2.0);
  return x;
}

ModelVector diff(const ModelVector& a, const ModelVector& b) {
  ModelVector d = a - b;
  d(5) = core::wrap_angle(d(5));
  return d;
}

} // namespace

class DiscreteModelJacobian : public ::testing::TestWithParam<bool> {};

TEST_P(DiscreteModelJacobian, MatchesCentralDifferences) {
  DiscreteModel::Options o;
  o.midpoint_kinematics = GetParam(); // Euler step (eq. 5.6) or the midpoint rule
  const DiscreteModel model(falcon360t_defaults(), o);
  core::RandomStream rng(20261213);
  const double h = 1e-6;
  for (int trial = 0; trial < 200; ++trial) {
    const ModelVector x = random_state(rng);
    const ThrusterInput u{rng.uniform(0.0, 94.0), rng.uniform(-kPi / 4, kPi / 4)};
    const ModelJacobian F = model.jacobian(x, u);
    ModelJacobian Fn;
    for (int j = 0; j < kModelDim; ++j) {
      ModelVector xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      Fn.col(j) = diff(model.step(xp, u), model.step(xm, u)) / (2.0 * h);
    }
    // Tolerance: central-difference truncation (h^2 f''' ~ 1e-11) plus the rounding of the
    // differenced outputs, a few eps * |f_i| / h (f_i up to ~1e4 for 100 m heave offsets).
    const ModelVector fx = model.step(x, u);
    const double eps = std::numeric_limits<double>::epsilon();
    for (int i = 0; i < kModelDim; ++i) {
      const double tol = 1e-8 + 8.0 * eps * (std::abs(fx(i)) + std::abs(x(i)) + 1.0) / h;
      for (int j = 0; j < kModelDim; ++j)
        ASSERT_NEAR(F(i, j), Fn(i, j), tol) << "entry (" << i << "," << j << ") trial " << trial;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EulerAndMidpoint, DiscreteModelJacobian, ::testing::Bool());

namespace {

// Attitude after one step of Ts at constant body rates, by RK4 with 2000 substeps (error
// ~1e-20 rad here): the reference for the kinematic rows' order of accuracy.
Vector3d attitude_reference(const Vector3d& eta0, const Vector3d& w, double Ts) {
  auto f = [&](const Vector3d& e) -> Vector3d { return core::T_nb(e(0), e(1)) * w; };
  Vector3d e = eta0;
  const int n = 2000;
  const double h = Ts / n;
  for (int i = 0; i < n; ++i) {
    const Vector3d k1 = f(e), k2 = f(e + 0.5 * h * k1), k3 = f(e + 0.5 * h * k2),
                   k4 = f(e + h * k3);
    e += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return e;
}

} // namespace

TEST(DiscreteModel, MidpointAttitudeStepIsSecondOrder) {
  // Constant, correlated roll and pitch rates with yaw rate, 20 deg of roll and 10 deg of
  // pitch: the Euler step's one-step attitude error is O(Ts^2) (halving Ts divides it by 4),
  // the midpoint rule's O(Ts^3) (by 8). Ratios above 6 and below 5 separate the orders.
  ModelVector x = ModelVector::Zero();
  x(3) = deg2rad(20.0);
  x(4) = deg2rad(10.0);
  x(5) = 0.3;
  x.segment<3>(9) = Vector3d(0.3, 0.25, 0.1);
  const ThrusterInput u{0.0, 0.0};
  for (bool midpoint : {false, true}) {
    double err[2];
    for (int k = 0; k < 2; ++k) {
      DiscreteModel::Options o;
      o.Ts_s = 0.02 / (1 << k);
      o.midpoint_kinematics = midpoint;
      o.wrap_heading = false;
      const DiscreteModel m(falcon360t_defaults(), o);
      const Vector3d ref = attitude_reference(x.segment<3>(3), x.segment<3>(9), o.Ts_s);
      err[k] = (m.step(x, u).segment<3>(3) - ref).norm();
    }
    const double ratio = err[0] / err[1];
    if (midpoint)
      EXPECT_GT(ratio, 6.0) << "midpoint: " << err[0] << " -> " << err[1];
    else
      EXPECT_LT(ratio, 5.0) << "Euler: " << err[0] << " -> " << err[1];
  }
}

// In a water current with the Coriolis terms: df/dx (the attitude acts also through
// nu_c = R^T v_c) and df/d v_c against central differences (the tolerance as above).
TEST(DiscreteModelInCurrent, JacobiansMatchCentralDifferences) {
  DiscreteModel::Options o;
  o.midpoint_kinematics = true;
  o.coriolis = true;
  const DiscreteModel model(falcon360t_defaults(), o);
  core::RandomStream rng(20261216);
  const double h = 1e-6, eps = std::numeric_limits<double>::epsilon();
  auto step = [&](const ModelVector& x, const ThrusterInput& u, const Vector2d& c) {
    ModelVector xn;
    ModelJacobian F;
    model.step_with_jacobian(x, u, c, xn, F, nullptr);
    return xn;
  };
  for (int trial = 0; trial < 200; ++trial) {
    const ModelVector x = random_state(rng);
    const ThrusterInput u{rng.uniform(0.0, 94.0), rng.uniform(-kPi / 4, kPi / 4)};
    Vector2d c(rng.uniform(-0.8, 0.8), rng.uniform(-0.8, 0.8));
    // Keep the water-relative surge away from 0, where |u_r| is not differentiable.
    const Matrix3d R = core::R_nb(x(3), x(4), x(5));
    if (std::abs(x(6) - (c(0) * R(0, 0) + c(1) * R(1, 0))) < 0.05)
      c.setZero();
    ModelVector fx;
    ModelJacobian F;
    DiscreteModel::CurrentJacobian G;
    model.step_with_jacobian(x, u, c, fx, F, &G);
    ModelJacobian Fn;
    for (int j = 0; j < kModelDim; ++j) {
      ModelVector xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      Fn.col(j) = diff(step(xp, u, c), step(xm, u, c)) / (2.0 * h);
    }
    DiscreteModel::CurrentJacobian Gn;
    for (int j = 0; j < 2; ++j) {
      Vector2d cp = c, cm = c;
      cp(j) += h;
      cm(j) -= h;
      Gn.col(j) = diff(step(x, u, cp), step(x, u, cm)) / (2.0 * h);
    }
    for (int i = 0; i < kModelDim; ++i) {
      const double tol = 1e-8 + 8.0 * eps * (std::abs(fx(i)) + std::abs(x(i)) + 1.0) / h;
      for (int j = 0; j < kModelDim; ++j)
        ASSERT_NEAR(F(i, j), Fn(i, j), tol) << "F(" << i << "," << j << ") trial " << trial;
      for (int j = 0; j < 2; ++j)
        ASSERT_NEAR(G(i, j), Gn(i, j), tol) << "G(" << i << "," << j << ") trial " << trial;
    }
  }
}

// At level attitude and the equilibrium draught the restoring terms vanish, so without thrust
// the discrete model's acceleration rows (damping on the water-relative velocity, Coriolis,
// -omega x nu_c) must equal the simulator's continuous 6-DOF dynamics (an independent
// implementation of thesis eq. 3.1) to rounding.
TEST(DiscreteModelInCurrent, AccelerationRowsEqualTheTruthDynamicsWhenLevel) {
  DiscreteModel::Options o;
  o.coriolis = true;
  const VesselParams p = falcon360t_defaults();
  const DiscreteModel model(p, o);
  const Dynamics truth(p);
  core::RandomStream rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    ModelVector x = random_state(rng);
    x(2) = x(3) = x(4) = 0.0;
    const Vector3d current_n(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), 0.0);
    ModelVector xn;
    ModelJacobian F;
    model.step_with_jacobian(x, ThrusterInput{}, current_n.head<2>(), xn, F, nullptr);
    const Vector6d ref =
        truth.nu_dot(x.head<6>(), x.segment<6>(6), Vector6d::Zero(), current_n, Vector2d::Zero());
    for (int i = 0; i < 6; ++i)
      EXPECT_NEAR(xn(12 + i), ref(i), 1e-12 * (1.0 + std::abs(ref(i)))) << i << " trial " << trial;
  }
}

TEST(DiscreteModel, StepWithJacobianAgreesWithStep) {
  const DiscreteModel model(falcon360t_defaults());
  core::RandomStream rng(7);
  const ModelVector x = random_state(rng);
  const ThrusterInput u{30.0, 0.3};
  ModelVector xn;
  ModelJacobian F;
  model.step_with_jacobian(x, u, xn, F);
  EXPECT_EQ(xn, model.step(x, u));
  EXPECT_EQ(F, model.jacobian(x, u));
  EXPECT_LE(std::abs(xn(5)), kPi);
}

TEST(DiscreteModel, InputVectorUsesTotalInertiaAndLeverArms) {
  const VesselParams p = falcon360t_defaults();
  const DiscreteModel model(p);
  const Vector6d M = p.total_inertia();
  // Total surge inertia 400 kg * 1.1 (DESIGN.md).
  EXPECT_DOUBLE_EQ(M(0), 440.0);
  const ModelVector b0 = model.b(0.0);
  EXPECT_DOUBLE_EQ(b0(12), 1.0 / 440.0);
  EXPECT_DOUBLE_EQ(b0(13), 0.0);
  EXPECT_DOUBLE_EQ(b0(16), p.l_z_m / M(4)); // thruster below CG: forward thrust lifts the bow
  EXPECT_GT(b0(16), 0.0);
  EXPECT_EQ(b0.head<12>(), (Eigen::Matrix<double, 12, 1>::Zero()));
  // alpha > 0 pushes the stern to starboard: positive sway, bow turns to port (negative yaw),
  // heel to port (negative roll) because the thrust acts below the CG.
  const ModelVector b1 = model.b(0.5);
  EXPECT_GT(b1(13), 0.0);
  EXPECT_LT(b1(17), 0.0);
  EXPECT_LT(b1(15), 0.0);
  EXPECT_DOUBLE_EQ(b1(17), p.l_x_m * std::sin(0.5) / M(5));
}

TEST(DiscreteModel, RestoringAndDragOpposeMotion) {
  const DiscreteModel model(falcon360t_defaults());
  ModelVector x = ModelVector::Zero();
  x(3) = 0.1;
  x(4) = -0.1;
  x(2) = 0.05;
  ModelVector xn = model.step(x, {});
  EXPECT_LT(xn(15), 0.0);
  EXPECT_GT(xn(16), 0.0);
  EXPECT_LT(xn(14), 0.0);
  EXPECT_NEAR(xn(15), -23.269 * 0.1, 1e-12);
  x.setZero();
  x(6) = -2.0; // reversing: drag pushes forward, nonlinear part too
  xn = model.step(x, {});
  EXPECT_NEAR(xn(12), (0.11 + 0.0005 * 2.0) * 2.0, 1e-12);
}

TEST(DiscreteModel, SteadySurgeSpeedMatchesForceBalance) {
  // (d_x + d_x,nl u) u = f / M_11 (eq. 5.8 at rest acceleration), solved for u > 0.
  const VesselParams p = falcon360t_defaults();
  const DiscreteModel model(p);
  const double f = 30.0, a = f / p.total_inertia()(0);
  const double u_ss =
      (-p.d_x_per_s + std::sqrt(p.d_x_per_s * p.d_x_per_s + 4.0 * p.d_x_nl_per_m * a)) /
      (2.0 * p.d_x_nl_per_m);
  ModelVector x = ModelVector::Zero();
  // 200 s = 22 surge time constants (1/d_x = 9.1 s): residual transient < 1e-9 m/s.
  for (int k = 0; k < 40000; ++k)
    x = model.step(x, {f, 0.0});
  EXPECT_NEAR(x(6), u_ss, 1e-6);
  EXPECT_NEAR(x(12), 0.0, 1e-8);
}

TEST(DiscreteModel, StableAtRestWithThreeIntegrators) {
  // At rest, x, y and psi are pure integrators (|lambda| = 1); every other mode decays. A
  // destabilising restoring sign or heave left undamped would push modes onto or outside
  // the unit circle.
  const DiscreteModel model(falcon360t_defaults());
  const ModelJacobian F = model.jacobian(ModelVector::Zero(), {});
  Eigen::EigenSolver<ModelJacobian> es(F);
  int on_circle = 0;
  for (int i = 0; i < kModelDim; ++i) {
    const double m = std::abs(es.eigenvalues()(i));
    EXPECT_LE(m, 1.0 + 1e-12);
    if (m > 1.0 - 1e-9)
      ++on_circle;
  }
  EXPECT_EQ(on_circle, 3);
  DiscreteModel::Options o;
  o.heave_restoring = false;
  const ModelJacobian F2 =
      DiscreteModel(falcon360t_defaults(), o).jacobian(ModelVector::Zero(), {});
  Eigen::EigenSolver<ModelJacobian> es2(F2);
  on_circle = 0;
  for (int i = 0; i < kModelDim; ++i)
    if (std::abs(es2.eigenvalues()(i)) > 1.0 - 1e-9)
      ++on_circle;
  EXPECT_EQ(on_circle, 5); // without heave restoring, z and w are integrators as well
}

TEST(VesselParams, DerivedQuantities) {
  const VesselParams p = falcon360t_defaults();
  // Box inertia (DESIGN.md): Ix = m (B^2 + H^2) / 12.
  EXPECT_NEAR(p.Ix_kg_m2, 400.0 * (1.75 * 1.75 + 0.85 * 0.85) / 12.0, 1e-12);
  EXPECT_NEAR(p.Iz_kg_m2, 400.0 * (3.5 * 3.5 + 1.75 * 1.75) / 12.0, 1e-12);
  // GM_T * m g / M_44 reproduces B_phi (small-angle restoring equal to the filter's).
  EXPECT_NEAR(p.GM_T_m() * p.mass_kg * kGravity / p.total_inertia()(3), p.B_phi_per_s2, 1e-12);
  EXPECT_NEAR(p.GM_L_m() * p.mass_kg * kGravity / p.total_inertia()(4), p.B_theta_per_s2, 1e-12);
  EXPECT_GT(p.GM_T_m(), 0.0);
  // Heave: omega_z^2 = k_z / M_33 with M_33 = 2 m.
  EXPECT_NEAR(p.heave_B_per_s2(), 61870.0 / 800.0, 1e-12);
  EXPECT_NEAR(p.heave_d_per_s(), 2.0 * 0.3 * std::sqrt(61870.0 / 800.0), 1e-12);
  ASSERT_EQ(p.throttle_table.size(), 7u);
  EXPECT_NEAR(p.throttle_table.back().first, deg2rad(45.0), 1e-15);
  EXPECT_EQ(p.throttle_table.back().second, 0.0);
}
