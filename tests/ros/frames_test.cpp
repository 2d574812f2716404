// The NED/FRD -> ENU/FLU conversion at the ROS boundary (ros/frames.h) against hand-derived
// cases and round trips.
#include "frames.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "asvnav/core/random.h"
#include "asvnav/core/rotation.h"
#include "asvnav/core/units.h"

using namespace asvnav;
using namespace asvnav::rep103;
using asvnav::core::RandomStream;

namespace {

// Rounding of a few products of unit-size numbers.
constexpr double kTol = 1e-12;

Vector3d random_euler(RandomStream& rng) {
  return {rng.uniform(-kPi, kPi), rng.uniform(-1.5, 1.5), rng.uniform(-kPi, kPi)};
}

// A random symmetric positive definite matrix with entries of order 1.
template <int N> Eigen::Matrix<double, N, N> random_covariance(RandomStream& rng) {
  Eigen::Matrix<double, N, N> A;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j)
      A(i, j) = rng.normal();
  return A * A.transpose() + 0.1 * Eigen::Matrix<double, N, N>::Identity();
}

} // namespace

TEST(Rep103, VectorsHandCases) {
  // North 1, east 2, down 3 is east 2, north 1, up -3.
  EXPECT_LT((enu_from_ned(Vector3d(1, 2, 3)) - Vector3d(2, 1, -3)).norm(), kTol);
  // Forward 1, starboard 2, down 3 is forward 1, left -2, up -3.
  EXPECT_LT((flu_from_frd(Vector3d(1, 2, 3)) - Vector3d(1, -2, -3)).norm(), kTol);
  // At rest the specific force points up: (0, 0, -g) in FRD, (0, 0, +g) in FLU (REP 145).
  EXPECT_LT((flu_from_frd(Vector3d(0, 0, -9.81)) - Vector3d(0, 0, 9.81)).norm(), kTol);
  // Each change is its own inverse.
  EXPECT_LT((enu_from_ned() * enu_from_ned() - Matrix3d::Identity()).norm(), kTol);
  EXPECT_LT((flu_from_frd() * flu_from_frd() - Matrix3d::Identity()).norm(), kTol);
}

TEST(Rep103, OrientationHandCases) {
  // Level, bow to the north: FLU's x (forward) is ENU's y, a yaw of +90 deg about up.
  const Eigen::Quaterniond north = orientation_enu_flu(Matrix3d::Identity());
  const Eigen::Quaterniond yaw90(Eigen::AngleAxisd(kPi / 2, Vector3d::UnitZ()));
  EXPECT_LT(north.angularDistance(yaw90), kTol);
  // Bow to the east (psi = 90 deg): FLU is ENU, the identity.
  EXPECT_LT(orientation_enu_flu(core::R_nb(0, 0, kPi / 2))
                .angularDistance(Eigen::Quaterniond::Identity()),
            kTol);
  // Bow to the east, 10 deg starboard down: the same motion is a roll of +10 deg about FLU's x
  // (its left side, y, turns up).
  const double a = deg2rad(10.0);
  const Eigen::Quaterniond roll(Eigen::AngleAxisd(a, Vector3d::UnitX()));
  EXPECT_LT(orientation_enu_flu(core::R_nb(a, 0, kPi / 2)).angularDistance(roll), kTol);
  // Bow to the east, 10 deg bow up: a pitch of -10 deg about FLU's y (left).
  const Eigen::Quaterniond pitch(Eigen::AngleAxisd(-a, Vector3d::UnitY()));
  EXPECT_LT(orientation_enu_flu(core::R_nb(0, a, kPi / 2)).angularDistance(pitch), kTol);
  // The forward axis of a vessel heading 30 deg (north-north-east) in ENU: (sin 30, cos 30, 0).
  const Matrix3d R = R_nb_from_enu_flu(orientation_enu_flu(core::R_nb(0, 0, deg2rad(30.0))));
  const Vector3d fwd_enu =
      orientation_enu_flu(core::R_nb(0, 0, deg2rad(30.0))).toRotationMatrix() * Vector3d::UnitX();
  EXPECT_LT((fwd_enu - Vector3d(0.5, std::sqrt(3.0) / 2, 0)).norm(), kTol);
  EXPECT_LT((R - core::R_nb(0, 0, deg2rad(30.0))).norm(), kTol);
}

TEST(Rep103, EulerAnglesMatchTheRotationAtRandomAttitudes) {
  RandomStream rng(103);
  for (int i = 0; i < 200; ++i) {
    const Vector3d e = random_euler(rng);
    const Matrix3d R = core::R_nb(e);
    const Eigen::Quaterniond q = orientation_enu_flu(R);
    // The orientation is R_ENU_FLU = A R_nb B, and its ZYX angles are (roll, -pitch, pi/2 - yaw).
    const Matrix3d expect = enu_from_ned() * R * flu_from_frd();
    EXPECT_LT((q.toRotationMatrix() - expect).norm(), kTol);
    const Vector3d rpy = euler_enu_flu_from_ned_frd(e);
    EXPECT_LT((core::R_nb(rpy) - q.toRotationMatrix()).norm(), 1e-11);
    EXPECT_GT(rpy(2), -kPi);
    EXPECT_LE(rpy(2), kPi);
    // Round trip.
    EXPECT_LT((R_nb_from_enu_flu(q) - R).norm(), kTol);
    // The Euler map's Jacobian by central differences (step 1e-6 rad: error ~1e-10).
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      Vector3d d = Vector3d::Zero();
      d(k) = h;
      const Vector3d col =
          (core::euler_from_R(enu_from_ned() * core::R_nb(e + d) * flu_from_frd()) -
           core::euler_from_R(enu_from_ned() * core::R_nb(e - d) * flu_from_frd()))
              .unaryExpr([](double x) { return core::wrap_angle(x); }) /
          (2 * h);
      EXPECT_LT((col - euler_enu_flu_from_ned_frd().col(k)).norm(), 1e-7) << e.transpose();
    }
  }
}

