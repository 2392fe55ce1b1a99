// `envmap-conform judge`: readbacks produced anywhere (another API, another machine), in the
// CSV that `probe` prints, judged by the same oracle and tiers.
#pragma once

#include <CLI/CLI.hpp>

namespace envmap::cli {

void addJudgeCommand(CLI::App& app);

}  // namespace envmap::cli
