// `asvnav version`: prints the software version (also written into recording manifests).
#include <cstdio>

#include "command.h"

namespace asvnav::app::version_command {
namespace {
asvnav::app::Registrar reg("version", "Print the asvnav version", [](CLI::App&) {
  return [] {
    std::printf("asvnav %s\n", ASVNAV_VERSION);
    return 0;
  };
});
} // namespace
} // namespace asvnav::app::version_command
