#pragma once
// The one set of helpers of the CLI tests (tests/apps/): run the asvnav binary of this build
// (ASVNAV_BIN), temp folders removed when the test program ends, test data paths, and loading
// the JSON and CSV files the subcommands write.
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <system_error>
#include <unistd.h>
#include <vector>

namespace asvnav::testing {

/// Path of a file under tests/data/.
inline std::string data(const std::string& rel) {
  // Built by appending: GCC 12 warns (-Warray-bounds, a false positive) on the chained
  // operator+ of a short literal here once it is inlined into many tests.
  std::string s = ASVNAV_TEST_DATA_DIR;
  s.append("/").append(rel);
  return s;
}

/// Path of a file of the source tree (config/, python/, ...).
inline std::string source(const std::string& rel) {
  std::string s = ASVNAV_SOURCE_DIR;
  s.append("/").append(rel);
  return s;
}

/// Registers a folder for removal when the test program ends. The folders' names carry the
/// process id (parallel ctest runs), so no later run would reuse and clear them.
inline void remove_at_exit(const std::filesystem::path& d) {
  struct TmpDirs {
    std::vector<std::filesystem::path> dirs;
    ~TmpDirs() {
      for (const auto& d : dirs) {
        std::error_code ec;
        std::filesystem::remove_all(d, ec);
      }
    }
  };
  static TmpDirs t;
  t.dirs.push_back(d);
}

/// A fresh path in the temp area (per process), not created (for `--out` folders the command
/// makes), removed when the test program ends.
inline std::string tmp_path(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("asvnav_cli_test_" + std::to_string(getpid()) + "_" + name);
  std::filesystem::remove_all(p);
  remove_at_exit(p);
  return p.string();
}

/// A fresh, empty folder in the temp area (per process), removed when the test program ends.
inline std::string tmpdir(const std::string& name) {
  const std::string p = tmp_path(name);
  std::filesystem::create_directories(p);
  return p;
}

inline void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

struct RunResult {
  int rc = -1;     ///< exit status; -1 if the program did not exit normally
  std::string out; ///< standard output (empty when it went to a file)
  std::string err; ///< standard error
};

/// Runs `ENV asvnav ARGS` (ENV: e.g. "VAR=value", may be empty) and captures its standard
/// error, and its standard output unless `stdout_file` names a file to write it to.
inline RunResult run(const std::string& args, const std::string& stdout_file = "",
                     const std::string& env = "") {
  static int counter = 0;
  const std::string base =
      (std::filesystem::temp_directory_path() /
       ("asvnav_cli_test_run_" + std::to_string(getpid()) + "_" + std::to_string(counter++)))
          .string();
  const std::string outf = stdout_file.empty() ? base + ".out" : stdout_file;
  const std::string cmd =
      env + " '" + std::string(ASVNAV_BIN) + "' " + args + " >'" + outf + "' 2>'" + base + ".err'";
  const int st = std::system(cmd.c_str());
  RunResult r;
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.err = read_file(base + ".err");
  std::filesystem::remove(base + ".err");
  if (stdout_file.empty()) {
    r.out = read_file(outf);
    std::filesystem::remove(outf);
  }
  return r;
}

inline nlohmann::json load_json(const std::string& path) {
  std::ifstream f(path);
  return nlohmann::json::parse(f);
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
