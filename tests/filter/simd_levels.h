#pragma once
// Runs a test body once per SIMD level of the kernels' variants that this machine supports
// (core/simd.h), so that the AVX2 and baseline variants are checked on an AVX-512 machine too.
#include <gtest/gtest.h>

#include "asvnav/core/simd.h"

namespace asvnav::filter::test {

template <class Body> void for_each_simd_level(Body body) {
  const core::SimdLevel was = core::simd_level();
  for (core::SimdLevel l :
       {core::SimdLevel::kBaseline, core::SimdLevel::kV3, core::SimdLevel::kV4}) {
    if (static_cast<int>(l) > static_cast<int>(core::simd_level_supported()))
      continue;
    ASSERT_EQ(core::set_simd_level(l), l);
    SCOPED_TRACE("SIMD level " + std::to_string(static_cast<int>(l)));
    body();
  }
  core::set_simd_level(was);
}

} // namespace asvnav::filter::test
