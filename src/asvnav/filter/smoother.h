#pragma once
// The fixed-interval smoother of the INS (docs/filter.md, "The smoother"): a Rauch-Tung-Striebel
// backward pass over nodes that the forward filter leaves behind, a node every
// InsOptions::smoother_node_interval_s, with any number of measurement updates between nodes.
//
// Node k is the filter's error state dx_k at an epoch, before that epoch's updates, about the
// nominal state x_k of that instant. From node k to node k + 1 the forward pass carries, beside
// its own P, the estimate of dx_k and its covariance given the measurements so far (a
// fixed-point smoother) and the cross covariance C = Cov(dx_k, dx):
//   prediction  dx_{t+1} = Phi dx_t + w:   C <- C Phi^T;
//   update (y, H, S, P the prior):         K_k = C H^T S^-1,  dx_k += K_k y,
//                                          P_k -= K_k H C^T,  C <- C - K_k H P;
//   reset dx <- G dx (the attitude block): C <- C G^T.
// At node k + 1 the measurements after it bear on dx_k only through dx_{k+1} (the error is a
// Markov process), so with D_k = Cov(dx_k | dx_{k+1}) = P_k - G_k C^T and G_k = C P_{k+1}^-1
// (P_{k+1} the filter's prior at node k + 1, whose error has mean zero about its nominal) the
// backward pass is
//   dx_k^s = dx_k + G_k dx_{k+1}^s,   P_k^s = D_k + G_k P_{k+1}^s G_k^T,
// the textbook RTS step (Rauch, Tung and Striebel 1965; Sarkka, "Bayesian Filtering and
// Smoothing", 2013, sec. 8.2) when no update lies between the nodes, where C = P_k Phi^T. The
// last node is the filter's state after its last update, with G = 0: there the smoothed state is
// the filtered one. A node is all the backward pass needs: the forward pass can hand each one on
// (to a file) as soon as no late measurement can change it, and memory stays bounded.
#include <vector>

#include "asvnav/filter/ins_models.h"
#include "asvnav/filter/types.h"

namespace asvnav::filter {

/// One node of the forward pass.
struct SmootherNode {
  TimeNs t_ns = 0;      ///< the epoch
  TimeNs t_next_ns = 0; ///< the next node's epoch (t_ns for the last node)
  Mode mode = Mode::kUninitialised;
  InsState x;         ///< the nominal state at the epoch, before its updates
  ImuMeasurement imu; ///< the epoch's IMU sample (for the rates of the estimate)
  InsErrorVector dx = InsErrorVector::Zero(); ///< E[dx_k | the data up to the next node]
  InsCov D = InsCov::Zero(); ///< Cov(dx_k | dx_{k+1}, the data up to the next node)
  InsCov G = InsCov::Zero(); ///< the smoother gain Cov(dx_k, dx_{k+1}) P_{k+1}^-1
};

/// The smoothed error of a node about its nominal state.
struct SmoothedError {
  InsErrorVector dx = InsErrorVector::Zero();
  InsCov P = InsCov::Zero();
};

/// What the forward pass carries for the node it follows (the fixed-point smoother above).
struct FixedPointTrack {
  TimeNs t_ns = 0;
  Mode mode = Mode::kUninitialised;
  InsState x;
  ImuMeasurement imu;
  InsErrorVector dx = InsErrorVector::Zero(); ///< E[dx_k | the data so far]
  InsCov P = InsCov::Zero();                  ///< Cov(dx_k | the data so far)
  InsCov C = InsCov::Zero();                  ///< Cov(dx_k, dx | the data so far)
  bool active = false;

  /// Starts a node at the filter's prior (x, P) of epoch t.
  void start(TimeNs t, Mode m, const InsState& x_prior, const ImuMeasurement& sample,
             const InsCov& P_prior);
  /// The filter's prediction with transition Phi (the process noise does not enter C).
  void predict(const InsCov& Phi) { C = (C * Phi.transpose()).eval(); }
  /// The filter's update with innovation y, Jacobian H, the prior's P H^T and the Cholesky
  /// factor of S = H P H^T + R.
  template <int M>
  void update(const Eigen::Matrix<double, M, 1>& y, const InsJacobian<M>& H,
              const Eigen::Matrix<double, kInsErrorDim, M>& PHt,
              const Eigen::LLT<Eigen::Matrix<double, M, M>>& S) {
    const Eigen::Matrix<double, kInsErrorDim, M> CHt = C * H.transpose();
    const Eigen::Matrix<double, kInsErrorDim, M> K = S.solve(CHt.transpose()).transpose();
    dx += K * y;
    P -= K * CHt.transpose();
    P = (0.5 * (P + P.transpose())).eval();
    C -= K * PHt.transpose();
  }
  /// The filter's reset dx <- G dx, G the identity but its attitude block Ga.
  void reset(const Matrix3d& Ga) {
    C.middleCols<3>(InsErrorID::kAtt) = (C.middleCols<3>(InsErrorID::kAtt) * Ga.transpose()).eval();
  }
  /// The filter restarted states [first, first + n) with a fresh error, independent of the past.
  void restart(int first, int n) { C.middleCols(first, n).setZero(); }
  /// The node, closed at the next node's epoch t_next with the filter's (prior) covariance
  /// P_next there. States of zero variance (those a disabled part of the filter keeps at zero)
  /// have zero gain.
  SmootherNode close(TimeNs t_next, const InsCov& P_next) const;
};

/// The last node: the filter's state x, covariance P and sample at its last epoch (G = 0).
SmootherNode last_smoother_node(TimeNs t, Mode m, const InsState& x, const ImuMeasurement& imu,
                                const InsCov& P);

/// One backward step: node k's smoothed error from its record and node k + 1's smoothed error.
/// For the last node `next` is not used.
SmoothedError rts_step(const SmootherNode& k, const SmoothedError& next);

/// The smoothed state of a node: its nominal state with the smoothed error moved in
/// (ins_inject), and the covariance through the reset Jacobian.
void smoothed_state(const SmootherNode& k, const SmoothedError& s, InsState& x, InsCov& P);

/// The backward pass over nodes held in memory (tests, Monte Carlo runs): the smoothed errors,
/// in the nodes' order.
std::vector<SmoothedError> rts_smooth(const std::vector<SmootherNode>& nodes);

} // namespace asvnav::filter
