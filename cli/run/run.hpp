// The main job, `envmap-conform run`, in parts: the plan (what runs where: plan.hpp), the
// worker (one driver in a child process: worker.hpp), the typed events between them
// (protocol.hpp), and the supervisor (supervisor.cpp), which starts a worker per driver,
// records what comes back, survives a crash or a hang (recorded as crash or timeout, never the
// run), and writes the outputs. The command line is run_command.cpp.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scene_study.hpp"

namespace envmap::cli {

struct Options {
  std::vector<std::string> drivers, filters, stages = {"fragment", "compute"};
  std::string device, out = "out", shard = "0/1", goldens;  // goldens: empty, found (findGoldens)
  size_t samples = size_t(1) << 18, methodSamples = size_t(1) << 18;
  bool methods = true, scenes = true, reverse = false, list = false;
  std::string rerunFailures;  // a results.json whose failures are the filters
  std::string sceneBudget = kDefaultBudget;
  std::string sceneMap, sceneMapLayout;  // a user's map for the scene (scene --map's)
  int methodRepeats = 3, timeout = 300;
  size_t fraction = 0, fractionStart = 1;  // deqp-runner's --fraction, --fraction-start
  uint64_t seed = 1;
};

// The run itself: 0 when nothing failed it, 1 when something did or it was interrupted,
// kNotSupported when a requested driver is unavailable (exits.hpp).
int runAll(const Options& opt);

}  // namespace envmap::cli
