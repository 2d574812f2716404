#include "asvnav/core/rotation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "asvnav/core/error.h"
#include "asvnav/core/random.h"
#include "asvnav/core/units.h"

using namespace asvnav;
using namespace asvnav::core;

namespace {
Vector3d random_euler(RandomStream& rng, double max_pitch = 1.5) {
  return {rng.uniform(-kPi, kPi), rng.uniform(-max_pitch, max_pitch), rng.uniform(-kPi, kPi)};
}
} // namespace

TEST(Rotation, ElementaryMatchesClosedForm) {
  RandomStream rng(1);
  for (int i = 0; i < 100; ++i) {
    const Vector3d e = random_euler(rng);
    const Matrix3d prod = R_z(e(2)) * R_y(e(1)) * R_x(e(0));
    EXPECT_LT((prod - R_nb(e)).norm(), 1e-14);
  }
}

TEST(Rotation, OrthonormalDeterminantOneTransposeIsInverse) {
  RandomStream rng(2);
  for (int i = 0; i < 200; ++i) {
    const Matrix3d R = R_nb(random_euler(rng));
    EXPECT_LT((R.transpose() * R - Matrix3d::Identity()).norm(), 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    EXPECT_LT((R.inverse() - R.transpose()).norm(), 1e-13);
  }
}

TEST(Rotation, KnownRotations) {
  // 90 deg yaw maps body x (forward) to NED east.
  const Vector3d v_n = R_nb(0, 0, kPi / 2) * Vector3d(1, 0, 0);
  EXPECT_NEAR(v_n(0), 0, 1e-15);
  EXPECT_NEAR(v_n(1), 1, 1e-15);
  // Positive pitch (bow up) maps body x to negative down.
  const Vector3d u_n = R_nb(0, 0.3, 0) * Vector3d(1, 0, 0);
  EXPECT_NEAR(u_n(2), -std::sin(0.3), 1e-15);
}

TEST(Rotation, EulerRoundTrip) {
  RandomStream rng(3);
  for (int i = 0; i < 500; ++i) {
    const Vector3d e = random_euler(rng, 1.55);
    const Vector3d back = euler_from_R(R_nb(e));
    EXPECT_NEAR(wrap_angle(back(0) - e(0)), 0, 1e-9);
    EXPECT_NEAR(back(1), e(1), 1e-9);
    EXPECT_NEAR(wrap_angle(back(2) - e(2)), 0, 1e-9);
  }
}

TEST(Rotation, TnbMatchesNumericalEulerDerivative) {
  // Integrate R_dot = R S(omega_b) exactly over tiny steps with a time-varying omega_b, then
  // compare the numerical derivative of the Euler angles with T_nb * omega_b (thesis eq. 2.9).
  Matrix3d R = R_nb(0.2, -0.4, 2.9);
  const double h = 1e-6;
  for (int k = 0; k < 50; ++k) {
    const double t = 0.1 * k;
    const Vector3d omega_b(0.3 * std::sin(t), -0.2 + 0.1 * t, 0.5 * std::cos(2 * t));
    const Vector3d e = euler_from_R(R);
    // Exact rotation increment exp(S(omega h)) via Rodrigues.
    auto expm = [](const Vector3d& w) {
      const double a = w.norm();
      const Matrix3d S = skew(w);
      if (a < 1e-12)
        return Matrix3d(Matrix3d::Identity() + S);
      return Matrix3d(Matrix3d::Identity() + std::sin(a) / a * S +
                      (1 - std::cos(a)) / (a * a) * S * S);
    };
    const Vector3d ep = euler_from_R(R * expm(omega_b * h));
    const Vector3d em = euler_from_R(R * expm(-omega_b * h));
    Vector3d num;
    for (int j = 0; j < 3; ++j)
      num(j) = wrap_angle(ep(j) - em(j)) / (2 * h);
    const Vector3d ana = T_nb(e(0), e(1)) * omega_b;
    EXPECT_LT((num - ana).norm(), 1e-6) << "k=" << k;
    R = R * expm(omega_b * 0.1);
  }
}

TEST(Rotation, TnbRefusesGimbalLock) {
  EXPECT_THROW(T_nb(0.1, kPi / 2), DomainError);
  EXPECT_THROW(T_nb(0.1, -kPi / 2), DomainError);
  EXPECT_THROW(T_nb(0.1, std::nan("")), DomainError);
  EXPECT_NO_THROW(T_nb(0.1, deg2rad(89.0)));
}

TEST(Rotation, JIsBlockDiagonal) {
  Vector6d eta;
  eta << 1, 2, 3, 0.1, 0.2, 0.3;
  const Matrix6d Jm = J(eta);
  EXPECT_LT((Jm.topLeftCorner<3, 3>() - R_nb(0.1, 0.2, 0.3)).norm(), 1e-15);
  EXPECT_LT((Jm.bottomRightCorner<3, 3>() - T_nb(0.1, 0.2)).norm(), 1e-15);
  EXPECT_EQ((Jm.topRightCorner<3, 3>().norm()), 0.0);
  EXPECT_EQ((Jm.bottomLeftCorner<3, 3>().norm()), 0.0);
}

TEST(Rotation, SkewIsCrossProduct) {
  RandomStream rng(4);
  for (int i = 0; i < 50; ++i) {
    const Vector3d a(rng.normal(), rng.normal(), rng.normal());
    const Vector3d b(rng.normal(), rng.normal(), rng.normal());
    EXPECT_LT((skew(a) * b - a.cross(b)).norm(), 1e-14);
    EXPECT_EQ((skew(a) + skew(a).transpose()).norm(), 0.0);
  }
}

TEST(Rotation, WrapAngle) {
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(deg2rad(190)), deg2rad(-170), 1e-12);
  EXPECT_NEAR(wrap_angle(deg2rad(-190)), deg2rad(170), 1e-12);
  EXPECT_DOUBLE_EQ(wrap_angle(0.5), 0.5);
}

// wrap_angle's shortcut for angles already in (-pi, pi] gives exactly what the full wrap gives,
// bit for bit, at random angles, at both ends of the interval and next to them, and for the
// values outside it (NaN stays NaN).
TEST(Rotation, WrapAngleShortcutIsTheFullWrapBitForBit) {
  auto same = [](double a) {
    const double f = wrap_angle(a), g = wrap_angle_outside(a);
    return std::isnan(a) ? std::isnan(f) && std::isnan(g)
                         : std::memcmp(&f, &g, sizeof f) == 0 && f > -kPi && f <= kPi;
  };
  RandomStream rng(5);
  for (int i = 0; i < 20000; ++i) {
    const double a = 4.0 * kPi * rng.normal();
    EXPECT_TRUE(same(a)) << a;
  }
  for (double e : {kPi, -kPi, 0.0, -0.0, 2.0 * kPi, -2.0 * kPi, 1e-300, 1e300})
    for (double a : {e, std::nextafter(e, 10.0), std::nextafter(e, -10.0)})
      EXPECT_TRUE(same(a)) << a;
  EXPECT_TRUE(same(std::nan("")));
  EXPECT_TRUE(std::isnan(wrap_angle(INFINITY)));
}
