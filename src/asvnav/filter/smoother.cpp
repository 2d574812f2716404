#include "asvnav/filter/smoother.h"

#include <Eigen/Cholesky>

#include <cmath>

namespace asvnav::filter {

void FixedPointTrack::start(TimeNs t, Mode m, const InsState& x_prior, const ImuMeasurement& sample,
                            const InsCov& P_prior) {
  t_ns = t;
  mode = m;
  x = x_prior;
  imu = sample;
  dx.setZero();
  P = P_prior;
  C = P_prior;
  active = true;
}

SmootherNode FixedPointTrack::close(TimeNs t_next, const InsCov& P_next) const {
  SmootherNode n;
  n.t_ns = t_ns;
  n.t_next_ns = t_next;
  n.mode = mode;
  n.x = x;
  n.imu = imu;
  n.dx = dx;
  // G = C P^-1 through P's correlation matrix Pn = S P S, S = diag(1 / sigma): the variances
  // span about twelve orders of magnitude (metres squared to gyro biases squared), the
  // correlations do not. G = C S Pn^-1 S. A state of zero variance has S = 0, so zero gain; its
  // row and column of Pn are zero and get a one on the diagonal to keep Pn invertible.
  InsErrorVector s = InsErrorVector::Zero();
  for (int i = 0; i < kInsErrorDim; ++i)
    if (P_next(i, i) > 0.0)
      s(i) = 1.0 / std::sqrt(P_next(i, i));
  InsCov Pn = s.asDiagonal() * P_next * s.asDiagonal();
  for (int i = 0; i < kInsErrorDim; ++i)
    if (s(i) == 0.0)
      Pn(i, i) = 1.0;
  const Eigen::LDLT<InsCov> ldlt(Pn);
  const InsCov CS = C * s.asDiagonal();
  n.G = ldlt.solve(CS.transpose()).transpose() * s.asDiagonal();
  n.D = P - n.G * C.transpose();
  n.D = (0.5 * (n.D + n.D.transpose())).eval();
  return n;
}

SmootherNode last_smoother_node(TimeNs t, Mode m, const InsState& x, const ImuMeasurement& imu,
                                const InsCov& P) {
  SmootherNode n;
  n.t_ns = n.t_next_ns = t;
  n.mode = m;
  n.x = x;
  n.imu = imu;
  n.D = P;
  return n;
}

SmoothedError rts_step(const SmootherNode& k, const SmoothedError& next) {
  SmoothedError s;
  s.dx = k.dx + k.G * next.dx;
  s.P = k.D + k.G * next.P * k.G.transpose();
  s.P = (0.5 * (s.P + s.P.transpose())).eval();
  return s;
}

void smoothed_state(const SmootherNode& k, const SmoothedError& s, InsState& x, InsCov& P) {
  x = k.x;
  const InsCov G = ins_inject(x, s.dx);
  P = G * s.P * G.transpose();
}

std::vector<SmoothedError> rts_smooth(const std::vector<SmootherNode>& nodes) {
  std::vector<SmoothedError> out(nodes.size());
  SmoothedError next;
  for (std::size_t i = nodes.size(); i-- > 0;) {
    out[i] = rts_step(nodes[i], next);
    next = out[i];
  }
  return out;
}

} // namespace asvnav::filter
