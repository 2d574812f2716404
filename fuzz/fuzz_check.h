#pragma once
// The fuzz targets' assertion: a failed check aborts, which libFuzzer reports as a crash and
// keeps the input (assert() would vanish under NDEBUG).
#include <cstdlib>

namespace asvnav::fuzz {

inline void check(bool ok) {
  if (!ok)
    std::abort();
}

} // namespace asvnav::fuzz
