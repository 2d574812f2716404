#include "asvnav/filter/process_model.h"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>

#include "asvnav/core/rotation.h"
#include "asvnav/core/simd.h"

namespace asvnav::filter {

using S = StateID;

ProcessModel::ProcessModel(const vessel::VesselParams& params, const EkfOptions& o)
    : model_(params, vessel::DiscreteModel::Options{o.Ts_s, true, true, o.midpoint_kinematics,
                                                    o.coriolis}) {
  const double Ts = o.Ts_s;
  q_.setZero();
  q_.segment<2>(S::kPos).setConstant(o.pos_noise_m_per_sqrt_s * o.pos_noise_m_per_sqrt_s * Ts);
  q_(S::kPos + 2) = o.pos_noise_down_m_per_sqrt_s * o.pos_noise_down_m_per_sqrt_s * Ts;
  q_.segment<3>(S::kAtt).setConstant(o.att_noise_rad_per_sqrt_s * o.att_noise_rad_per_sqrt_s * Ts);
  q_.segment<3>(S::kVel).setConstant(o.vel_noise_m_s_per_sqrt_s * o.vel_noise_m_s_per_sqrt_s * Ts);
  q_.segment<3>(S::kRate).setConstant(o.rate_noise_rad_s_per_sqrt_s *
                                      o.rate_noise_rad_s_per_sqrt_s * Ts);
  q_.segment<3>(S::kAcc).setConstant(o.accel_disturbance_m_s2 * o.accel_disturbance_m_s2);
  q_.segment<3>(S::kAngAcc)
      .setConstant(o.ang_accel_disturbance_rad_s2 * o.ang_accel_disturbance_rad_s2);
  q_.segment<3>(S::kGyroBias)
      .setConstant(o.gyro_bias_rw_rad_s_per_sqrt_s * o.gyro_bias_rw_rad_s_per_sqrt_s * Ts);
  q_.segment<3>(S::kAccelBias)
      .setConstant(o.accel_bias_rw_m_s2_per_sqrt_s * o.accel_bias_rw_m_s2_per_sqrt_s * Ts);
  if (o.inclinometer_colored) {
    // Exact discretisation of eq. 5.17: x_k = e^{-beta Ts} x_{k-1} + w, with
    // var(w) = sigma^2 (1 - e^{-2 beta Ts}) keeping the stationary variance sigma^2.
    decay_ = std::exp(-o.inclinometer_colored_rate_per_s * Ts);
    const double s2 = o.inclinometer_colored_sigma_rad * o.inclinometer_colored_sigma_rad;
    q_.segment<2>(S::kInclRoll).setConstant(s2 * (1.0 - decay_ * decay_));
  } else {
    decay_ = 0.0; // frozen at zero, zero covariance
  }
  // Model error: exact discretisation of a first-order Gauss-Markov process per axis.
  auto gm = [&](int first, int n, double sigma, double tau) {
    const double a = tau > 0 ? std::exp(-Ts / tau) : 0.0;
    for (int i = 0; i < n; ++i) {
      aux_(first + i - kModelStates) = a;
      q_(first + i) = sigma * sigma * (1.0 - a * a);
    }
  };
  aux_.setOnes();
  aux_.segment<kColoredStates>(S::kInclRoll - kModelStates).setConstant(decay_);
  aux_.segment<kColoredLagStates>(S::kInclRollPrev - kModelStates).setZero(); // a shift, below
  gm(S::kLinModelError, 2, o.model_error_accel_sigma_m_s2, o.model_error_accel_time_s);
  gm(S::kLinModelError + 2, 1, o.model_error_heave_sigma_m_s2, o.model_error_accel_time_s);
  gm(S::kAngModelError, 2, o.model_error_roll_pitch_sigma_rad_s2, o.model_error_roll_pitch_time_s);
  gm(S::kAngModelError + 2, 1, o.model_error_yaw_sigma_rad_s2, o.model_error_yaw_time_s);
  q_(S::kHeaveRef) = o.heave_reference_rw_m_per_sqrt_s * o.heave_reference_rw_m_per_sqrt_s * Ts;
  if (o.water_current)
    q_.segment<kCurrentStates>(S::kCurrent)
        .setConstant(o.current_rw_m_s_per_sqrt_s * o.current_rw_m_s_per_sqrt_s * Ts);
  q_base_ = q_;
  structured_ = check_structure();
}

namespace {

// The full transition F (dense fallback and reference).
StateCov full_F(const vessel::ModelJacobian& Fm, const Eigen::Matrix<double, kAuxStates, 1>& aux,
                const CurrentJacobian& Fc) {
  StateCov F = StateCov::Zero();
  F.topLeftCorner<kModelStates, kModelStates>() = Fm;
  F.block<6, 6>(S::kAcc, S::kModelError).setIdentity();
  F(S::kAcc + 2, S::kHeaveRef) = -Fm(S::kAcc + 2, 2);
  F.bottomRightCorner<kAuxStates, kAuxStates>().diagonal() = aux;
  F.block<kColoredLagStates, kColoredStates>(S::kInclRollPrev, S::kInclRoll).setIdentity();
  F.block<6, kCurrentStates>(S::kAcc, S::kCurrent) = Fc;
  return F;
}

} // namespace

void ProcessModel::propagate(const StateVector& x, const vessel::ThrusterInput& u,
                             StateVector& x_next, vessel::ModelJacobian* Fm,
                             CurrentJacobian* Fc) const {
  const double zr = x(S::kHeaveRef);
  vessel::ModelVector xm = x.head<kModelStates>();
  xm(2) -= zr; // the heave restoring acts on the displacement from the equilibrium
  vessel::ModelVector xm_next;
  vessel::ModelJacobian Fm_local;
  vessel::DiscreteModel::CurrentJacobian G;
  model_.step_with_jacobian(xm, u, x.segment<kCurrentStates>(S::kCurrent), xm_next,
                            Fm ? *Fm : Fm_local, Fm ? &G : nullptr);
  if (Fm && Fc)
    *Fc = G.middleRows<6>(S::kAcc);
  xm_next(2) += zr;
  x_next.head<kModelStates>() = xm_next;
  x_next.segment<6>(S::kAcc) += x.segment<6>(S::kModelError);
  x_next.tail<kAuxStates>() = aux_.cwiseProduct(x.tail<kAuxStates>());
  x_next.segment<kColoredLagStates>(S::kInclRollPrev) = x.segment<kColoredStates>(S::kInclRoll);
}

void ProcessModel::step(const StateVector& x, const vessel::ThrusterInput& u, StateVector& x_next,
                        StateCov* F) const {
  if (F) {
    vessel::ModelJacobian Fm;
    CurrentJacobian Fc;
    propagate(x, u, x_next, &Fm, &Fc);
    *F = full_F(Fm, aux_, Fc);
  } else {
    propagate(x, u, x_next, nullptr, nullptr);
  }
}

namespace {

// Sparsity of the vessel Jacobian F_m (thesis eq. 5.6 with the midpoint kinematics' Fpd, Fad,
// which are zero for the Euler step, and the diagonal damping/restoring of eq. 5.8, 5.11):
//   [ I  Fpa Fpv 0   Fpd 0  ]   rows eta_p (position)
//   [ 0  Faa 0   Faw 0   Fad]   rows eta_a (attitude)
//   [ 0  0   I   0   TsI 0  ]   rows nu_v
//   [ 0  0   0   I   0  TsI ]   rows nu_w
//   [ 0 Fda  Fdv Fdw 0  0 ]   rows nu_dot, and (14,2) (15,3) (16,4): the restoring
// Fdv and Fdw are diagonal without the Coriolis terms; Fda (the current's nu_c = R^T v_c through
// the attitude) is zero without a current.
// Each row lists the columns that may be nonzero (entries that are zero at every state are left
// out, as noted at their rows); check_structure() verifies that F_m is zero everywhere else.
constexpr int kMaxRowTerms = 13; // row 14: 9 of F_m, model error, equilibrium, current
struct PatternRow {
  int n;
  std::array<int, kMaxRowTerms> col;
};
constexpr std::array<PatternRow, kModelStates> kPattern = {{
    {10, {0, 3, 4, 5, 6, 7, 8, 12, 13, 14}},
    {10, {1, 3, 4, 5, 6, 7, 8, 12, 13, 14}},
    {9, {2, 3, 4, 6, 7, 8, 12, 13, 14}}, // down: R_nb's third row has no psi
    {8, {3, 4, 9, 10, 11, 15, 16, 17}},  // the Euler rates have no psi,
    {7, {3, 4, 9, 10, 11, 16, 17}},      // and theta_dot, psi_dot no p
    {8, {3, 4, 5, 9, 10, 11, 16, 17}},   // (nor its midpoint term p_dot)
    {2, {6, 12}},
    {2, {7, 13}},
    {2, {8, 14}},
    {2, {9, 15}},
    {2, {10, 16}},
    {2, {11, 17}},
    // nu_dot: C(nu) nu (rigid body and added mass, on the water-relative velocity) and the
    // current's -omega x R^T v_c have no p in u_dot, q in v_dot, r in w_dot, u in p_dot, v in
    // q_dot, w in r_dot.
    {8, {3, 4, 5, 6, 7, 8, 10, 11}},
    {8, {3, 4, 5, 6, 7, 8, 9, 11}},
    {9, {2, 3, 4, 5, 6, 7, 8, 9, 10}},
    {8, {3, 4, 5, 7, 8, 9, 10, 11}},
    {8, {3, 4, 5, 6, 8, 9, 10, 11}},
    {8, {3, 4, 5, 6, 7, 9, 10, 11}},
}};

// The rows of the full transition F (37x37) as (column, value) lists: the vessel rows through
// F_m's pattern, the model-error, heave-equilibrium and current columns of the nu_dot rows, the
// diagonal transition of the auxiliary states, and the shift of the colored states into their
// lag states (whose own transition is zero). The columns are fixed (kRowColumns); each step
// writes only the values, at fixed places, and a value that happens to be zero is multiplied like
// any other (with kPattern's entries that are zero at every state left out, 2 of 151 at a typical
// state). Building the lists anew each step with the zeros left out took 150 ns a step on this
// machine, against 23 ns.
// A lag state's row of F copies its colored state (its own transition is zero).
constexpr bool is_lag_row(int i) {
  return i >= S::kInclRollPrev && i < S::kInclRollPrev + kColoredLagStates;
}

struct RowColumns {
  std::array<int, kStateDim> n{};
  std::array<std::array<int, kMaxRowTerms>, kStateDim> col{};
};
constexpr RowColumns row_columns() {
  RowColumns F;
  auto add = [&F](int i, int c) {
    const auto r = static_cast<std::size_t>(i);
    F.col[r][static_cast<std::size_t>(F.n[r]++)] = c;
  };
  for (int i = 0; i < kModelStates; ++i)
    for (int t = 0; t < kPattern[static_cast<std::size_t>(i)].n; ++t)
      add(i, kPattern[static_cast<std::size_t>(i)].col[static_cast<std::size_t>(t)]);
  for (int i = 0; i < 6; ++i)
    add(S::kAcc + i, S::kModelError + i);
  add(S::kAcc + 2, S::kHeaveRef);
  for (int i = 0; i < 6; ++i)
    for (int c = 0; c < kCurrentStates; ++c)
      add(S::kAcc + i, S::kCurrent + c);
  for (int i = kModelStates; i < kStateDim; ++i)
    add(i, is_lag_row(i) ? S::kInclRoll + (i - S::kInclRollPrev) : i);
  return F;
}
constexpr RowColumns kRowColumns = row_columns();

struct SparseRows {
  std::array<std::array<double, kMaxRowTerms>, kStateDim> val;
};

SparseRows sparse_rows(const vessel::ModelJacobian& Fm,
                       const Eigen::Matrix<double, kAuxStates, 1>& aux, const CurrentJacobian& Fc) {
  SparseRows F;
#pragma GCC unroll 18
  for (int i = 0; i < kModelStates; ++i) {
    const PatternRow& p = kPattern[static_cast<std::size_t>(i)];
    auto& v = F.val[static_cast<std::size_t>(i)];
#pragma GCC unroll 10
    for (int t = 0; t < p.n; ++t)
      v[static_cast<std::size_t>(t)] = Fm(i, p.col[static_cast<std::size_t>(t)]);
    if (i >= S::kAcc) { // in row_columns()' order: model error, heave equilibrium, current
      auto k = static_cast<std::size_t>(p.n);
      v[k++] = 1.0;
      if (i == S::kAcc + 2)
        v[k++] = -Fm(S::kAcc + 2, 2);
      for (int c = 0; c < kCurrentStates; ++c)
        v[k++] = Fc(i - S::kAcc, c);
    }
  }
  for (int i = kModelStates; i < kStateDim; ++i)
    F.val[static_cast<std::size_t>(i)][0] = is_lag_row(i) ? 1.0 : aux(i - kModelStates);
  return F;
}

// Y = X F^T by contiguous column operations on X: column i of Y is sum_c F(i,c) X.col(c)
// (leading dimensions ldx and ldy), for its first `rows` rows and the columns i0 <= i < i1. A
// row has at most kMaxRowTerms terms (SparseRows' size), so combine_columns always finds its
// count.
template <int ldx, int ldy, int rows>
ASVNAV_ALWAYS_INLINE void times_Ft(const SparseRows& F, const double* X, double* __restrict Y,
                                   int i0, int i1) {
  for (int i = i0; i < i1; ++i)
    (void)core::combine_columns<rows, kMaxRowTerms, ldx>(
        kRowColumns.n[i], Y + static_cast<std::ptrdiff_t>(i) * ldy, kRowColumns.col[i].data(),
        F.val[i].data(), X);
}

// P_out = F P F^T for symmetric P (P_out may be P): B = P F^T and A = B^T = F P by column
// operations and a tile transpose, then the lower triangle of A F^T, mirrored (exact symmetry).
// Both products work on arrays with columns of 40 (a multiple of 8, aligned to 64 bytes), P
// copied into A first with its padding rows zero, so that no load straddles two cache lines and
// every column operation runs over whole blocks of 8 rows (no loop tails; the padding rows stay
// zero). The second product's column i starts at row i / 8 * 8, and its last block runs 3 rows
// into P_out's next column (columns of 37): those rows are either computed again by that column
// or above its diagonal, and the mirror overwrites them (docs/filter.md, Performance).
// Tile: the vector type of the transposes' tiles (core::transpose_tile).
template <class Tile>
ASVNAV_ALWAYS_INLINE void F_P_Ft_body(const SparseRows& F, const double* P, double* P_out) {
  constexpr int n = kStateDim;
  constexpr int ld = (n + 7) / 8 * 8;
  alignas(64) double B[ld * n], A[ld * n];
  for (int j = 0; j < n; ++j) {
    // In chunks of 8: GCC made the one copy of 37 doubles a `rep movsq` in the AVX2 variant,
    // 30 % of its time there.
    for (int r = 0; r + 8 <= n; r += 8)
      std::memcpy(A + j * ld + r, P + j * n + r, 8 * sizeof(double));
    for (int r = n / 8 * 8; r < n; ++r)
      A[j * ld + r] = P[j * n + r];
    for (int r = n; r < ld; ++r)
      A[j * ld + r] = 0.0;
  }
  times_Ft<ld, ld, ld>(F, A, B, 0, n);
  core::transpose<n, ld, Tile>(B, A);
  static_assert(ld == 40 && n > 32);
  for (int i = 0; i + 1 < n; ++i) {
    const int r0 = i / 8 * 8;
    double* y = P_out + static_cast<std::ptrdiff_t>(i) * n + r0;
    const int nt = kRowColumns.n[i];
    const int* col = kRowColumns.col[i].data();
    const double* val = F.val[i].data();
    switch (r0) {
    case 0:
      (void)core::combine_columns<40, kMaxRowTerms, ld>(nt, y, col, val, A);
      break;
    case 8:
      (void)core::combine_columns<32, kMaxRowTerms, ld>(nt, y, col, val, A + 8);
      break;
    case 16:
      (void)core::combine_columns<24, kMaxRowTerms, ld>(nt, y, col, val, A + 16);
      break;
    case 24:
      (void)core::combine_columns<16, kMaxRowTerms, ld>(nt, y, col, val, A + 24);
      break;
    default:
      (void)core::combine_columns<8, kMaxRowTerms, ld>(nt, y, col, val, A + 32);
      break;
    }
  }
  (void)core::combine_columns<n - 32, kMaxRowTerms, ld>(
      kRowColumns.n[n - 1], P_out + static_cast<std::ptrdiff_t>(n - 1) * n + 32,
      kRowColumns.col[n - 1].data(), F.val[n - 1].data(), A + 32);
  core::mirror_lower<n, Tile>(P_out);
}

#if defined(ASVNAV_SIMD_VARIANTS)
ASVNAV_TARGET_V4 void F_P_Ft_v4(const SparseRows& F, const double* P, double* P_out) {
  F_P_Ft_body<core::V4d>(F, P, P_out);
}
ASVNAV_TARGET_V3 void F_P_Ft_v3(const SparseRows& F, const double* P, double* P_out) {
  F_P_Ft_body<core::V4d>(F, P, P_out);
}
#endif

void F_P_Ft(const SparseRows& F, const double* P, double* P_out) {
#if defined(ASVNAV_SIMD_VARIANTS)
  switch (core::simd_level()) {
  case core::SimdLevel::kV4:
    return F_P_Ft_v4(F, P, P_out);
  case core::SimdLevel::kV3:
    return F_P_Ft_v3(F, P, P_out);
  case core::SimdLevel::kBaseline:
    break;
  }
#endif
#if defined(__GNUC__)
  F_P_Ft_body<core::V2d>(F, P, P_out); // 2 x 2 tiles: the baseline's SSE2 registers
#else
  F_P_Ft_body<void>(F, P, P_out);
#endif
}

} // namespace

bool ProcessModel::check_structure() const {
  // Evaluate the vessel Jacobian at a generic state and verify that it is zero outside the
  // pattern predict() exploits; otherwise predict() falls back to dense products.
  vessel::ModelVector x;
  for (int i = 0; i < kModelStates; ++i)
    x(i) = 0.1 + 0.03 * i;
  vessel::ModelVector xn;
  vessel::ModelJacobian F;
  vessel::DiscreteModel::CurrentJacobian G;
  // With a current: its terms reach the nu_dot rows through the attitude.
  model_.step_with_jacobian(x, vessel::ThrusterInput{30.0, 0.3}, Vector2d(0.3, -0.2), xn, F, &G);
  vessel::ModelJacobian E = F;
  for (int i = 0; i < kModelStates; ++i)
    for (int t = 0; t < kPattern[i].n; ++t)
      E(i, kPattern[i].col[t]) = 0.0;
  return E.isZero(0.0) && F.allFinite();
}

void ProcessModel::predict(StateVector& x, const StateCov& P, const vessel::ThrusterInput& u,
                           StateCov& P_out) const {
  StateVector x_next;
  vessel::ModelJacobian Fm;
  CurrentJacobian Fc;
  propagate(x, u, x_next, &Fm, &Fc);
  x = x_next;
  x(S::kYaw) = core::wrap_angle(x(S::kYaw));

  if (!structured_) {
    const StateCov F = full_F(Fm, aux_, Fc);
    const StateCov A = F * P;
    P_out.noalias() = A * F.transpose();
    P_out.diagonal() += q_;
    return;
  }
  // F P F^T with F's sparse rows, by column operations on the symmetric P (F_P_Ft).
  const SparseRows F = sparse_rows(Fm, aux_, Fc);
  F_P_Ft(F, P.data(), P_out.data());
  P_out.diagonal() += q_;
}

void ProcessModel::set_wave_scale(double s) {
  wave_scale_ = s;
  q_.segment<3>(S::kPos) = s * q_base_.segment<3>(S::kPos);
  q_.segment<3>(S::kVel) = s * q_base_.segment<3>(S::kVel);
  q_.segment<2>(S::kAngModelError) = s * q_base_.segment<2>(S::kAngModelError);
  q_(S::kLinModelError + 2) = s * q_base_(S::kLinModelError + 2);
}

} // namespace asvnav::filter
