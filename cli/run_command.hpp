// `envmap-conform run`: the main job.
#pragma once

#include <stdexcept>

#include <CLI/CLI.hpp>

namespace envmap::cli {

// A run that finished with unexpected failures (or was interrupted): exit status 1.
struct RunFailed : std::runtime_error {
  explicit RunFailed(int status) : std::runtime_error("run failed"), status(status) {}
  int status;
};

void addRunCommand(CLI::App& app);

}  // namespace envmap::cli
