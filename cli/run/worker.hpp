// The worker: one driver in a child process of its own, so a crash or a hang in the driver
// costs the item it happened in, never the run. It runs a driver's items in order and tells the
// supervisor what happened, one event a line (protocol.hpp).
//
// Test hooks, for the suite's own tests of crash, hang and flake handling; each names a glob
// over test ids. They act in the worker, never silently: a hook leaves a note on the result.
//   ENVMAP_INJECT_CRASH  the worker raises SIGSEGV when it starts a matching item
//   ENVMAP_INJECT_HANG   the worker stops responding there
//   ENVMAP_INJECT_FAIL   a matching case's verdict is forced to fail, every run
//   ENVMAP_INJECT_FLAKE  a matching case's first run is forced to fail, its rerun not
#pragma once

#include <vector>

#include "expectations.hpp"
#include "plan.hpp"
#include "run.hpp"

namespace envmap::cli {

// Starts plan.drivers[d] and runs plan.work[d] from item `from` on, but those `skip` marks,
// writing the events to `fd`. Returns when done; exits the process when the supervisor is gone.
void runWorker(int fd, const Options& opt, const Plan& plan, size_t d, size_t from,
               const std::vector<bool>& skip, const Expectations& expect);

// In a child: it is killed when its parent dies, however it dies.
void dieWithParent();

}  // namespace envmap::cli
