// `envmap-conform run`: the main job. Each driver runs in a worker process of its own, so a
// crash or a hang costs one case (recorded as crash or timeout), never the run.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "scene_command.hpp"

namespace envmap::cli {

struct Options {
  std::vector<std::string> drivers, filters, stages = {"fragment", "compute"};
  std::string device, out = "out", shard = "0/1", goldens;  // goldens: empty, found (findGoldens)
  size_t samples = size_t(1) << 18, methodSamples = size_t(1) << 18;
  bool methods = true, scenes = true, reverse = false, list = false;
  std::string rerunFailures;  // a results.json whose failures are the filters
  std::string sceneBudget = kDefaultBudget;
  int methodRepeats = 3, timeout = 300;
  size_t fraction = 0, fractionStart = 1;  // deqp-runner's --fraction, --fraction-start
  uint64_t seed = 1;
};

// A run that finished with failures that fail it (expectations.hpp), or was interrupted.
struct RunFailed : std::runtime_error {
  explicit RunFailed(int status) : std::runtime_error("run failed"), status(status) {}
  int status;
};

// A command that refuses to go on with what it was given, for a reason that is not bad usage
// (exit 1): e.g. recording a baseline from a run that did not complete.
struct RecordRefused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The run itself: 0 when nothing failed it, else 1.
int runAll(const Options& opt);

void addRunCommand(CLI::App& app);

}  // namespace envmap::cli
