// `envmap-conform run`: the main job's command line (the run itself: run/run.hpp).
#pragma once

#include <CLI/CLI.hpp>

namespace envmap::cli {

void addRunCommand(CLI::App& app);

}  // namespace envmap::cli
