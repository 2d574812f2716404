#include "asvnav/filter/ekf.h"

#include <boost/math/distributions/chi_squared.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <type_traits>

#include "asvnav/core/rotation.h"
#include "asvnav/core/simd.h"
#include "asvnav/filter/measurement_models.h"

namespace asvnav::filter {

using S = StateID;

namespace {

double chi2_quantile(double dof, double p) {
  boost::math::chi_squared_distribution<double> d(dof);
  return boost::math::quantile(d, p);
}

bool finite3(const Vector3d& v) {
  return v.allFinite();
}

} // namespace

Ekf::Ekf(const vessel::VesselParams& params, const Options& opt)
    : opt_((validate(opt), opt)), model_(params, opt) {
  incl_model_.specific_force = opt_.inclinometer_specific_force;
  incl_model_.colored = opt_.inclinometer_colored;
  incl_model_.colored_gain_now = opt_.inclinometer_colored_gain_now;
  incl_model_.colored_gain_previous = opt_.inclinometer_colored_gain_previous;
  incl_model_.r_b_m = opt_.imu_lever_arm_b_m;
  incl_model_.g_m_s2 = opt_.gravity_m_s2;
  incl_model_.delay_s = opt_.inclinometer_delay_s;
  x_.setZero();
  P_ = initial_covariance();
  gate_imu_ = chi2_quantile(6, opt_.gate_probability_imu);
  gate_incl_ = chi2_quantile(2, opt_.gate_probability_inclinometer);
  gate_pos_ = chi2_quantile(3, opt_.gate_probability_gnss);
  gate_head_ = chi2_quantile(1, opt_.gate_probability_gnss);
  gate_vel_ = chi2_quantile(2, opt_.gate_probability_gnss);
  accept_ = static_cast<std::size_t>(std::max(2.0, std::ceil(opt_.buffer_s / opt_.Ts_s) + 1));
  const std::size_t cap = accept_ + kCheckpointEvery - 1;
  ring_.resize(cap);
  P_slots_.resize(cap / kCheckpointEvery + 2);
  pending_incl_.reserve(8);
  pending_gnss_.reserve(8);
}

StateCov Ekf::initial_covariance() const {
  StateVector s = StateVector::Zero();
  s.segment<3>(S::kPos).setConstant(opt_.init_sigma_pos_m);
  s(S::kRoll) = s(S::kPitch) = opt_.init_sigma_roll_pitch_rad;
  s(S::kYaw) = opt_.init_sigma_yaw_rad;
  s.segment<3>(S::kVel).setConstant(opt_.init_sigma_vel_m_s);
  s.segment<3>(S::kRate).setConstant(opt_.init_sigma_rate_rad_s);
  s.segment<3>(S::kAcc).setConstant(opt_.init_sigma_accel_m_s2);
  s.segment<3>(S::kAngAcc).setConstant(opt_.init_sigma_ang_accel_rad_s2);
  s.segment<3>(S::kGyroBias).setConstant(opt_.init_sigma_gyro_bias_rad_s);
  s.segment<3>(S::kAccelBias).setConstant(opt_.init_sigma_accel_bias_m_s2);
  const double s_c = opt_.inclinometer_colored ? opt_.inclinometer_colored_sigma_rad : 0.0;
  s.segment<kColoredStates>(S::kInclRoll).setConstant(s_c);
  s.segment<kColoredLagStates>(S::kInclRollPrev).setConstant(s_c);
  s.segment<2>(S::kLinModelError).setConstant(opt_.model_error_accel_sigma_m_s2);
  s(S::kLinModelError + 2) = opt_.model_error_heave_sigma_m_s2;
  s.segment<2>(S::kAngModelError).setConstant(opt_.model_error_roll_pitch_sigma_rad_s2);
  s(S::kAngModelError + 2) = opt_.model_error_yaw_sigma_rad_s2;
  s.segment<kCurrentStates>(S::kCurrent)
      .setConstant(opt_.water_current ? opt_.init_sigma_current_m_s : 0.0);
  StateCov P = s.array().square().matrix().asDiagonal();
  // The equilibrium is the CG's down position at the start, less the heave displacement there:
  // its error is the position's plus that displacement's.
  const double s_z2 = P(S::kPos + 2, S::kPos + 2);
  P(S::kHeaveRef, S::kHeaveRef) =
      s_z2 + opt_.init_sigma_heave_reference_m * opt_.init_sigma_heave_reference_m;
  P(S::kHeaveRef, S::kPos + 2) = P(S::kPos + 2, S::kHeaveRef) = s_z2;
  // The stationary colored process at two successive steps: correlation exp(-beta Ts).
  const double c1 = s_c * s_c * std::exp(-opt_.inclinometer_colored_rate_per_s * opt_.Ts_s);
  for (int i = 0; i < kColoredStates; ++i)
    P(S::kInclRoll + i, S::kInclRollPrev + i) = P(S::kInclRollPrev + i, S::kInclRoll + i) = c1;
  return P;
}

void Ekf::predict_step(const vessel::ThrusterInput& u) {
  model_.predict(x_, P_, u);
}

void Ekf::adapt_wave_noise(double dt_s) {
  const double s2 =
      opt_.model_error_roll_pitch_sigma_rad_s2 * opt_.model_error_roll_pitch_sigma_rad_s2;
  if (!opt_.adaptive_wave_noise || !(s2 > 0.0))
    return;
  const int a = S::kAngModelError;
  const double m = 0.5 * (x_(a) * x_(a) + x_(a + 1) * x_(a + 1) + P_(a, a) + P_(a + 1, a + 1));
  wave_moment_ += std::min(1.0, dt_s / opt_.wave_noise_window_s) * (m - wave_moment_);
  // min/max rather than std::clamp: no undefined behaviour for options that skipped the
  // loader's checks (min_scale > 1 then gives 1).
  const double r = wave_moment_ / (opt_.wave_noise_full_fraction * s2);
  model_.set_wave_scale(std::min(1.0, std::max(opt_.wave_noise_min_scale, r)));
}

void Ekf::initialise(TimeNs t_ns, const StateVector& x0, const StateCov& P0) {
  // The sea state starts as rough water: the configured noise, until the data say otherwise.
  wave_moment_ =
      opt_.model_error_roll_pitch_sigma_rad_s2 * opt_.model_error_roll_pitch_sigma_rad_s2;
  model_.set_wave_scale(1.0);
  x_ = x0;
  x_(S::kYaw) = core::wrap_angle(x_(S::kYaw));
  if (!opt_.inclinometer_colored) {
    x_.segment<kColoredStates>(S::kInclRoll).setZero();
    x_.segment<kColoredLagStates>(S::kInclRollPrev).setZero();
  }
  P_ = P0;
  t_ = t_ns;
  initialised_ = true;
  mode_ = Mode::kAided;
  last_fix_t_ = t_ns;
  size_ = 0;
  head_ = 0;
  seq_ = 0;
  pending_incl_.clear();
  pending_gnss_.clear();
  Epoch& e = push_epoch(); // seq 0: a checkpoint
  e.t = t_;
  e.x_prior = x_;
  prior_of(e) = P_;
  e.u = u_;
  e.nsteps = 0;
  e.has_imu = false;
  e.has_incl = false;
  e.n_gnss = 0;
}

Ekf::Epoch& Ekf::push_epoch() {
  const std::size_t cap = ring_.size();
  std::size_t idx;
  if (size_ < cap) {
    idx = (head_ + size_) % cap;
    ++size_;
  } else {
    head_ = (head_ + 1) % cap;
    idx = (head_ + size_ - 1) % cap;
  }
  ring_[idx].seq = seq_++;
  ring_[idx].fix_slot = -1;
  return ring_[idx];
}

int Ekf::find_epoch(TimeNs t) const {
  const TimeNs half = s_to_ns(opt_.Ts_s) / 2;
  const std::size_t oldest = size_ > accept_ ? size_ - accept_ : 0;
  for (std::size_t k = size_; k-- > oldest;) {
    const Epoch& e = ring_[(head_ + k) % ring_.size()];
    if (t >= e.t - half)
      return static_cast<int>(k);
  }
  return -1;
}

namespace {

// The leading dimension of the update's n x M arrays U, K and W: columns of 40 doubles (a
// multiple of 8) start on cache lines, so that no load of them is split across two.
constexpr int kLd = (kStateDim + 7) / 8 * 8;

// The nonzero entries of H row by row (most measurement rows observe only a few states).
template <int M> struct SparseH {
  std::array<int, M> n{};
  std::array<std::array<int, kStateDim>, M> col;
  std::array<std::array<double, kStateDim>, M> val;
};

template <int M> void sparse_rows(const MeasJacobian<M>& H, SparseH<M>& h) {
  for (int c = 0; c < kStateDim; ++c)
    for (int r = 0; r < M; ++r)
      if (H(r, c) != 0.0) {
        const auto k = static_cast<std::size_t>(h.n[static_cast<std::size_t>(r)]++);
        h.col[static_cast<std::size_t>(r)][k] = c;
        h.val[static_cast<std::size_t>(r)][k] = H(r, c);
      }
}

// U = P H^T (n x M, column-major, leading dimension kLd) by contiguous column operations (P
// symmetric): U.col(r) = sum_c H(r,c) P.col(c), with a fixed trip count for rows of up to 16
// terms (all of the current models' rows; longer ones take the loop below).
template <int M>
ASVNAV_ALWAYS_INLINE void P_times_Ht_body(const double* __restrict P, const SparseH<M>& h,
                                          double* __restrict U) {
  constexpr int n = kStateDim;
  for (int r = 0; r < M; ++r) {
    double* __restrict u = U + static_cast<std::ptrdiff_t>(r) * kLd;
    for (int i = n; i < kLd; ++i) // the padding: zero, so that the gain's columns of kLd are
      u[i] = 0.0;                 // finite there
    const auto rr = static_cast<std::size_t>(r);
    if (core::combine_columns<n, 16>(h.n[rr], u, h.col[rr].data(), h.val[rr].data(), P))
      continue;
    for (int i = 0; i < n; ++i)
      u[i] = 0.0;
    for (int t = 0; t < h.n[rr]; ++t) {
      const double v = h.val[rr][static_cast<std::size_t>(t)];
      const double* __restrict p =
          P + static_cast<std::ptrdiff_t>(h.col[rr][static_cast<std::size_t>(t)]) * n;
      for (int i = 0; i < n; ++i)
        u[i] += v * p[i];
    }
  }
}

#if defined(ASVNAV_SIMD_VARIANTS)
template <int M>
ASVNAV_TARGET_V4 void P_times_Ht_v4(const double* __restrict P, const SparseH<M>& h,
                                    double* __restrict U) {
  P_times_Ht_body<M>(P, h, U);
}
template <int M>
ASVNAV_TARGET_V3 void P_times_Ht_v3(const double* __restrict P, const SparseH<M>& h,
                                    double* __restrict U) {
  P_times_Ht_body<M>(P, h, U);
}
#endif
template <int M> void P_times_Ht(const double* P, const SparseH<M>& h, double* U) {
#if defined(ASVNAV_SIMD_VARIANTS)
  switch (core::simd_level()) {
  case core::SimdLevel::kV4:
    return P_times_Ht_v4<M>(P, h, U);
  case core::SimdLevel::kV3:
    return P_times_Ht_v3<M>(P, h, U);
  case core::SimdLevel::kBaseline:
    break;
  }
#endif
  P_times_Ht_body<M>(P, h, U);
}

// S^-1 = L^-T L^-1 from the Cholesky factor S = L L^T (M x M, L column-major and lower):
// Si[a][b], symmetric. Once per update, in scalars; the gain's rows are then M independent dot
// products with U's row, where two substitutions through L made each of the row's M entries wait
// for the one before (the 6-row gain kernel timed alone: 222-228 -> 192-194 ns on this machine).
template <int M>
ASVNAV_ALWAYS_INLINE void inverse_from_cholesky(const double* L, double (&Si)[M][M]) {
  double Li[M][M] = {}; // L^-1, lower: Li[i][j] for i >= j
  for (int j = 0; j < M; ++j)
    Li[j][j] = 1.0 / L[j * M + j];
  for (int j = 0; j < M; ++j)
    for (int i = j + 1; i < M; ++i) {
      double t = 0.0;
      for (int k = j; k < i; ++k)
        t += L[k * M + i] * Li[k][j];
      Li[i][j] = -t * Li[i][i];
    }
  for (int a = 0; a < M; ++a)
    for (int b = a; b < M; ++b) {
      double t = 0.0;
      for (int k = b; k < M; ++k)
        t += Li[k][a] * Li[k][b];
      Si[a][b] = Si[b][a] = t;
    }
}

// From U = P H^T, S = L L^T and the innovation y: the gain K = U S^-1 (thesis eq. 4.15; S^-1
// from L, inverse_from_cholesky), W = U - K S with that K (so that the Joseph update is exact for
// the gain it uses), dx = K y (eq. 4.16), and the check that the new diagonal
// P_ii - K(i,:) U(i,:)^T - W(i,:) K(i,:)^T stays positive and finite wherever P_ii is not zero (a
// state frozen with zero covariance stays so). All n x M column-major; L and S are M x M
// column-major. Returns false when the check fails.
#if defined(__GNUC__)
// Row i of K, W and dx depends on row i of U only: blocks of as many rows as the vector type V
// holds, each done in registers (the same operations, in the same order, as the portable version
// below).
template <int M, class V>
ASVNAV_ALWAYS_INLINE bool gain_blocks(const double* __restrict P, const double* __restrict U,
                                      const double* L, const double* Sm, const double* y,
                                      double* __restrict K, double* __restrict W,
                                      double* __restrict dx) {
  constexpr int n = kStateDim;
  constexpr int w = static_cast<int>(sizeof(V) / sizeof(double));
  static_assert(kLd % w == 0);
  double Si[M][M];
  inverse_from_cholesky<M>(L, Si);
  alignas(64) double dxb[kLd], db[kLd];
  for (int i = 0; i < kLd; ++i)
    db[i] = i < n ? P[i * (n + 1)] : 1.0;
  for (int r = 0; r < kLd; r += w) {
    V u[M], k[M];
    for (int j = 0; j < M; ++j)
      std::memcpy(&u[j], U + j * kLd + r, sizeof(V));
    for (int j = 0; j < M; ++j) { // K = U S^-1
      k[j] = Si[0][j] * u[0];
      for (int q = 1; q < M; ++q)
        k[j] += Si[q][j] * u[q];
    }
    V dxv = {}, dv;
    std::memcpy(&dv, db + r, sizeof(V));
    for (int j = 0; j < M; ++j) {
      V wj = u[j]; // W = U - K S
      for (int q = 0; q < M; ++q)
        wj -= Sm[j * M + q] * k[q];
      std::memcpy(K + j * kLd + r, &k[j], sizeof(V));
      std::memcpy(W + j * kLd + r, &wj, sizeof(V));
      dxv += k[j] * y[j];
      dv -= k[j] * (u[j] + wj);
    }
    std::memcpy(dxb + r, &dxv, sizeof(V));
    std::memcpy(db + r, &dv, sizeof(V));
  }
  bool ok = true;
  for (int i = 0; i < n; ++i) {
    const double p = P[i * (n + 1)];
    const double di = db[i];
    dx[i] = dxb[i];
    // (x - x == 0) is false for NaN and +-inf.
    ok &= ((p == 0.0) | ((di > 0.0) & (di - di == 0.0))) & (dx[i] - dx[i] == 0.0);
  }
  return ok;
}
#endif

#if defined(ASVNAV_SIMD_VARIANTS)
template <int M>
ASVNAV_TARGET_V4 bool gain_v4(const double* __restrict P, const double* __restrict U,
                              const double* L, const double* Sm, const double* y,
                              double* __restrict K, double* __restrict W, double* __restrict dx) {
  return gain_blocks<M, core::V8d>(P, U, L, Sm, y, K, W, dx);
}
template <int M>
ASVNAV_TARGET_V3 bool gain_v3(const double* __restrict P, const double* __restrict U,
                              const double* L, const double* Sm, const double* y,
                              double* __restrict K, double* __restrict W, double* __restrict dx) {
  return gain_blocks<M, core::V4d>(P, U, L, Sm, y, K, W, dx);
}
#endif

template <int M>
bool gain(const double* __restrict P, const double* __restrict U, const double* L, const double* Sm,
          const double* y, double* __restrict K, double* __restrict W, double* __restrict dx) {
#if defined(ASVNAV_SIMD_VARIANTS)
  switch (core::simd_level()) {
  case core::SimdLevel::kV4:
    return gain_v4<M>(P, U, L, Sm, y, K, W, dx);
  case core::SimdLevel::kV3:
    return gain_v3<M>(P, U, L, Sm, y, K, W, dx);
  case core::SimdLevel::kBaseline:
    break;
  }
#endif
#if defined(__GNUC__)
  return gain_blocks<M, core::V2d>(P, U, L, Sm, y, K, W, dx);
#else
  constexpr int n = kStateDim;
  double Si[M][M];
  inverse_from_cholesky<M>(L, Si);
  for (int j = 0; j < M; ++j) // K = U S^-1
    for (int i = 0; i < kLd; ++i) {
      double t = Si[0][j] * U[i];
      for (int q = 1; q < M; ++q)
        t += Si[q][j] * U[q * kLd + i];
      K[j * kLd + i] = t;
    }
  for (int j = 0; j < M; ++j) // W = U - K S
    for (int i = 0; i < kLd; ++i) {
      double t = U[j * kLd + i];
      for (int q = 0; q < M; ++q)
        t -= Sm[j * M + q] * K[q * kLd + i];
      W[j * kLd + i] = t;
    }
  double d[n];
  for (int i = 0; i < n; ++i) {
    dx[i] = 0.0;
    d[i] = P[i * (n + 1)];
  }
  for (int j = 0; j < M; ++j) {
    const double* __restrict wj = W + j * kLd;
    const double* __restrict uj = U + j * kLd;
    const double* __restrict kj = K + j * kLd;
    const double yj = y[j];
    for (int i = 0; i < n; ++i) {
      dx[i] += kj[i] * yj;
      d[i] -= kj[i] * (uj[i] + wj[i]);
    }
  }
  bool ok = true;
  for (int i = 0; i < n; ++i) {
    const double p = P[i * (n + 1)];
    // (x - x == 0) is false for NaN and +-inf.
    ok &= ((p == 0.0) | ((d[i] > 0.0) & (d[i] - d[i] == 0.0))) & (dx[i] - dx[i] == 0.0);
  }
  return ok;
#endif
}

// The Cholesky factor S = L L^T of the symmetric M x M S (its lower triangle is read; S and L
// column-major, L's upper triangle zero) and the NIS y^T S^-1 y = |L^-1 y|^2. False when S is
// not positive definite or an entry is not finite. Fixed size, fully unrolled: Eigen's LLT
// goes through its blocked, run-time-sized code even for a 6 x 6 matrix.
template <int M>
ASVNAV_ALWAYS_INLINE bool cholesky_nis(const double* S, const double* y, double* L, double& nis) {
  for (int i = 0; i < M * M; ++i)
    L[i] = 0.0;
  for (int j = 0; j < M; ++j) {
    double d = S[j * M + j];
    for (int k = 0; k < j; ++k)
      d -= L[k * M + j] * L[k * M + j];
    if (!(d > 0.0) || !std::isfinite(d)) // false for NaN too
      return false;
    const double ljj = std::sqrt(d);
    L[j * M + j] = ljj;
    for (int i = j + 1; i < M; ++i) {
      double s = S[j * M + i];
      for (int k = 0; k < j; ++k)
        s -= L[k * M + i] * L[k * M + j];
      L[j * M + i] = s / ljj;
    }
  }
  double z[M];
  nis = 0.0;
  for (int i = 0; i < M; ++i) { // L z = y
    double s = y[i];
    for (int k = 0; k < i; ++k)
      s -= L[k * M + i] * z[k];
    z[i] = s / L[i * M + i];
    nis += z[i] * z[i];
  }
  return std::isfinite(nis);
}

// Column j of the Joseph update's lower triangle: out(i) = in(i) - K(i,:) a - W(i,:) b for
// i >= j, a = U(j,:), b = K(j,:) (K, W n x M column-major); two independent sums keep the
// dependency chains short. out may be in.
template <int M>
ASVNAV_ALWAYS_INLINE void joseph_column(double* out, const double* in, const double* __restrict K,
                                        const double* __restrict W, const double* a_in,
                                        const double* b_in, int j) {
  constexpr int n = kStateDim;
  double a[M], b[M];
  for (int k = 0; k < M; ++k) {
    a[k] = a_in[k * kLd];
    b[k] = b_in[k * kLd];
  }
  for (int i = j; i < n; ++i) {
    double s0 = 0.0, s1 = 0.0;
    for (int k = 0; k < M; ++k) {
      s0 += K[k * kLd + i] * a[k];
      s1 += W[k * kLd + i] * b[k];
    }
    out[i] = in[i] - (s0 + s1);
  }
}

// P_out = P - K U^T - W K^T (n x n column-major; K, U, W n x M, leading dimension kLd; P_out
// may be P): the lower triangle column by column (each column reads only its own column of P),
// then mirrored into the upper triangle.
//
// With GCC's vector extensions the columns go in blocks of w rows (the vector type's: 8 in the
// AVX-512 variant, 4 in the AVX2 one, 2 in the baseline) that start at a multiple of w (K's and
// W's blocks aligned, no loop tails): the rows above the diagonal in the first block come out
// too, and are overwritten by the mirror. The last block of a column (rows 32..39 for w = 8,
// 36..39 for 4, 36..37 for 2) reads up to 3 rows past it, which are the next column's first
// entries (finite, not yet written), and stores only the rows of this column; the last column,
// whose block would read past P, takes the scalar loop.
#if defined(__GNUC__)
template <int M, class V>
ASVNAV_ALWAYS_INLINE void joseph_blocks(double* P_out, const double* P, const double* K,
                                        const double* U, const double* W) {
  constexpr int n = kStateDim;
  constexpr int w = static_cast<int>(sizeof(V) / sizeof(double));
  constexpr int kLast = (n - 1) / w * w; // the first row of a column's last block
  static_assert(kLd >= kLast + w && n - kLast <= w);
  for (int j = 0; j + 1 < n; ++j) {
    V a[M], b[M];
    for (int k = 0; k < M; ++k) {
      a[k] = V{} + U[j + k * kLd];
      b[k] = V{} + K[j + k * kLd];
    }
    const double* in = P + static_cast<std::ptrdiff_t>(j) * n;
    double* out = P_out + static_cast<std::ptrdiff_t>(j) * n;
    auto block = [&](int r, V& x) ASVNAV_ALWAYS_INLINE_LAMBDA {
      V wk, s0, s1;
      std::memcpy(&x, K + r, sizeof(V));
      std::memcpy(&wk, W + r, sizeof(V));
      s0 = x * a[0];
      s1 = wk * b[0];
      for (int k = 1; k < M; ++k) {
        std::memcpy(&x, K + k * kLd + r, sizeof(V));
        std::memcpy(&wk, W + k * kLd + r, sizeof(V));
        s0 += x * a[k];
        s1 += wk * b[k];
      }
      std::memcpy(&x, in + r, sizeof(V));
      x -= s0 + s1;
    };
    V x;
    for (int r = j / w * w; r < kLast; r += w) {
      block(r, x);
      std::memcpy(out + r, &x, sizeof(V));
    }
    block(kLast, x);
    std::memcpy(out + kLast, &x, sizeof(double) * (n - kLast));
  }
  joseph_column<M>(P_out + static_cast<std::ptrdiff_t>(n - 1) * n,
                   P + static_cast<std::ptrdiff_t>(n - 1) * n, K, W, U + (n - 1), K + (n - 1),
                   n - 1);
  // The mirror's tiles: 2 x 2 in the baseline variant, 4 x 4 in the others.
  core::mirror_lower<n, std::conditional_t<sizeof(V) == sizeof(core::V2d), core::V2d, core::V4d>>(
      P_out);
}
#endif

#if defined(ASVNAV_SIMD_VARIANTS)
template <int M>
ASVNAV_TARGET_V4 void joseph_v4(double* P_out, const double* P, const double* K, const double* U,
                                const double* W) {
  joseph_blocks<M, core::V8d>(P_out, P, K, U, W);
}
template <int M>
ASVNAV_TARGET_V3 void joseph_v3(double* P_out, const double* P, const double* K, const double* U,
                                const double* W) {
  joseph_blocks<M, core::V4d>(P_out, P, K, U, W);
}
#endif

template <int M>
void joseph_update(double* P_out, const double* P, const double* K, const double* U,
                   const double* W) {
#if defined(ASVNAV_SIMD_VARIANTS)
  switch (core::simd_level()) {
  case core::SimdLevel::kV4:
    return joseph_v4<M>(P_out, P, K, U, W);
  case core::SimdLevel::kV3:
    return joseph_v3<M>(P_out, P, K, U, W);
  case core::SimdLevel::kBaseline:
    break;
  }
#endif
#if defined(__GNUC__)
  joseph_blocks<M, core::V2d>(P_out, P, K, U, W);
#else
  constexpr int n = kStateDim;
  for (int j = 0; j < n; ++j)
    joseph_column<M>(P_out + static_cast<std::ptrdiff_t>(j) * n,
                     P + static_cast<std::ptrdiff_t>(j) * n, K, W, U + j, K + j, j);
  core::mirror_lower<n>(P_out);
#endif
}
} // namespace

template <int M>
Ekf::UpdateResult Ekf::try_update(const StateCov& P, const Eigen::Matrix<double, M, 1>& y,
                                  const MeasJacobian<M>& H, const Eigen::Matrix<double, M, M>& R,
                                  double gate, bool force, double& nis) {
  using MatNM = Eigen::Matrix<double, kLd, M>; // rows kStateDim..kLd-1: padding
  SparseH<M> h;
  sparse_rows<M>(H, h);
  alignas(64) MatNM U;
  P_times_Ht<M>(P.data(), h, U.data());
  Eigen::Matrix<double, M, M> Sm = R; // thesis eq. 4.14: S = H U + R
  for (int r = 0; r < M; ++r) {
    const auto rr = static_cast<std::size_t>(r);
    for (int t = 0; t < h.n[rr]; ++t)
      Sm.row(r) +=
          h.val[rr][static_cast<std::size_t>(t)] * U.row(h.col[rr][static_cast<std::size_t>(t)]);
  }
  Eigen::Matrix<double, M, M> L;
  if (!cholesky_nis<M>(Sm.data(), y.data(), L.data(), nis))
    return UpdateResult::kNumerical;
  if (!force && nis > gate)
    return UpdateResult::kGated;
  // Joseph form (I-KH) P (I-KH)^T + K R K^T (thesis eq. 4.17 in its stable form), evaluated
  // without forming I-KH: it equals P - K U^T - (U - K S) K^T for any gain K
  // (docs/filter.md). The result is symmetric, so only the lower triangle is computed:
  // P - K U^T - W K^T with W = U - K S. The new diagonal is checked before P_ is written, so
  // a failed update leaves P_ and x_ as they were.
  alignas(64) MatNM K, W;
  StateVector dx;
  if (!gain<M>(P.data(), U.data(), L.data(), Sm.data(), y.data(), K.data(), W.data(), dx.data())) {
    ++counters_.covariance_repairs;
    return UpdateResult::kNumerical;
  }
  joseph_update<M>(P_.data(), P.data(), K.data(), U.data(), W.data());
  x_ += dx;
  x_(S::kYaw) = core::wrap_angle(x_(S::kYaw));
  return UpdateResult::kAccepted;
}

template <int M, class Inflate>
Status Ekf::gated_update(const StateCov& P_src, const Eigen::Matrix<double, M, 1>& y,
                         const MeasJacobian<M>& H, const Eigen::Matrix<double, M, M>& R,
                         double gate, ChannelCounters& cnt, ChannelState& ch, bool first,
                         double& nis_out, Inflate inflate) {
  double nis = kNaN;
  UpdateResult r = try_update<M>(P_src, y, H, R, gate, false, nis);
  if (r != UpdateResult::kAccepted && &P_src != &P_)
    P_ = P_src; // not applied: the prior stands
  if (r == UpdateResult::kNumerical) {
    if (first)
      ++cnt.rejected_invalid;
    return Status::kRejectedInvalid;
  }
  if (r == UpdateResult::kGated) {
    if (!first)
      return Status::kRejectedGate;
    nis_out = nis;
    ++ch.consecutive_rejections;
    if (ch.consecutive_rejections <= opt_.reacquire_after) {
      ++cnt.rejected_gate;
      return Status::kRejectedGate;
    }
    // Re-acquisition: the measurements have disagreed for too long, so the filter's belief is
    // the likelier culprit. Widen the observed states by the innovation and accept.
    const StateCov P_before = P_;
    inflate(y);
    r = try_update<M>(P_, y, H, R, gate, true, nis);
    if (r != UpdateResult::kAccepted) {
      P_ = P_before;
      ++cnt.rejected_invalid;
      return Status::kRejectedInvalid;
    }
    ++cnt.reacquisitions;
  }
  if (first) {
    ch.consecutive_rejections = 0;
    ++cnt.applied;
    if (late_)
      ++cnt.applied_late;
    nis_out = nis;
  }
  return Status::kApplied;
}

Status Ekf::apply_imu(const ImuMeasurement& m, bool first, const StateCov& P_src) {
  MeasJacobian<6> H;
  Eigen::Matrix<double, 6, 1> z;
  z << m.gyro_rad_s, m.accel_m_s2;
  const Eigen::Matrix<double, 6, 1> y =
      z - h_imu(x_, opt_.imu_lever_arm_b_m, opt_.gravity_m_s2, &H);
  Eigen::Matrix<double, 6, 1> r;
  r.head<3>().setConstant(opt_.gyro_noise_rad_s * opt_.gyro_noise_rad_s);
  r.tail<3>().setConstant(opt_.accel_noise_m_s2 * opt_.accel_noise_m_s2);
  const Eigen::Matrix<double, 6, 6> R = r.asDiagonal();
  return gated_update<6>(P_src, y, H, R, gate_imu_, counters_.imu, ch_imu_, first, nis_.nis_imu,
                         [this](const Eigen::Matrix<double, 6, 1>& yy) {
                           for (int i = 0; i < 3; ++i) {
                             P_(S::kRate + i, S::kRate + i) += yy(i) * yy(i);
                             P_(S::kAcc + i, S::kAcc + i) += yy(3 + i) * yy(3 + i);
                           }
                         });
}

Status Ekf::apply_incl(const InclinometerMeasurement& m, bool first) {
  MeasJacobian<2> H;
  const Vector2d h = h_inclinometer(x_, incl_model_, &H);
  Vector2d y(core::wrap_angle(m.roll_rad - h(0)), m.pitch_rad - h(1));
  const double s2 = opt_.inclinometer_noise_rad * opt_.inclinometer_noise_rad;
  const Eigen::Matrix2d R = Eigen::Vector2d::Constant(s2).asDiagonal();
  return gated_update<2>(P_, y, H, R, gate_incl_, counters_.inclinometer, ch_incl_, first,
                         nis_.nis_inclinometer, [this](const Vector2d& yy) {
                           P_(S::kRoll, S::kRoll) += yy(0) * yy(0);
                           P_(S::kPitch, S::kPitch) += yy(1) * yy(1);
                         });
}

bool Ekf::gnss_fix_usable(const GnssMeasurement& m) const {
  return m.quality != FixQuality::kNone &&
         static_cast<int>(m.quality) >= static_cast<int>(opt_.gnss_min_quality);
}

Status Ekf::apply_gnss(const GnssMeasurement& m, bool first) {
  // Parts were validated in process(); absent parts are the R -> infinity of eq. 5.24.
  Status best = Status::kRejectedInvalid;
  auto merge = [&best](Status s) {
    if (s == Status::kApplied || best == Status::kRejectedInvalid)
      best = s;
  };
  if (m.has_position) {
    const auto& tab = opt_.gnss_position_noise[static_cast<int>(m.quality)];
    auto pick = [&](double gst, double table) {
      return (std::isfinite(gst) && gst > 0.0) ? std::max(gst, opt_.gnss_min_sigma_m) : table;
    };
    const Vector3d sig(pick(m.sigma_north_m, tab.horizontal_m),
                       pick(m.sigma_east_m, tab.horizontal_m),
                       pick(m.sigma_down_m, tab.vertical_m));
    const Eigen::Matrix3d R = sig.array().square().matrix().asDiagonal();
    MeasJacobian<3> H;
    const Vector3d y = m.p_n_m - h_gnss_position(x_, opt_.gnss_lever_arm_b_m, &H);
    const Status s = gated_update<3>(P_, y, H, R, gate_pos_, counters_.gnss_position, ch_pos_,
                                     first, nis_.nis_gnss_position, [this](const Vector3d& yy) {
                                       for (int i = 0; i < 3; ++i)
                                         P_(S::kPos + i, S::kPos + i) += yy(i) * yy(i);
                                     });
    if (s == Status::kApplied) {
      last_fix_t_ = std::max(last_fix_t_, m.t_ns);
      if (ns_to_s(t_ - last_fix_t_) <= opt_.dead_reckoning_after_s)
        mode_ = Mode::kAided;
    }
    merge(s);
  }
  if (m.has_heading) {
    const double sh = (std::isfinite(m.sigma_heading_rad) && m.sigma_heading_rad > 0.0)
                          ? m.sigma_heading_rad
                          : opt_.gnss_heading_noise_rad;
    MeasJacobian<1> H;
    Eigen::Matrix<double, 1, 1> y, R;
    y(0) = core::wrap_angle(m.heading_rad - h_gnss_heading(x_, &H));
    R(0) = sh * sh;
    merge(gated_update<1>(
        P_, y, H, R, gate_head_, counters_.gnss_heading, ch_head_, first, nis_.nis_gnss_heading,
        [this](const Eigen::Matrix<double, 1, 1>& yy) { P_(S::kYaw, S::kYaw) += yy(0) * yy(0); }));
  }
  if (m.has_velocity) {
    MeasJacobian<2> H;
    const Vector2d y = m.v_n_m_s - h_gnss_velocity(x_, opt_.gnss_lever_arm_b_m, &H);
    const double sv = (std::isfinite(m.sigma_velocity_m_s) && m.sigma_velocity_m_s > 0.0)
                          ? m.sigma_velocity_m_s
                          : opt_.gnss_velocity_noise_m_s;
    const Eigen::Matrix2d R = Eigen::Vector2d::Constant(sv * sv).asDiagonal();
    merge(gated_update<2>(P_, y, H, R, gate_vel_, counters_.gnss_velocity, ch_vel_, first,
                          nis_.nis_gnss_velocity, [this](const Vector2d& yy) {
                            const double v2 = yy.squaredNorm();
                            for (int i = 0; i < 3; ++i)
                              P_(S::kVel + i, S::kVel + i) += v2;
                          }));
  }
  return best;
}

Status Ekf::process(const ImuMeasurement& m) {
  ++counters_.imu.received;
  if (!finite3(m.gyro_rad_s) || !finite3(m.accel_m_s2)) {
    ++counters_.imu.rejected_invalid;
    return Status::kRejectedInvalid;
  }
  if (!initialised_) {
    if (have_imu_ && m.t_ns <= last_imu_.t_ns) {
      ++counters_.imu.rejected_time;
      return Status::kRejectedTime;
    }
    last_imu_ = m;
    have_imu_ = true;
    return Status::kNotInitialised;
  }
  const TimeNs Ts_ns = s_to_ns(opt_.Ts_s);
  if (m.t_ns <= t_ || m.t_ns - t_ < Ts_ns / 2) {
    ++counters_.imu.rejected_time;
    return Status::kRejectedTime;
  }
  const TimeNs dt = m.t_ns - t_;
  long long nsteps = (dt + Ts_ns / 2) / Ts_ns;
  if (dt > Ts_ns + Ts_ns / 2)
    ++counters_.imu_gaps;
  const auto max_steps = static_cast<long long>(opt_.max_prediction_gap_s / opt_.Ts_s);
  nsteps = std::clamp(nsteps, 1LL, std::max(1LL, max_steps));
  // The last step predicts straight into the new epoch's prior, and the IMU update reads it
  // from there: the prior is kept for late measurements without a copy.
  adapt_wave_noise(static_cast<double>(nsteps) * opt_.Ts_s);
  Epoch& e = push_epoch();
  e.wave_moment = wave_moment_;
  if (expected_fix_t_ >= 0 && e.seq % kCheckpointEvery != 0 &&
      m.t_ns - Ts_ns / 2 <= expected_fix_t_ && expected_fix_t_ < m.t_ns + Ts_ns / 2) {
    // The epoch find_epoch() will give the next fix (at regular epochs): keep its prior.
    e.fix_slot = static_cast<int>(next_fix_slot_);
    P_fix_seq_[next_fix_slot_] = e.seq;
    next_fix_slot_ = (next_fix_slot_ + 1) % kFixSlots;
  }
  for (long long k = 0; k + 1 < nsteps; ++k)
    predict_step(u_);
  StateCov& prior = prior_of(e);
  model_.predict(x_, P_, u_, prior);
  counters_.predict_steps += static_cast<std::uint64_t>(nsteps);
  t_ = m.t_ns;
  nis_.nis_imu = nis_.nis_inclinometer = nis_.nis_gnss_position = nis_.nis_gnss_heading =
      nis_.nis_gnss_velocity = kNaN;
  e.t = t_;
  e.x_prior = x_;
  e.u = u_;
  e.nsteps = static_cast<int>(nsteps);
  e.has_imu = true;
  e.imu = m;
  e.has_incl = false;
  e.n_gnss = 0;
  const Status s = apply_imu(m, true, prior);
  apply_due_pending();
  update_mode(ns_to_s(dt));
  last_imu_ = m;
  have_imu_ = true;
  return s;
}

void Ekf::update_mode(double dt_s) {
  const double since = ns_to_s(t_ - last_fix_t_);
  if (since > opt_.dead_reckoning_after_s) {
    if (mode_ != Mode::kDeadReckoning) {
      mode_ = Mode::kDeadReckoning;
      ++counters_.outages;
    }
    counters_.outage_time_s += dt_s;
  } else {
    mode_ = Mode::kAided;
  }
}

Status Ekf::process(const InclinometerMeasurement& m) {
  ++counters_.inclinometer.received;
  if (!std::isfinite(m.roll_rad) || !std::isfinite(m.pitch_rad) ||
      std::abs(m.roll_rad) > 0.5 * kPi || std::abs(m.pitch_rad) > 0.5 * kPi) {
    ++counters_.inclinometer.rejected_invalid;
    return Status::kRejectedInvalid;
  }
  if (have_incl_ && m.t_ns <= last_incl_.t_ns) {
    ++counters_.inclinometer.rejected_time;
    return Status::kRejectedTime;
  }
  last_incl_ = m;
  have_incl_ = true;
  if (!initialised_)
    return Status::kNotInitialised;
  return route_incl(m);
}

Status Ekf::route_incl(const InclinometerMeasurement& m) {
  const TimeNs half = s_to_ns(opt_.Ts_s) / 2;
  if (m.t_ns > t_ + half) {
    if (pending_incl_.size() >= 8) {
      pending_incl_.erase(pending_incl_.begin());
      ++counters_.inclinometer.rejected_too_late;
    }
    pending_incl_.push_back(m);
    return Status::kPending;
  }
  const int i = find_epoch(m.t_ns);
  if (i < 0) {
    ++counters_.inclinometer.rejected_too_late;
    return Status::kRejectedTooLate;
  }
  Epoch& e = epoch(i);
  if (e.has_incl) { // a second sample in one epoch: treat as a duplicate
    ++counters_.inclinometer.rejected_time;
    return Status::kRejectedTime;
  }
  e.has_incl = true;
  e.incl = m;
  if (static_cast<std::size_t>(i) + 1 == size_)
    return apply_incl(m, true);
  late_kind_incl_ = true;
  late_ = true;
  replay_from(i);
  late_ = false;
  return last_late_status_ == Status::kApplied ? Status::kAppliedLate : last_late_status_;
}

Status Ekf::process(const GnssMeasurement& m) {
  auto count_all = [&](auto member) {
    if (m.has_position)
      ++(counters_.gnss_position.*member);
    if (m.has_heading)
      ++(counters_.gnss_heading.*member);
    if (m.has_velocity)
      ++(counters_.gnss_velocity.*member);
  };
  count_all(&ChannelCounters::received);
  if (have_gnss_t_ && m.t_ns <= last_gnss_t_) {
    count_all(&ChannelCounters::rejected_time);
    return Status::kRejectedTime;
  }
  if (have_gnss_t_) // the next fix, if they keep their interval
    expected_fix_t_ = m.t_ns + (m.t_ns - last_gnss_t_);
  last_gnss_t_ = m.t_ns;
  have_gnss_t_ = true;
  // Validate each part once, here; invalid parts are dropped and counted.
  GnssMeasurement v = m;
  const bool fix = gnss_fix_usable(m);
  if (!fix)
    ++counters_.gnss_no_fix;
  if (v.has_position && (!fix || !finite3(v.p_n_m))) {
    v.has_position = false;
    ++counters_.gnss_position.rejected_invalid;
  }
  if (v.has_heading && !(std::isfinite(v.heading_rad) && std::abs(v.heading_rad) <= 4.0 * kPi)) {
    v.has_heading = false;
    ++counters_.gnss_heading.rejected_invalid;
  }
  if (v.has_velocity && (!fix || !v.v_n_m_s.allFinite())) {
    v.has_velocity = false;
    ++counters_.gnss_velocity.rejected_invalid;
  }
  if (!v.has_position && !v.has_heading && !v.has_velocity)
    return Status::kRejectedInvalid;
  if (!initialised_) {
    if (try_initialise(v))
      return Status::kApplied;
    return Status::kNotInitialised;
  }
  return route_gnss(v);
}

Status Ekf::route_gnss(const GnssMeasurement& m) {
  const TimeNs half = s_to_ns(opt_.Ts_s) / 2;
  if (m.t_ns > t_ + half) {
    if (pending_gnss_.size() >= 8) {
      pending_gnss_.erase(pending_gnss_.begin());
      ++counters_.gnss_position.rejected_too_late;
    }
    pending_gnss_.push_back(m);
    return Status::kPending;
  }
  const int i = find_epoch(m.t_ns);
  Epoch* e = i >= 0 ? &epoch(i) : nullptr;
  if (!e || e->n_gnss >= static_cast<int>(e->gnss.size())) {
    if (m.has_position)
      ++counters_.gnss_position.rejected_too_late;
    if (m.has_heading)
      ++counters_.gnss_heading.rejected_too_late;
    if (m.has_velocity)
      ++counters_.gnss_velocity.rejected_too_late;
    return Status::kRejectedTooLate;
  }
  e->gnss[static_cast<std::size_t>(e->n_gnss++)] = m;
  if (static_cast<std::size_t>(i) + 1 == size_)
    return apply_gnss(m, true);
  late_kind_incl_ = false;
  late_ = true;
  replay_from(i);
  late_ = false;
  return last_late_status_ == Status::kApplied ? Status::kAppliedLate : last_late_status_;
}

void Ekf::replay_from(int i) {
  // The newest measurement of epoch i is the late one (first application); everything else is
  // re-applied silently (no counters) on the way back to the present.
  ++counters_.replays;
  const bool late_is_incl = late_kind_incl_;
  // From epoch i itself when its prior is kept (a checkpoint, or the epoch the fix was expected
  // at), else from the checkpoint before it (the ring keeps it: accept_ + kCheckpointEvery - 1
  // epochs), re-applying the epochs up to i silently as well.
  const int c =
      holds_fix_prior(epoch(i)) ? i : i - static_cast<int>(epoch(i).seq % kCheckpointEvery);
  counters_.replayed_epochs += size_ - static_cast<std::size_t>(c);
  x_ = epoch(c).x_prior;
  wave_moment_ = epoch(c).wave_moment;
  const Estimate nis_keep = nis_;
  last_late_status_ = Status::kRejectedInvalid;
  for (int j = c; j < static_cast<int>(size_); ++j) {
    Epoch& e = epoch(j);
    StateCov& prior = prior_of(e);
    if (j > c) {
      // The sea-state estimate as the on-time run had it: from the posterior of epoch j - 1.
      adapt_wave_noise(static_cast<double>(e.nsteps) * opt_.Ts_s);
      e.wave_moment = wave_moment_;
      for (int k = 0; k + 1 < e.nsteps; ++k)
        predict_step(e.u);
      if (e.nsteps > 0)
        model_.predict(x_, P_, e.u, prior);
      else
        prior = P_;
      e.x_prior = x_;
    }
    const bool here = j == i;
    if (e.has_imu)
      apply_imu(e.imu, false, prior);
    else
      P_ = prior;
    if (e.has_incl) {
      const bool first = here && late_is_incl;
      const Status s = apply_incl(e.incl, first);
      if (first)
        last_late_status_ = s;
    }
    for (int g = 0; g < e.n_gnss; ++g) {
      const bool first = here && !late_is_incl && g + 1 == e.n_gnss;
      const Status s = apply_gnss(e.gnss[static_cast<std::size_t>(g)], first);
      if (first)
        last_late_status_ = s;
    }
  }
  // Keep the NIS of the late measurement, restore the others of the current epoch.
  Estimate keep = nis_keep;
  if (late_is_incl) {
    keep.nis_inclinometer = nis_.nis_inclinometer;
  } else {
    keep.nis_gnss_position = nis_.nis_gnss_position;
    keep.nis_gnss_heading = nis_.nis_gnss_heading;
    keep.nis_gnss_velocity = nis_.nis_gnss_velocity;
  }
  nis_ = keep;
}

void Ekf::apply_due_pending() {
  const TimeNs half = s_to_ns(opt_.Ts_s) / 2;
  while (!pending_incl_.empty() && pending_incl_.front().t_ns <= t_ + half) {
    const InclinometerMeasurement m = pending_incl_.front();
    pending_incl_.erase(pending_incl_.begin());
    route_incl(m);
  }
  while (!pending_gnss_.empty() && pending_gnss_.front().t_ns <= t_ + half) {
    const GnssMeasurement m = pending_gnss_.front();
    pending_gnss_.erase(pending_gnss_.begin());
    route_gnss(m);
  }
}

Status Ekf::process(const ThrusterMeasurement& m) {
  ++counters_.thruster.received;
  if (!std::isfinite(m.f_N) || !std::isfinite(m.alpha_rad)) {
    ++counters_.thruster.rejected_invalid;
    return Status::kRejectedInvalid;
  }
  if (have_thruster_t_ && m.t_ns <= last_thruster_t_) {
    ++counters_.thruster.rejected_time;
    return Status::kRejectedTime;
  }
  last_thruster_t_ = m.t_ns;
  have_thruster_t_ = true;
  u_.f_N = m.f_N;
  u_.alpha_rad = m.alpha_rad;
  ++counters_.thruster.applied;
  return Status::kApplied;
}

bool Ekf::try_initialise(const GnssMeasurement& m) {
  if (!m.has_position || !have_incl_)
    return false;
  const bool heading = m.has_heading;
  if (opt_.init_requires_heading && !heading)
    return false;
  StateVector x0 = StateVector::Zero();
  x0(S::kRoll) = last_incl_.roll_rad;
  x0(S::kPitch) = last_incl_.pitch_rad;
  x0(S::kYaw) = heading ? m.heading_rad : 0.0;
  const Matrix3d R = core::R_nb(x0.segment<3>(S::kAtt));
  Vector3d v_n = Vector3d::Zero();
  if (m.has_velocity)
    v_n.head<2>() = m.v_n_m_s;
  const TimeNs t0 = have_imu_ ? last_imu_.t_ns : m.t_ns;
  x0.segment<3>(S::kPos) = m.p_n_m - R * opt_.gnss_lever_arm_b_m + v_n * ns_to_s(t0 - m.t_ns);
  x0.segment<3>(S::kVel) = R.transpose() * v_n;
  if (have_imu_)
    x0.segment<3>(S::kRate) = last_imu_.gyro_rad_s - opt_.initial_gyro_bias_rad_s;
  x0.segment<3>(S::kGyroBias) = opt_.initial_gyro_bias_rad_s;
  x0.segment<3>(S::kAccelBias) = opt_.initial_accel_bias_m_s2;
  StateCov P0 = initial_covariance();
  const auto& tab = opt_.gnss_position_noise[static_cast<int>(m.quality)];
  for (int i = 0; i < 3; ++i) {
    const double s = std::max(opt_.init_sigma_pos_m, i < 2 ? tab.horizontal_m : tab.vertical_m);
    P0(S::kPos + i, S::kPos + i) = s * s;
  }
  if (!heading)
    P0(S::kYaw, S::kYaw) = kPi * kPi;
  // The vessel floats near its equilibrium draught when it starts: the CG's down coordinate in
  // the GNSS driver's {n} (first fix or base station) starts the heave equilibrium state.
  x0(S::kHeaveRef) = x0(S::kPos + 2);
  P0(S::kHeaveRef, S::kHeaveRef) += P0(S::kPos + 2, S::kPos + 2) - P0(S::kHeaveRef, S::kPos + 2);
  P0(S::kHeaveRef, S::kPos + 2) = P0(S::kPos + 2, S::kHeaveRef) = P0(S::kPos + 2, S::kPos + 2);
  initialise(t0, x0, P0);
  last_fix_t_ = m.t_ns;
  if (m.has_position)
    ++counters_.gnss_position.applied;
  if (heading)
    ++counters_.gnss_heading.applied;
  return true;
}

Estimate Ekf::estimate() const {
  Estimate e;
  estimate(e);
  return e;
}

void Ekf::estimate(Estimate& e) const {
  e.t_ns = t_;
  e.mode = initialised_ ? mode_ : Mode::kUninitialised;
  e.x = x_;
  e.nis_imu = nis_.nis_imu;
  e.nis_inclinometer = nis_.nis_inclinometer;
  e.nis_gnss_position = nis_.nis_gnss_position;
  e.nis_gnss_heading = nis_.nis_gnss_heading;
  e.nis_gnss_velocity = nis_.nis_gnss_velocity;
  if (initialised_) {
    e.sigma = P_.diagonal(); // contiguous first, so that the square roots go by packets
    e.sigma = e.sigma.cwiseMax(0.0).cwiseSqrt();
    e.time_since_fix_s = ns_to_s(t_ - last_fix_t_);
  } else {
    e.sigma.setConstant(kNaN);
    e.time_since_fix_s = kNaN;
  }
}

} // namespace asvnav::filter
