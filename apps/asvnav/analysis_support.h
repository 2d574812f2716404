#pragma once
// Helpers shared by the analysis subcommands (allan, whiteness, gnss-static, incl-bias, sysid,
// thrust-table): figure scripts, config.used.yaml, option parsing.
#include <string>
#include <utility>
#include <vector>

namespace asvnav::app {

/// Folder of the matplotlib scripts: $ASVNAV_PYTHON_DIR, else PREFIX/share/asvnav/python of
/// an installed asvnav, else the source tree's python/.
std::string python_dir();

/// Runs `/usr/bin/python3 <python_dir>/<script> args...`. Figures are an extra: if the
/// interpreter or matplotlib is missing, prints one warning on stderr and returns false.
bool run_figure_script(const std::string& script, const std::vector<std::string>& args);

/// Writes DIR/config.used.yaml from (key, value) pairs; values are written verbatim
/// (numbers) or quoted (strings, when `quote` is true).
struct YamlEntry {
  std::string key;
  std::string value;
  bool quote = false;
};
void write_config_used(const std::string& dir, const std::string& command,
                       const std::vector<YamlEntry>& entries);

/// Shortest round-trip decimal text of a double (for YAML and messages).
std::string num(double v);

/// Parses "1,5,10" into positive integers; throws UsageError naming `option`.
std::vector<std::size_t> parse_size_list(const std::string& text, const std::string& option);

} // namespace asvnav::app
