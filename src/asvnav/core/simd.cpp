#include "asvnav/core/simd.h"

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <string>

#include "asvnav/core/error.h"

namespace asvnav::core {

namespace {

SimdLevel detect() {
#if defined(ASVNAV_SIMD_VARIANTS)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v4"))
    return SimdLevel::kV4;
  if (__builtin_cpu_supports("x86-64-v3"))
    return SimdLevel::kV3;
#endif
  return SimdLevel::kBaseline;
}

SimdLevel cap(SimdLevel level) {
  return static_cast<int>(level) < static_cast<int>(simd_level_supported())
             ? level
             : simd_level_supported();
}

SimdLevel from_environment() {
  const char* e = std::getenv("ASVNAV_SIMD_LEVEL");
  if (e == nullptr)
    return simd_level_supported();
  if (std::strcmp(e, "1") == 0)
    return SimdLevel::kBaseline;
  if (std::strcmp(e, "3") == 0)
    return cap(SimdLevel::kV3);
  if (std::strcmp(e, "4") == 0)
    return simd_level_supported();
  throw ConfigError("ASVNAV_SIMD_LEVEL must be 1, 3 or 4, not '" + std::string(e) + "'");
}

std::atomic<SimdLevel>& current() {
  static std::atomic<SimdLevel> level{from_environment()};
  return level;
}

} // namespace

SimdLevel simd_level_supported() {
  static const SimdLevel level = detect();
  return level;
}

SimdLevel simd_level() {
  return current().load(std::memory_order_relaxed);
}

SimdLevel set_simd_level(SimdLevel level) {
  const SimdLevel l = cap(level);
  current().store(l, std::memory_order_relaxed);
  return l;
}

} // namespace asvnav::core
