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
#include "envmap/huge_pages.hpp"
#include "exits.hpp"
#include "input.hpp"
#include "judge_command.hpp"
#include "map_command.hpp"
#include "oracle_command.hpp"
#include "probe_command.hpp"
#include "results.hpp"
#include "run_command.hpp"
#include "scene_command.hpp"

int main(int argc, char** argv) {
  envmap::preferHugePages(argv);  // its workers are forked from it: theirs too
  CLI::App app{"envmap-conform: environment-mapping conformance of GL and Vulkan drivers"};
  app.require_subcommand(1);
  envmap::cli::addOracleCommand(app);
  envmap::cli::addProbeCommand(app);
  envmap::cli::addBenchCommand(app);
  envmap::cli::addRunCommand(app);
  envmap::cli::addBaselineCommands(app);
  envmap::cli::addJudgeCommand(app);
  envmap::cli::addSceneCommand(app);
  envmap::cli::addMapCommand(app);
  app.set_version_flag("--version", std::string("envmap-conform ") + envmap::report::kSuiteVersion);
  std::vector<std::string> commands;
  for (const CLI::App* sub : app.get_subcommands({})) commands.push_back(sub->get_name());
  return envmap::cli::runMain(
      app, argc, argv, "", commands, [](const std::exception& e) -> std::optional<int> {
        if (dynamic_cast<const envmap::DriverError*>(&e)) {
          fmt::print(stderr, "envmap-conform: driver error: {}\n", e.what());
          return 1;
        }
        if (dynamic_cast<const envmap::report::DiskError*>(&e)) {  // full, read-only, ...
          fmt::print(stderr, "envmap-conform: disk error: {}\n", e.what());
          return 1;
        }
        if (dynamic_cast<const std::filesystem::filesystem_error*>(&e)) {  // a path not usable
          fmt::print(stderr, "envmap-conform: error: {}\n", e.what());
          return 2;
        }
        return std::nullopt;
      });
}
