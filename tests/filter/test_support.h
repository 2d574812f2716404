#pragma once
// Shared helpers for the filter tests: random states, central-difference Jacobians and a fix
// that starts an estimator.
#include <functional>

#include "asvnav/core/random.h"
#include "asvnav/core/rotation.h"
#include "asvnav/core/units.h"
#include "asvnav/filter/state.h"
#include "asvnav/filter/types.h"

namespace asvnav::filter::test {

/// An RTK-fixed fix at the origin with a dual-antenna heading of 0.3 rad: with an inclinometer
/// sample before it, the automatic initialisation of the EKF and the INS starts from it.
inline GnssMeasurement fix_with_heading(TimeNs t_ns) {
  GnssMeasurement g;
  g.t_ns = t_ns;
  g.quality = FixQuality::kRtkFixed;
  g.has_position = g.has_heading = true;
  g.heading_rad = 0.3;
  return g;
}

/// A random state with roll and pitch up to 30 deg; every third state has its heading within
/// 1e-3 rad of +-180 deg so that wrapping is exercised.
inline StateVector random_state(core::RandomStream& rs, int i) {
  using S = StateID;
  StateVector x;
  for (int k = 0; k < kStateDim; ++k)
    x(k) = rs.uniform(-1.0, 1.0);
  x.segment<3>(S::kPos) *= 50.0;
  x(S::kRoll) = rs.uniform(-deg2rad(30.0), deg2rad(30.0));
  x(S::kPitch) = rs.uniform(-deg2rad(30.0), deg2rad(30.0));
  if (i % 3 == 0) {
    x(S::kYaw) = kPi - rs.uniform(0.0, 1e-3);
  } else if (i % 3 == 1) {
    x(S::kYaw) = -kPi + rs.uniform(0.0, 1e-3);
  } else {
    x(S::kYaw) = rs.uniform(-kPi, kPi);
  }
  x.segment<3>(S::kVel) *= 2.0;
  x.segment<3>(S::kRate) *= 0.5;
  x.segment<3>(S::kGyroBias) *= 1e-3;
  x.segment<3>(S::kAccelBias) *= 0.05;
  x.segment<2>(S::kInclRoll) *= 0.01;
  x.segment<2>(S::kInclRollPrev) *= 0.01;
  return x;
}

/// Central-difference Jacobian of f: R^n -> R^M. Output components listed in `angle_rows`
/// are differenced with wrap_angle (heading near +-180 deg).
template <int M>
Eigen::Matrix<double, M, kStateDim>
numeric_jacobian(const std::function<Eigen::Matrix<double, M, 1>(const StateVector&)>& f,
                 const StateVector& x, std::initializer_list<int> angle_rows = {},
                 double h = 1e-6) {
  Eigen::Matrix<double, M, kStateDim> J;
  for (int k = 0; k < kStateDim; ++k) {
    StateVector xp = x, xm = x;
    xp(k) += h;
    xm(k) -= h;
    Eigen::Matrix<double, M, 1> d = f(xp) - f(xm);
    for (int r : angle_rows)
      d(r) = core::wrap_angle(d(r));
    J.col(k) = d / (2.0 * h);
  }
  return J;
}

} // namespace asvnav::filter::test
