#include "analysis_support.h"

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "asvnav/core/error.h"
#include "asvnav/io/output.h"

namespace asvnav::app {

std::string python_dir() {
  if (const char* e = std::getenv("ASVNAV_PYTHON_DIR"); e && *e)
    return e;
  // An installed asvnav (cmake --install, the Debian package): PREFIX/bin/asvnav and
  // PREFIX/share/asvnav/python.
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed =
        exe.parent_path().parent_path() / "share" / "asvnav" / "python";
    if (std::filesystem::exists(installed / "plot_montecarlo.py", ec))
      return installed.string();
  }
  return ASVNAV_PYTHON_DIR; // the source tree's
}

namespace {
void append_quoted(std::string& out, const std::string& s) {
  out.push_back('\'');
  for (char c : s) {
    if (c == '\'') {
      out.append("'\\''");
    } else {
      out.push_back(c);
    }
  }
  out.push_back('\'');
}
} // namespace

bool run_figure_script(const std::string& script, const std::vector<std::string>& args) {
  const std::string path = python_dir() + "/" + script;
  if (!std::filesystem::exists("/usr/bin/python3") || !std::filesystem::exists(path)) {
    std::fprintf(stderr, "asvnav: warning: figures skipped (/usr/bin/python3 or %s missing)\n",
                 path.c_str());
    return false;
  }
  std::string cmd = "/usr/bin/python3 ";
  append_quoted(cmd, path);
  for (const auto& a : args) {
    cmd.push_back(' ');
    append_quoted(cmd, a);
  }
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::fprintf(stderr, "asvnav: warning: figure script %s failed (status %d)\n", script.c_str(),
                 rc);
    return false;
  }
  return true;
}

std::string num(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

void write_config_used(const std::string& dir, const std::string& command,
                       const std::vector<YamlEntry>& entries) {
  std::ostringstream o;
  o << "# Options used by `asvnav " << command << "`\n";
  for (const auto& e : entries) {
    o << e.key << ": ";
    if (e.quote) {
      o << '"';
      for (char c : e.value)
        o << (c == '"' || c == '\\' ? std::string("\\") + c : std::string(1, c));
      o << '"';
    } else {
      o << e.value;
    }
    o << "\n";
  }
  io::write_text(dir + "/config.used.yaml", o.str());
}

std::vector<std::size_t> parse_size_list(const std::string& text, const std::string& option) {
  std::vector<std::size_t> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t v = 0;
    const char* b = item.data();
    const char* e = item.data() + item.size();
    auto r = std::from_chars(b, e, v);
    if (item.empty() || r.ec != std::errc() || r.ptr != e || v == 0)
      throw UsageError(option + ": '" + item + "' is not a positive integer");
    out.push_back(v);
  }
  if (out.empty())
    throw UsageError(option + ": empty list");
  return out;
}

} // namespace asvnav::app
