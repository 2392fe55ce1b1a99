// `envmap-conform probe`: ask a driver what it returns for given inputs.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "envmap/probe.hpp"

namespace envmap::cli {

void addProbeCommand(CLI::App& app);

}  // namespace envmap::cli
