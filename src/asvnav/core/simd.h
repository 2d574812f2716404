#pragma once
// ASVNAV_SIMD_CLONES: compile a hot numeric kernel twice, for x86-64-v3 (AVX2, FMA) and for
// the baseline, and pick one at load time by the CPU (GCC function multi-versioning). The
// build itself stays baseline x86-64, so the binaries run on any x86-64 machine. Only for
// kernels on raw arrays: Eigen's own packets are fixed at compile time.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) &&       \
    !defined(__SANITIZE_ADDRESS__) && !defined(ASVNAV_NO_SIMD_CLONES)
#define ASVNAV_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define ASVNAV_SIMD_CLONES
#endif
// For the inner loops of such a kernel: inlined into each clone, so compiled for its target.
#if defined(__GNUC__)
#define ASVNAV_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define ASVNAV_ALWAYS_INLINE inline
#endif
