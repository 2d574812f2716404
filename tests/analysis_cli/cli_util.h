#pragma once
// Helpers for running the asvnav binary from the analysis CLI tests.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "../tmp_dirs.h"

namespace asvnav::testing {

struct RunResult {
  int rc = -1;
  std::string err;
};

inline std::string data(const std::string& rel) {
  // Built by appending: GCC 12 warns (-Warray-bounds, a false positive) on the chained
  // operator+ of a short literal here once it is inlined into many tests.
  std::string s = ASVNAV_TEST_DATA_DIR;
  s.append("/").append(rel);
  return s;
}

/// A fresh folder in the temp area (per process, so parallel ctest runs do not collide).
inline std::string tmpdir(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("asvnav_cli_test_" + std::to_string(getpid()) + "_" + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  remove_at_exit(p);
  return p.string();
}

inline void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

/// Runs `asvnav ARGS`, capturing stderr; stdout is discarded.
inline RunResult run(const std::string& args) {
  static int counter = 0;
  const std::string errf = std::filesystem::temp_directory_path() /
                           ("asvnav_cli_test_stderr_" + std::to_string(getpid()) + "_" +
                            std::to_string(counter++) + ".txt");
  const std::string cmd = std::string(ASVNAV_BIN) + " " + args + " >/dev/null 2>" + errf;
  const int st = std::system(cmd.c_str());
  RunResult r;
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream f(errf);
  std::stringstream ss;
  ss << f.rdbuf();
  r.err = ss.str();
  std::filesystem::remove(errf);
  return r;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

inline Csv read_csv(const std::string& path) {
  Csv c;
  std::ifstream f(path);
  std::string line;
  bool first = true;
  while (std::getline(f, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ','))
      cells.push_back(cell);
    if (first) {
      c.header = cells;
      first = false;
    } else {
      c.rows.push_back(cells);
    }
  }
  return c;
}

} // namespace asvnav::testing
