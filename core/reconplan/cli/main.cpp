// reconplan: the command-line entry point. Each subcommand lives in its own *_command.cpp.
#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <ios>
#include <iostream>
#include <filesystem>
#include <memory>
#include <new>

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
// Exit codes: 0 success, 1 a failure (disk full, device error, an interrupted run: 130/143),
// 2 a usage or input error the user can fix (bad option, config, input file, plugin), 3 an
// internal error (a bug). A crash shows as a signal, never as one of these.
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;
constexpr int kExitInternal = 3;

int exit_code_of(const reconplan::Error& e) {
  using namespace reconplan;
  if (const auto* interrupted = dynamic_cast<const Interrupted*>(&e)) return interrupted->exit_code();
  const bool users_to_fix = dynamic_cast<const ConfigError*>(&e) || dynamic_cast<const InputError*>(&e) ||
                            dynamic_cast<const PluginError*>(&e);
  return users_to_fix ? kExitUsage : kExitFailure;
}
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
    const int code = app.exit(e);  // prints the help or the usage error
    return code == 0 ? 0 : kExitUsage;
  }
  spdlog::set_level(verbose ? spdlog::level::debug : quiet ? spdlog::level::warn : spdlog::level::info);
  Termination::install_signal_handlers();

  try {
    for (auto& [sub, run] : runners) {
      if (sub->parsed()) {
        const int code = run();
        // A command without safe points of its own (bench, render) ran to its end on results a
        // Ctrl-C may have cut short: it reports the interruption instead of success.
        Termination::throw_if_cancelled("before the command finished; its results are incomplete");
        return code;
      }
    }
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    return exit_code_of(e);
  } catch (const std::bad_alloc&) {
    spdlog::error("out of memory: the input or the configured problem is too large for this machine "
                  "(reduce sampling or initial_views counts, or crop the input)");
    return kExitFailure;
  } catch (const std::ios_base::failure& e) {
    // A stream read the checks before it did not foresee (a directory or device given as a file).
    spdlog::error("read error: {} (is an input path a directory or an unreadable file?)", e.what());
    return kExitUsage;
  } catch (const std::filesystem::filesystem_error& e) {
    // Paths the checks before a write did not foresee (a race, a full or read-only disk).
    spdlog::error("file system error: {}", e.what());
    return kExitFailure;
  } catch (const std::exception& e) {
    spdlog::error("internal error: {} (please report this with the command line)", e.what());
    return kExitInternal;
  } catch (...) {
    spdlog::error("internal error: an unknown exception (please report this with the command line)");
    return kExitInternal;
  }
  return 0;
}
