#pragma once
// Hot numeric kernels in several variants, one per x86-64 level (x86-64-v4: AVX-512, whose
// masked loop tails suit the filter's 37-row columns; x86-64-v3: AVX2 and FMA; the baseline),
// picked at run time by core::simd_level(). The build itself stays baseline x86-64, so the
// binaries run on any x86-64 machine.
//
// ASVNAV_SIMD_VARIANTS is defined where the variants exist (GCC on x86-64 Linux, not in
// sanitizer builds): a kernel's body is then written once, as an always-inline template on its
// vector type, and compiled into a function per level with ASVNAV_TARGET_V4 / _V3, each with the
// vector type native to it (V8d, V4d; V2d for the baseline). A vector type wider than the
// target's registers is not split well by GCC: the AVX2 variant of the update kernels on V8d
// ran the 200 Hz step in 15 us against 3.3 us (docs/filter.md, Performance).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) &&       \
    !defined(__SANITIZE_ADDRESS__) && !defined(ASVNAV_NO_SIMD_VARIANTS)
#define ASVNAV_SIMD_VARIANTS 1
#define ASVNAV_TARGET_V4 __attribute__((target("arch=x86-64-v4")))
#define ASVNAV_TARGET_V3 __attribute__((target("arch=x86-64-v3")))
#endif
// For the inner loops of such a kernel: inlined into each variant, so compiled for its target.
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

/// The x86-64 levels of the kernels' variants (1 = the baseline, 3 = x86-64-v3, 4 = x86-64-v4).
enum class SimdLevel { kBaseline = 1, kV3 = 3, kV4 = 4 };
/// The level the kernels run at: the highest this CPU supports (kBaseline without
/// ASVNAV_SIMD_VARIANTS), or lower if the environment variable ASVNAV_SIMD_LEVEL (1, 3 or 4) says
/// so, to test or measure another variant on the same machine. Fixed at the first call.
SimdLevel simd_level();
/// The highest level this CPU and build support.
SimdLevel simd_level_supported();
/// For tests: sets the level (capped at simd_level_supported()) and returns the one set.
SimdLevel set_simd_level(SimdLevel level);

// Dense helpers for the kernels above, on n x n column-major matrices, to be inlined into a
// kernel (GCC and clang vector extensions).
#if defined(__GNUC__)
/// Two doubles: one SSE2 register (the baseline variant's vector).
using V2d = double __attribute__((vector_size(16)));
/// Four doubles: one AVX2 register (the x86-64-v3 variant's vector; the transposes' tiles).
using V4d = double __attribute__((vector_size(32)));
/// Eight doubles: one AVX-512 register (the x86-64-v4 variant's vector). Not passed by value
/// across calls.
using V8d = double __attribute__((vector_size(64)));

/// out(j..j+3, i..i+3) = in(i..i+3, j..j+3)^T for the 4 x 4 tiles at in and out (leading
/// dimension n), in registers: with V = V4d in two shuffle stages, with V = V2d (for the
/// baseline, whose SSE2 registers hold 2 doubles: GCC lowered the 4-double shuffles through
/// memory there) as four 2 x 2 tiles.
template <int n, class V = V4d>
ASVNAV_ALWAYS_INLINE void transpose_tile(const double* in, double* out) {
  if constexpr (sizeof(V) == sizeof(V2d)) {
    for (int b = 0; b < 4; b += 2)
      for (int a = 0; a < 4; a += 2) {
        V2d c0, c1; // rows a, a+1 of columns b and b+1
        std::memcpy(&c0, in + a + b * n, sizeof(V2d));
        std::memcpy(&c1, in + a + (b + 1) * n, sizeof(V2d));
        const V2d r0 = __builtin_shufflevector(c0, c1, 0, 2);
        const V2d r1 = __builtin_shufflevector(c0, c1, 1, 3);
        std::memcpy(out + b + a * n, &r0, sizeof(V2d));
        std::memcpy(out + b + (a + 1) * n, &r1, sizeof(V2d));
      }
    return;
  }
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
template <int n, class V = void> inline void transpose_tile(const double* in, double* out) {
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      out[j + i * n] = in[i + j * n];
}
#endif

/// Y = X^T for n x n X and Y with leading dimensions ld (Y must not be X); V as for
/// transpose_tile.
#if defined(__GNUC__)
template <int n, int ld = n, class V = V4d>
#else
template <int n, int ld = n, class V = void>
#endif
ASVNAV_ALWAYS_INLINE void transpose(const double* X, double* __restrict Y) {
  constexpr int nb = n / 4 * 4;
  for (int j = 0; j < nb; j += 4)
    for (int i = 0; i < nb; i += 4)
      transpose_tile<ld, V>(X + i + j * ld, Y + j + i * ld);
  for (int j = 0; j < n; ++j)
    for (int i = nb; i < n; ++i) {
      Y[j + i * ld] = X[i + j * ld];
      Y[i + j * ld] = X[j + i * ld];
    }
}

/// The upper triangle of Y from its lower triangle: Y is exactly symmetric afterwards. V as for
/// transpose_tile.
#if defined(__GNUC__)
template <int n, class V = V4d>
#else
template <int n, class V = void>
#endif
ASVNAV_ALWAYS_INLINE void mirror_lower(double* Y) {
  constexpr int nb = n / 4 * 4;
  for (int j = 0; j < nb; j += 4) {
    for (int a = 0; a < 4; ++a) // the diagonal tile
      for (int b = a + 1; b < 4; ++b)
        Y[(j + a) + (j + b) * n] = Y[(j + b) + (j + a) * n];
    for (int i = j + 4; i < nb; i += 4)
      transpose_tile<n, V>(Y + i + j * n, Y + j + i * n);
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
