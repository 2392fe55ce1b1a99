// envmap-conform: the suite's command line.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <CLI/CLI.hpp>

#include "baseline_command.hpp"
#include "bench_command.hpp"
#include "envmap/driver.hpp"
#include "exits.hpp"
#include "input.hpp"
#include "judge_command.hpp"
#include "oracle_command.hpp"
#include "probe_command.hpp"
#include "results.hpp"
#include "run_command.hpp"
#include "scene_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"envmap-conform: environment-mapping conformance of GL and Vulkan drivers"};
  app.require_subcommand(1);
  envmap::cli::addOracleCommand(app);
  envmap::cli::addProbeCommand(app);
  envmap::cli::addBenchCommand(app);
  envmap::cli::addRunCommand(app);
  envmap::cli::addBaselineCommands(app);
  envmap::cli::addJudgeCommand(app);
  envmap::cli::addSceneCommand(app);
  app.set_version_flag("--version", std::string("envmap-conform ") + envmap::report::kSuiteVersion);
  // No command, or one that is not a command: say so and list them (exit 2).
  std::vector<std::string> commands;
  for (const CLI::App* sub : app.get_subcommands({})) commands.push_back(sub->get_name());
  const std::string first = argc > 1 ? argv[1] : "";
  if (argc == 1 ||
      (first[0] != '-' && std::find(commands.begin(), commands.end(), first) == commands.end())) {
    fmt::print(stderr, "envmap-conform: error: {}; the commands: {} (--help for each)\n",
               argc == 1 ? std::string("a command is required")
                         : fmt::format("'{}' is not a command", first.substr(0, 40)),
               fmt::join(commands, ", "));
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "envmap-conform: error: {}\n", e.what());
    return 2;
  } catch (const envmap::cli::InputError& e) {
    fmt::print(stderr, "envmap-conform: error: {}\n", e.what());
    return 2;
  } catch (const envmap::cli::RunFailed& e) {
    return e.status;
  } catch (const envmap::cli::NotSupported& e) {
    fmt::print(stderr, "envmap-conform: not supported: {}\n", e.what());
    return envmap::cli::kNotSupported;
  } catch (const envmap::DriverError& e) {
    fmt::print(stderr, "envmap-conform: driver error: {}\n", e.what());
    return 1;
  } catch (const envmap::cli::RecordRefused& e) {
    fmt::print(stderr, "envmap-conform: error: {}\n", e.what());
    return 1;
  } catch (const envmap::report::DiskError& e) {  // full, read-only, not permitted
    fmt::print(stderr, "envmap-conform: disk error: {}\n", e.what());
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {  // a path given that cannot be used
    fmt::print(stderr, "envmap-conform: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {  // never an abort: a one-line error
    fmt::print(stderr, "envmap-conform: internal error: {}\n", e.what());
    return 1;
  }
  return 0;
}