TEST(Rep103, CovarianceHandCase) {
  // Position covariance in NED: var N 4, E 1, D 9; cov(N, E) 0.5, cov(N, D) 0.2, cov(E, D) -0.3.
  Matrix3d P_n;
  P_n << 4, 0.5, 0.2, //
      0.5, 1, -0.3,   //
      0.2, -0.3, 9;
  // In ENU (E, N, U): var E 1, N 4, U 9; cov(E, N) 0.5, cov(N, U) = -cov(N, D) = -0.2,
  // cov(E, U) = -cov(E, D) = 0.3.
  Matrix3d expect;
  expect << 1, 0.5, 0.3, //
      0.5, 4, -0.2,      //
      0.3, -0.2, 9;
  EXPECT_LT((transform_covariance(enu_from_ned(), P_n) - expect).norm(), kTol);
  // Euler angles: var roll 1e-4, pitch 2e-4, yaw 3e-4; cov(roll, pitch) 1e-5, cov(roll, yaw)
  // 2e-5, cov(pitch, yaw) 3e-5. Pitch and yaw change sign: cov(roll, pitch') = -1e-5,
  // cov(roll, yaw') = -2e-5, cov(pitch', yaw') = +3e-5.
  Matrix3d P_att;
  P_att << 1e-4, 1e-5, 2e-5, //
      1e-5, 2e-4, 3e-5,      //
      2e-5, 3e-5, 3e-4;
  // Position-attitude: cov(N, yaw) 0.01, cov(D, roll) 0.02.
  Matrix3d P_pa = Matrix3d::Zero();
  P_pa(0, 2) = 0.01;
  P_pa(2, 0) = 0.02;
  const Matrix6d C = pose_covariance_enu_flu(P_n, P_att, P_pa);
  EXPECT_LT((C.topLeftCorner<3, 3>() - expect).norm(), kTol);
  Matrix3d att;
  att << 1e-4, -1e-5, -2e-5, //
      -1e-5, 2e-4, 3e-5,     //
      -2e-5, 3e-5, 3e-4;
  EXPECT_LT((C.bottomRightCorner<3, 3>() - att).norm(), kTol);
  // cov(N, yaw') = -0.01 at (ENU y, yaw) = (1, 5); cov(U, roll) = -0.02 at (2, 3).
  EXPECT_NEAR(C(1, 5), -0.01, kTol);
  EXPECT_NEAR(C(5, 1), -0.01, kTol);
  EXPECT_NEAR(C(2, 3), -0.02, kTol);
  EXPECT_NEAR(C(3, 2), -0.02, kTol);
  EXPECT_EQ(((C.topRightCorner<3, 3>().array() != 0.0).count()), 2);
  // Twist in FLU: linear cov(x, y) 0.1 and angular cov(p, r) 0.2 change sign, var stays.
  Matrix3d Pv = Matrix3d::Identity();
  Pv(0, 1) = Pv(1, 0) = 0.1;
  Matrix3d Pw = 2 * Matrix3d::Identity();
  Pw(0, 2) = Pw(2, 0) = 0.2;
  const Matrix6d W = twist_covariance_flu(Pv, Pw);
  EXPECT_NEAR(W(0, 1), -0.1, kTol);
  EXPECT_NEAR(W(3, 5), -0.2, kTol);
  EXPECT_NEAR(W(4, 4), 2.0, kTol);
  EXPECT_EQ((W.topRightCorner<3, 3>().norm()), 0.0);
}

TEST(Rep103, CovarianceIsThatOfTheTransformedVariable) {
  // C' = T C T^T is symmetric with the same eigenvalues (T orthogonal), and round trips.
  RandomStream rng(105);
  for (int i = 0; i < 50; ++i) {
    const Matrix3d P_n = random_covariance<3>(rng), P_att = random_covariance<3>(rng);
    const Matrix6d joint6 = random_covariance<6>(rng);
    const Matrix6d C =
        pose_covariance_enu_flu(joint6.topLeftCorner<3, 3>(), joint6.bottomRightCorner<3, 3>(),
                                joint6.topRightCorner<3, 3>());
    EXPECT_LT((C - C.transpose()).norm(), kTol);
    const Eigen::SelfAdjointEigenSolver<Matrix6d> a(joint6), b(C);
    EXPECT_LT((a.eigenvalues() - b.eigenvalues()).norm(), 1e-10);
    // Entry by entry: C'_ij = sum_kl T_ik C_kl T_jl.
    Matrix6d T = Matrix6d::Zero();
    T.topLeftCorner<3, 3>() = enu_from_ned();
    T.bottomRightCorner<3, 3>() = euler_enu_flu_from_ned_frd();
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) {
        double s = 0;
        for (int k = 0; k < 6; ++k)
          for (int l = 0; l < 6; ++l)
            s += T(r, k) * joint6(k, l) * T(c, l);
        EXPECT_NEAR(C(r, c), s, 1e-12);
      }
    // Back again with the same T (each change is its own inverse).
    EXPECT_LT((transform_covariance(T, C) - joint6).norm(), 1e-12);
    EXPECT_LT(
        (transform_covariance(enu_from_ned(), transform_covariance(enu_from_ned(), P_n)) - P_n)
            .norm(),
        1e-12);
    EXPECT_LT((transform_covariance(flu_from_frd(), P_att) - P_att).diagonal().norm(), kTol);
  }
}
