// reconplan: the command-line entry point. Each subcommand lives in its own *_command.cpp.
#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <memory>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "reconplan/cli/command.h"
#include "reconplan/util/error.h"
#include "reconplan/util/termination.h"
#include "reconplan/version.h"

namespace reconplan::cli {
std::vector<CommandInfo>& command_table() {
  static std::vector<CommandInfo> table;
  return table;
}
}  // namespace reconplan::cli

namespace {
void on_interrupt(int) { reconplan::Termination::request_cancel(); }
}  // namespace

int main(int argc, char** argv) {
  using namespace reconplan;
  auto logger = spdlog::stderr_color_mt("reconplan");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%H:%M:%S] [%^%l%$] %v");

  CLI::App app{"reconplan: drone photo-flight planning for image-based 3D reconstruction of cities "
               "(Smith et al. 2018)"};
  app.set_version_flag("--version", std::string("reconplan ") + kVersion);
  app.require_subcommand(1);
  bool verbose = false, quiet = false;
  app.add_flag("-v,--verbose", verbose, "Debug logging");
  app.add_flag("-q,--quiet", quiet, "Warnings and errors only");

  auto& table = cli::command_table();
  std::sort(table.begin(), table.end(), [](const auto& a, const auto& b) { return a.order < b.order; });
  std::vector<std::pair<CLI::App*, std::function<int()>>> runners;
  for (auto& command : table) {
    CLI::App* sub = app.add_subcommand(command.name, command.description);
    sub->fallthrough();  // -v / -q work after the subcommand too (`reconplan plan -q`)
    runners.emplace_back(sub, command.setup(*sub));
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  spdlog::set_level(verbose ? spdlog::level::debug : quiet ? spdlog::level::warn : spdlog::level::info);
  std::signal(SIGINT, on_interrupt);

  try {
    for (auto& [sub, run] : runners) {
      if (sub->parsed()) return run();
    }
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    return 1;
  } catch (const std::exception& e) {
    spdlog::error("internal error: {} (please report this with the command line)", e.what());
    return 3;
  }
  return 0;
}
