// The smoother's algebra (filter/smoother.h) against the batch solution of a linear Gaussian
// model: the fixed-point track, the node gains and the backward pass must give the exact
// posterior mean and covariance of every node given all the data, with any number of updates
// between nodes. The INS's forward pass is tested in ins_test.cpp.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <vector>

#include "asvnav/core/random.h"
#include "asvnav/filter/smoother.h"

namespace asvnav::filter {
namespace {

constexpr int n = kInsErrorDim;
using Dyn = Eigen::MatrixXd;

InsCov random_spd(core::RandomStream& rs, double scale) {
  InsCov A;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      A(i, j) = rs.normal();
  return scale * (A * A.transpose() / n + 0.1 * InsCov::Identity());
}

struct Meas {
  int step;
  Eigen::Matrix<double, 3, n> H;
  Eigen::Vector3d z;
  Eigen::Matrix3d R;
};

// x_{k+1} = Phi x_k + w (Q), z = H x_step + v (R), x_0 ~ N(m0, P0); steps 0..N; nodes every
// `every` steps, before the updates of their step.
TEST(Smoother, EqualsTheBatchPosteriorOfALinearGaussianModel) {
  core::RandomStream rs(42);
  const int N = 11, every = 3;
  InsCov Phi = InsCov::Identity();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      Phi(i, j) += 0.05 * rs.normal();
  const InsCov Q = random_spd(rs, 0.01), P0 = random_spd(rs, 1.0);
  InsErrorVector m0;
  for (int i = 0; i < n; ++i)
    m0(i) = rs.normal();
  // Measurements: none at some steps, two at others (the node's step included).
  std::vector<Meas> meas;
  for (int k = 0; k <= N; ++k)
    for (int r = 0; r < (k % 4 == 1 ? 0 : k % 4 == 2 ? 2 : 1); ++r) {
      Meas m;
      m.step = k;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < n; ++j)
          m.H(i, j) = rs.normal();
        m.z(i) = rs.normal(0.0, 3.0);
      }
      Eigen::Matrix3d B;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          B(i, j) = rs.normal();
      m.R = 0.5 * B * B.transpose() + 0.2 * Eigen::Matrix3d::Identity();
      meas.push_back(m);
    }

  // The forward pass: a Kalman filter with the track of filter/smoother.h.
  InsErrorVector m = m0;
  InsCov P = P0;
  FixedPointTrack track;
  std::vector<SmootherNode> nodes;
  std::vector<InsErrorVector> nominal; // each node's prior mean: its error's origin
  std::vector<int> node_step;
  for (int k = 0; k <= N; ++k) {
    if (k > 0) {
      m = Phi * m;
      P = Phi * P * Phi.transpose() + Q;
      track.predict(Phi);
    }
    if (k % every == 0) {
      if (track.active)
        nodes.push_back(track.close(k, P));
      track.start(k, Mode::kAided, InsState{}, ImuMeasurement{}, P);
      nominal.push_back(m);
      node_step.push_back(k);
    }
    for (const Meas& z : meas) {
      if (z.step != k)
        continue;
      const Eigen::Matrix<double, n, 3> PHt = P * z.H.transpose();
      const Eigen::LLT<Eigen::Matrix3d> S(z.H * PHt + z.R);
      const Eigen::Vector3d y = z.z - z.H * m;
      const Eigen::Matrix<double, n, 3> K = S.solve(PHt.transpose()).transpose();
      track.update<3>(y, z.H, PHt, S);
      m += K * y;
      P = (P - K * PHt.transpose()).eval();
      P = (0.5 * (P + P.transpose())).eval();
    }
  }
  nodes.push_back(track.close(N, P));
  nodes.push_back(last_smoother_node(N, Mode::kAided, InsState{}, ImuMeasurement{}, P));
  nominal.push_back(m);
  node_step.push_back(N);
  const std::vector<SmoothedError> s = rts_smooth(nodes);
  ASSERT_EQ(s.size(), nominal.size());

  // The batch posterior: the information form of the joint Gaussian of x_0..x_N.
  const int D = (N + 1) * n;
  Dyn L = Dyn::Zero(D, D);
  Eigen::VectorXd eta = Eigen::VectorXd::Zero(D);
  const InsCov P0i = P0.inverse(), Qi = Q.inverse();
  L.block(0, 0, n, n) += P0i;
  eta.segment(0, n) += P0i * m0;
  for (int k = 0; k < N; ++k) {
    // (x_{k+1} - Phi x_k)^T Q^-1 (x_{k+1} - Phi x_k)
    L.block(k * n, k * n, n, n) += Phi.transpose() * Qi * Phi;
    L.block(k * n, (k + 1) * n, n, n) -= Phi.transpose() * Qi;
    L.block((k + 1) * n, k * n, n, n) -= Qi * Phi;
    L.block((k + 1) * n, (k + 1) * n, n, n) += Qi;
  }
  for (const Meas& z : meas) {
    const Eigen::Matrix3d Ri = z.R.inverse();
    L.block(z.step * n, z.step * n, n, n) += z.H.transpose() * Ri * z.H;
    eta.segment(z.step * n, n) += z.H.transpose() * Ri * z.z;
  }
  const Dyn cov = L.inverse();
  const Eigen::VectorXd mean = cov * eta;

  // Rounding only: the products of a few 24 x 24 matrices of condition up to about 1e3.
  for (std::size_t i = 0; i < s.size(); ++i) {
    const int k = node_step[i];
    const InsErrorVector ms = nominal[i] + s[i].dx;
    const InsCov Ps = s[i].P;
    const double scale = cov.block(k * n, k * n, n, n).norm();
    EXPECT_LT((ms - mean.segment(k * n, n)).norm(), 1e-8 * (1.0 + mean.norm())) << "node " << i;
    EXPECT_LT((Ps - cov.block(k * n, k * n, n, n)).norm(), 1e-8 * scale) << "node " << i;
  }
}

// A state the filter keeps at zero variance (a disabled part of the INS) gets zero gain, and
// the others are what they would be without it.
TEST(Smoother, StatesOfZeroVarianceGetZeroGain) {
  core::RandomStream rs(7);
  InsCov P = random_spd(rs, 1.0);
  P.row(5).setZero();
  P.col(5).setZero();
  FixedPointTrack t;
  t.start(0, Mode::kAided, InsState{}, ImuMeasurement{}, P);
  const SmootherNode node = t.close(1, P); // no step: C = P, so G = I but for state 5
  InsCov expected = InsCov::Identity();
  expected(5, 5) = 0.0;
  EXPECT_LT((node.G - expected).norm(), 1e-9);
  EXPECT_LT(node.D.norm(), 1e-9 * P.norm());
}

} // namespace
} // namespace asvnav::filter
