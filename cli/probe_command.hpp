// `envmap-conform probe`: ask a driver what it returns for given inputs.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "envmap/probe.hpp"

namespace envmap::cli {

// Exit status when the driver or the probe is not supported here (bad usage is 2).
constexpr int kNotSupported = 3;

struct NotSupported : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void addProbeCommand(CLI::App& app);

}  // namespace envmap::cli
