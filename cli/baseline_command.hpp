// `envmap-conform baseline record`, `compare` and `merge`: goldens, what changed, and shards
// put back together (report/compare.hpp, report/results.hpp).
#pragma once

#include <CLI/CLI.hpp>

namespace envmap::cli {

void addBaselineCommands(CLI::App& app);

}  // namespace envmap::cli
