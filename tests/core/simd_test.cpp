// core::transpose and core::mirror_lower (the tile kernels of the EKF's covariance products)
// against Eigen, for sizes with and without a tail beyond the last whole 4 x 4 tile.
#include <gtest/gtest.h>

#include <Eigen/Core>

#include "asvnav/core/random.h"
#include "asvnav/core/simd.h"

namespace {

template <int n> Eigen::Matrix<double, n, n> random_matrix(std::uint64_t seed) {
  asvnav::core::RandomStream rs(seed);
  Eigen::Matrix<double, n, n> A;
  for (int c = 0; c < n; ++c)
    for (int r = 0; r < n; ++r)
      A(r, c) = rs.normal();
  return A;
}

template <int n, class V = asvnav::core::V4d> void check_transpose() {
  const Eigen::Matrix<double, n, n> X = random_matrix<n>(100 + n);
  Eigen::Matrix<double, n, n> Y = Eigen::Matrix<double, n, n>::Constant(-99.0);
  asvnav::core::transpose<n, n, V>(X.data(), Y.data());
  EXPECT_TRUE(Y == X.transpose()) << "n = " << n; // a copy: exactly equal
}

template <int n, class V = asvnav::core::V4d> void check_mirror() {
  const Eigen::Matrix<double, n, n> X = random_matrix<n>(200 + n);
  Eigen::Matrix<double, n, n> Y = X;
  asvnav::core::mirror_lower<n, V>(Y.data());
  Eigen::Matrix<double, n, n> expected = X.template triangularView<Eigen::Lower>();
  expected.template triangularView<Eigen::StrictlyUpper>() =
      X.template triangularView<Eigen::StrictlyLower>().transpose();
  EXPECT_TRUE(Y == expected) << "n = " << n;
}

} // namespace

TEST(Simd, TransposeEqualsEigen) {
  check_transpose<1>();
  check_transpose<3>();
  check_transpose<4>();
  check_transpose<8>();
  check_transpose<35>();
  // The baseline variant's 2 x 2 tiles.
  using asvnav::core::V2d;
  check_transpose<4, V2d>();
  check_transpose<9, V2d>();
  check_transpose<37, V2d>();
}

TEST(Simd, MirrorLowerCopiesTheLowerTriangleUp) {
  check_mirror<1>();
  check_mirror<3>();
  check_mirror<4>();
  check_mirror<9>();
  check_mirror<35>();
  using asvnav::core::V2d;
  check_mirror<4, V2d>();
  check_mirror<9, V2d>();
  check_mirror<37, V2d>();
}
