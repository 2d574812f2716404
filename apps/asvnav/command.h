#pragma once
// Subcommand registry: each apps/asvnav/<name>.cpp registers itself with a static Registrar,
// so adding a subcommand needs no edit elsewhere.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace asvnav::app {

/// Sets up options on `sub` and returns the action to run after parsing (returns exit code).
using CommandSetup = std::function<std::function<int()>(CLI::App& sub)>;

struct Command {
  std::string name;
  std::string help;
  CommandSetup setup;
};

std::vector<Command>& registry();

struct Registrar {
  Registrar(std::string name, std::string help, CommandSetup setup) {
    registry().push_back({std::move(name), std::move(help), std::move(setup)});
  }
};

} // namespace asvnav::app
