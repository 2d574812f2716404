#pragma once
// Temp folders of the CLI tests, removed when the test program ends: their names carry the
// process id (parallel ctest runs), so no later run would reuse and clear them.
#include <filesystem>
#include <system_error>
#include <vector>

namespace asvnav::testing {

struct TmpDirs {
  std::vector<std::filesystem::path> dirs;
  ~TmpDirs() {
    for (const auto& d : dirs) {
      std::error_code ec;
      std::filesystem::remove_all(d, ec);
    }
  }
};

/// Registers a folder for removal at exit.
inline void remove_at_exit(const std::filesystem::path& d) {
  static TmpDirs t;
  t.dirs.push_back(d);
}

} // namespace asvnav::testing
