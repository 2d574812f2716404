// Full 6-DOF model (thesis eq. 3.1): consistency with the filter's small-angle model, Coriolis
// energy property, current, actuation tables and limits, waves.
#include "asvnav/vessel/dynamics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "asvnav/core/random.h"
#include "asvnav/core/rotation.h"
#include "asvnav/core/units.h"
#include "asvnav/vessel/actuation.h"

using namespace asvnav;
using namespace asvnav::vessel;

TEST(Dynamics, SmallAngleFormEqualsDiscreteModelAcceleration) {
  // For states of size eps the full model differs from the filter's acceleration row
  // (eq. 5.6, 5.8, 5.11) only by Coriolis and trigonometric terms of order eps^2.
  const VesselParams p = falcon360t_defaults();
  const Dynamics dyn(p);
  const DiscreteModel disc(p);
  core::RandomStream rng(11);
  for (const double eps : {1e-2, 1e-3, 1e-4}) {
    for (int trial = 0; trial < 20; ++trial) {
      Vector6d eta, nu;
      for (int i = 0; i < 6; ++i) {
        eta(i) = rng.uniform(-eps, eps);
        nu(i) = rng.uniform(-eps, eps);
      }
      nu(0) = std::abs(nu(0));
      const ThrusterInput u{rng.uniform(0.0, 90.0), rng.uniform(-0.7, 0.7)};
      ModelVector x = ModelVector::Zero();
      x.head<6>() = eta;
      x.segment<6>(6) = nu;
      const Vector6d a_disc = disc.step(x, u).tail<6>();
      const Vector6d a_full = dyn.nu_dot(eta, nu, u, Disturbances{}, 0.0);
      // Bound: the second-order terms have coefficients of order (M_jj / M_ii) <= ~5 times the
      // largest restoring or thrust scale (~80 1/s^2 for heave).
      EXPECT_LT((a_full - a_disc).cwiseAbs().maxCoeff(), 500.0 * eps * eps)
          << "eps " << eps << " trial " << trial;
    }
  }
}

TEST(Dynamics, CoriolisDoesNoWork) {
  // nu^T C(nu) nu = 0 for C_RB and C_A in skew-symmetric form (Fossen): the Coriolis and
  // centripetal terms neither add nor remove kinetic energy.
  const Dynamics dyn(falcon360t_defaults());
  core::RandomStream rng(12);
  for (int trial = 0; trial < 100; ++trial) {
    Vector6d nu;
    for (int i = 0; i < 6; ++i)
      nu(i) = rng.uniform(-2.0, 2.0);
    const Vector6d c = dyn.coriolis(nu);
    EXPECT_NEAR(nu.dot(c), 0.0, 1e-10 * (1.0 + c.norm()));
    EXPECT_GT(c.norm(), 0.0);
  }
}

TEST(Dynamics, RestoringMatchesMetacentricForm) {
  const VesselParams p = falcon360t_defaults();
  const Dynamics dyn(p);
  Vector6d eta = Vector6d::Zero();
  eta(3) = deg2rad(5.0);
  const Vector6d g = dyn.restoring(eta);
  const double W = p.mass_kg * kGravity;
  EXPECT_NEAR(g(3), W * p.GM_T_m() * std::sin(eta(3)) * std::cos(eta(3)), 1e-9);
  EXPECT_GT(g(3), 0.0); // left-hand side of eq. 3.1: opposes positive roll
  eta.setZero();
  eta(2) = 0.01; // 1 cm deeper: pushed up by k_z * z
  EXPECT_NEAR(dyn.restoring(eta)(2), p.heave_stiffness_N_per_m * 0.01, 1e-9);
  const Vector6d nd = dyn.nu_dot(eta, Vector6d::Zero(), ThrusterInput{}, Disturbances{}, 0.0);
  EXPECT_NEAR(nd(2), -p.heave_B_per_s2() * 0.01, 1e-12);
}

TEST(Dynamics, VesselAtRestInCurrentDriftsWithIt) {
  const Dynamics dyn(falcon360t_defaults());
  Disturbances d;
  d.current_n_m_per_s = Vector3d(0.3, -0.4, 0.0);
  Vector6d eta = Vector6d::Zero();
  eta(5) = 1.0; // heading 57 deg
  Vector6d nu = Vector6d::Zero();
  nu.head<3>() = core::R_nb(0, 0, 1.0).transpose() * d.current_n_m_per_s;
  // Moving with the water and not rotating: no relative velocity, no force.
  EXPECT_LT(dyn.nu_dot(eta, nu, ThrusterInput{}, d, 0.0).norm(), 1e-14);
  // At rest in {n}: the water drags it along the current, in the current's direction.
  const Vector6d a = dyn.nu_dot(eta, Vector6d::Zero(), ThrusterInput{}, d, 0.0);
  const Vector3d a_n = core::R_nb(0, 0, 1.0) * a.head<3>();
  EXPECT_NEAR(a_n.normalized().dot(d.current_n_m_per_s.normalized()), 1.0, 0.05);
}

