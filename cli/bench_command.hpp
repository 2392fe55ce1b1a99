// `envmap-conform bench`: driver, oracle and harness time, end-to-end verified samples per
// second and peak memory, per driver, probe and stage.
#pragma once

#include <CLI/CLI.hpp>

namespace envmap::cli {

void addBenchCommand(CLI::App& app);

}  // namespace envmap::cli
