#pragma once
// Subcommands register themselves: each cli/<name>_command.cpp defines a static
// CommandRegistration, so adding a command needs no edit of main.cpp.
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace reconplan::cli {

/// Sets up the subcommand on `app` (already created with the name and description) and returns
/// the function that runs it after parsing; the function returns the process exit code.
using CommandSetup = std::function<std::function<int()>(CLI::App& subcommand)>;

struct CommandInfo {
  std::string name;
  std::string description;
  int order;  ///< position in --help
  CommandSetup setup;
};

std::vector<CommandInfo>& command_table();

struct CommandRegistration {
  CommandRegistration(std::string name, std::string description, int order, CommandSetup setup) {
    command_table().push_back({std::move(name), std::move(description), order, std::move(setup)});
  }
};

}  // namespace reconplan::cli