TEST(Actuation, ThrottleTableInterpolationAndInverse) {
  const VesselParams p = falcon360t_defaults();
  EXPECT_NEAR(thrust_from_lever(p, deg2rad(40.0)), 32.905, 1e-12);
  EXPECT_NEAR(thrust_from_lever(p, deg2rad(42.5)), 32.905 / 2.0, 1e-12);
  EXPECT_NEAR(thrust_from_lever(p, deg2rad(17.5)), (94.284 + 89.597) / 2.0, 1e-12);
  EXPECT_EQ(thrust_from_lever(p, deg2rad(60.0)), 0.0);
  EXPECT_EQ(thrust_from_lever(p, deg2rad(5.0)), 94.284);
  EXPECT_NEAR(lever_from_thrust(p, 30.0), deg2rad(45.0 - 5.0 * 30.0 / 32.905), 1e-12);
  for (double f = 0.0; f <= 94.0; f += 3.7)
    EXPECT_NEAR(thrust_from_lever(p, lever_from_thrust(p, f)), f, 1e-9);
}

TEST(Actuation, LimitsAndMoments) {
  const VesselParams p = falcon360t_defaults();
  const ThrusterInput l = limit_input(p, {150.0, deg2rad(60.0)});
  EXPECT_EQ(l.f_N, 94.0);
  EXPECT_NEAR(l.alpha_rad, deg2rad(45.0), 1e-15);
  EXPECT_EQ(limit_input(p, {-5.0, -2.0}).f_N, 0.0);
  EXPECT_NEAR(limit_input(p, {-5.0, -2.0}).alpha_rad, -deg2rad(45.0), 1e-15);
  // tau = [F; r x F] (eq. 3.26) against the cross product.
  const ThrusterInput u{50.0, 0.4};
  const Vector6d tau = thrust_tau(p, u);
  const Vector3d F(50.0 * std::cos(0.4), 50.0 * std::sin(0.4), 0.0);
  const Vector3d r(p.l_x_m, p.l_y_m, p.l_z_m);
  EXPECT_LT((tau.head<3>() - F).norm(), 1e-12);
  EXPECT_LT((tau.tail<3>() - r.cross(F)).norm(), 1e-12);
}

TEST(Waves, SeededAndHeadingDependent) {
  WaveOptions o;
  o.components = 5;
  o.slope_amplitude_min_rad = 0.01;
  o.slope_amplitude_max_rad = 0.03;
  const WaveTorques a(o, core::RandomStream(5)), b(o, core::RandomStream(5)),
      c(o, core::RandomStream(6));
  ASSERT_EQ(a.components().size(), 5u);
  EXPECT_EQ(a.slope_n(3.3), b.slope_n(3.3));
  EXPECT_NE(a.slope_n(3.3), c.slope_n(3.3));
  for (const auto& k : a.components()) {
    EXPECT_GE(k.slope_amplitude_rad, 0.01);
    EXPECT_LE(k.slope_amplitude_rad, 0.03);
    EXPECT_GE(k.omega_rad_per_s, 2.0 * kPi / o.period_max_s);
    EXPECT_LE(k.omega_rad_per_s, 2.0 * kPi / o.period_min_s);
  }
  // A slope rising towards the north pitches a north-heading vessel bow-up and heels an
  // east-heading one to starboard (its port side faces north and is lifted).
  const VesselParams p = falcon360t_defaults();
  const Dynamics dyn(p);
  Vector6d eta = Vector6d::Zero();
  const Vector6d t0 = dyn.wave_tau(eta, Vector2d(0.02, 0.0));
  EXPECT_GT(t0(4), 0.0);
  EXPECT_NEAR(t0(3), 0.0, 1e-12);
  eta(5) = kPi / 2;
  const Vector6d t1 = dyn.wave_tau(eta, Vector2d(0.02, 0.0));
  EXPECT_GT(t1(3), 0.0);
  EXPECT_NEAR(t1(4), 0.0, 1e-12);
}

TEST(Waves, StepperMatchesDirectEvaluation) {
  WaveOptions o;
  o.components = 6;
  o.period_min_s = 1.5;
  o.period_max_s = 4.0;
  o.slope_amplitude_min_rad = 0.01;
  o.slope_amplitude_max_rad = 0.04;
  const WaveTorques w(o, core::RandomStream(9));
  const double dt = 0.00025;
  WaveStepper st(w, dt);
  st.reset(1.0);
  // 2000 rotations (one re-synchronisation interval of the simulator is 2000 half steps):
  // rounding grows like n * eps ~ 1e-13 of the amplitude.
  for (int k = 1; k <= 2000; ++k) {
    st.advance();
    ASSERT_LT((st.slope() - w.slope_n(1.0 + k * dt)).norm(), 1e-12) << k;
  }
}
