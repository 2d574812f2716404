// asvnav command-line entry point. Exit codes: 0 success, 2 usage or configuration error,
// 1 runtime failure (DESIGN.md, "Errors").
#include <algorithm>
#include <cstdio>
#include <map>

#include "asvnav/core/error.h"
#include "command.h"

namespace asvnav::app {
std::vector<Command>& registry() {
  static std::vector<Command> r;
  return r;
}
} // namespace asvnav::app

int main(int argc, char** argv) {
  using namespace asvnav;
  CLI::App app{"asvnav: state estimation for an autonomous survey vessel"};
  app.set_version_flag("--version", std::string("asvnav ") + ASVNAV_VERSION);
  app.require_subcommand(1);
  auto& cmds = app::registry();
  std::sort(cmds.begin(), cmds.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  std::map<CLI::App*, std::function<int()>> actions;
  for (auto& c : cmds) {
    CLI::App* sub = app.add_subcommand(c.name, c.help);
    actions[sub] = c.setup(*sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (auto& [sub, action] : actions)
      if (sub->parsed())
        return action();
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "asvnav: configuration error: %s\n", e.what());
    return 2;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "asvnav: usage error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "asvnav: error: %s\n", e.what());
    return 1;
  }
  return 2;
}
