#pragma once
// ASVNAV_SIMD_CLONES: compile a hot numeric kernel three times, for x86-64-v4 (AVX-512: the
// masked loop tails matter for the filter's 37-row columns), x86-64-v3 (AVX2, FMA) and the
// baseline, and pick one at load time by the CPU (GCC function multi-versioning). The
// build itself stays baseline x86-64, so the binaries run on any x86-64 machine. Only for
// kernels on raw arrays: Eigen's own packets are fixed at compile time.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) &&       \
    !defined(__SANITIZE_ADDRESS__) && !defined(ASVNAV_NO_SIMD_CLONES)
#define ASVNAV_SIMD_CLONES                                                                         \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define ASVNAV_SIMD_CLONES
#endif
// For the inner loops of such a kernel: inlined into each clone, so compiled for its target.
#if defined(__GNUC__)
#define ASVNAV_ALWAYS_INLINE inline __attribute__((always_inline))
#define ASVNAV_ALWAYS_INLINE_LAMBDA __attribute__((always_inline))
#else
#define ASVNAV_ALWAYS_INLINE inline
#define ASVNAV_ALWAYS_INLINE_LAMBDA
#endif

#include <cstring>
#include <utility>

namespace asvnav::core {

// Dense helpers for the kernels above, on n x n column-major matrices, to be inlined into a
// kernel (GCC and clang vector extensions: one AVX2 register per 4 doubles in the x86-64-v3
// clone, two SSE2 registers in the baseline one).
#if defined(__GNUC__)
using V4d = double __attribute__((vector_size(32)));
/// Eight doubles: one AVX-512 register in the x86-64-v4 clone, two AVX2 or four SSE2 registers
/// in the others. Not passed by value across calls (the baseline clone would pass it in memory).
using V8d = double __attribute__((vector_size(64)));

/// out(j..j+3, i..i+3) = in(i..i+3, j..j+3)^T for the 4 x 4 tiles at in and out (leading
/// dimension n), in registers with two shuffle stages.
template <int n> ASVNAV_ALWAYS_INLINE void transpose_tile(const double* in, double* out) {
  V4d c0, c1, c2, c3;
  std::memcpy(&c0, in, sizeof(V4d));
  std::memcpy(&c1, in + n, sizeof(V4d));
  std::memcpy(&c2, in + 2 * n, sizeof(V4d));
  std::memcpy(&c3, in + 3 * n, sizeof(V4d));
  const V4d t0 = __builtin_shufflevector(c0, c1, 0, 4, 2, 6);
  const V4d t1 = __builtin_shufflevector(c0, c1, 1, 5, 3, 7);
  const V4d t2 = __builtin_shufflevector(c2, c3, 0, 4, 2, 6);
  const V4d t3 = __builtin_shufflevector(c2, c3, 1, 5, 3, 7);
  const V4d r0 = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
  const V4d r1 = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
  const V4d r2 = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
  const V4d r3 = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
  std::memcpy(out, &r0, sizeof(V4d));
  std::memcpy(out + n, &r1, sizeof(V4d));
  std::memcpy(out + 2 * n, &r2, sizeof(V4d));
  std::memcpy(out + 3 * n, &r3, sizeof(V4d));
}
#else
template <int n> inline void transpose_tile(const double* in, double* out) {
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      out[j + i * n] = in[i + j * n];
}
#endif

/// Y = X^T for n x n X and Y with leading dimensions ld (Y must not be X).
template <int n, int ld = n>
ASVNAV_ALWAYS_INLINE void transpose(const double* X, double* __restrict Y) {
  constexpr int nb = n / 4 * 4;
  for (int j = 0; j < nb; j += 4)
    for (int i = 0; i < nb; i += 4)
      transpose_tile<ld>(X + i + j * ld, Y + j + i * ld);
  for (int j = 0; j < n; ++j)
    for (int i = nb; i < n; ++i) {
      Y[j + i * ld] = X[i + j * ld];
      Y[i + j * ld] = X[j + i * ld];
    }
}

/// The upper triangle of Y from its lower triangle: Y is exactly symmetric afterwards.
template <int n> ASVNAV_ALWAYS_INLINE void mirror_lower(double* Y) {
  constexpr int nb = n / 4 * 4;
  for (int j = 0; j < nb; j += 4) {
    for (int a = 0; a < 4; ++a) // the diagonal tile
      for (int b = a + 1; b < 4; ++b)
        Y[(j + a) + (j + b) * n] = Y[(j + b) + (j + a) * n];
    for (int i = j + 4; i < nb; i += 4)
      transpose_tile<n>(Y + i + j * n, Y + j + i * n);
  }
  for (int i = nb; i < n; ++i)
    for (int j = 0; j < i; ++j)
      Y[j + i * n] = Y[i + j * n];
}

/// y = sum_t val[t] X.col(col[t]) over the n entries of a column (X column-major with leading
/// dimension ldx), for exactly NT terms: a fixed trip count, so that the loop is unrolled over
/// the whole column.
template <int n, int NT, int ldx = n>
ASVNAV_ALWAYS_INLINE void combine_columns(double* __restrict y, const int* col, const double* val,
                                          const double* X) {
  constexpr int m = NT > 0 ? NT : 1;
  const double* x[m] = {};
  double v[m] = {};
  for (int t = 0; t < NT; ++t) {
    x[t] = X + static_cast<long>(col[t]) * ldx;
    v[t] = val[t];
  }
  for (int r = 0; r < n; ++r) {
    double s = NT > 0 ? v[0] * x[0][r] : 0.0;
    for (int t = 1; t < NT; ++t)
      s += v[t] * x[t][r];
    y[r] = s;
  }
}

namespace detail {
template <int n, int ldx, int... NT>
ASVNAV_ALWAYS_INLINE bool combine_columns_n(int nt, double* __restrict y, const int* col,
                                            const double* val, const double* X,
                                            std::integer_sequence<int, NT...>) {
  return ((nt == NT && (combine_columns<n, NT, ldx>(y, col, val, X), true)) || ...);
}
} // namespace detail

/// combine_columns for a run-time count nt of terms, 0 <= nt <= kMaxTerms (one instantiation
/// per count, inlined into the caller's SIMD clone). Returns false, with y untouched, when nt is
/// out of that range.
template <int n, int kMaxTerms, int ldx = n>
ASVNAV_ALWAYS_INLINE bool combine_columns(int nt, double* __restrict y, const int* col,
                                          const double* val, const double* X) {
  return detail::combine_columns_n<n, ldx>(nt, y, col, val, X,
                                           std::make_integer_sequence<int, kMaxTerms + 1>{});
}

} // namespace asvnav::core
