#pragma once
// Time stamps: samples and recordings carry int64 nanoseconds (DESIGN.md, "Time").
#include <cmath>
#include <cstdint>
#include <ctime>

namespace asvnav {

using TimeNs = std::int64_t;

inline constexpr TimeNs kNsPerS = 1'000'000'000;

constexpr double ns_to_s(TimeNs t_ns) {
  return static_cast<double>(t_ns) * 1e-9;
}
inline TimeNs s_to_ns(double t_s) {
  return static_cast<TimeNs>(std::llround(t_s * 1e9));
}

/// CPU time consumed so far by the calling thread [s].
inline double thread_cpu_time_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

} // namespace asvnav
