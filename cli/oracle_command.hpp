// `envmap-conform oracle {lookup,reflect,refract}`: what the spec says for given inputs.
#pragma once

#include <CLI/CLI.hpp>

namespace envmap::cli {

void addOracleCommand(CLI::App& app);

}  // namespace envmap::cli
