#include "run_command.hpp"

#include <memory>

#include <fmt/format.h>

#include "exits.hpp"
#include "options.hpp"
#include "run.hpp"
#include "scene_study.hpp"

namespace envmap::cli {

void addRunCommand(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "run",
      "the conformance run: every case on every available driver; writes results.json, "
      "junit.xml and report.html");
  sub->add_option("--driver", opt->drivers,
                  driverHelp("drivers (default: every one offered here; a bare backend takes "
                             "one device, see --device)"))
      ->check(driverNameCheck());
  sub->add_option("--device", opt->device,
                  "with --driver vulkan: the device named so (e.g. swiftshader) or whose name "
                  "contains this");
  sub->add_option("--filter", opt->filters,
                  "globs over item names ('lookup/*', 'methods/reflect/*', 'scene/seed') or full "
                  "names as --list, results and junit print them "
                  "('vulkan.lavapipe.lookup.corners.fragment'); a scene frame's name selects the "
                  "whole scene study (default: all)");
  sub->add_flag("--list", opt->list,
                "print the full name of every item the run would run (after --filter, --stage, "
                "--shard), one a line, and exit");
  sub->add_option("--rerun-failures", opt->rerunFailures,
                  "run again the items that failed in this results.json (with any --filter)")
      ->check(CLI::ExistingFile);
  sub->add_option("--stage", opt->stages, "stages (default: both)")
      ->check(CLI::IsMember(stageNames()));
  sub->add_option("--samples", opt->samples, "samples per random case")
      ->check(wholeIn(1, uint64_t(1) << 32))
      ->capture_default_str();
  sub->add_flag("!--no-methods", opt->methods, "skip the method measurements");
  sub->add_flag("!--no-scenes", opt->scenes, "skip the seed's scene (scene/seed)");
  sub->add_option("--scene-budget", opt->sceneBudget,
                  "the scene's error budget: p50|p99|p99.9|max<=LIMIT deg|texel|de (de: "
                  "CIEDE2000, with --scene-map)")
      ->capture_default_str();
  addMapOptions(sub, "--scene-map", opt->sceneMap, opt->sceneMapLayout);
  sub->add_option("--method-samples", opt->methodSamples, "samples per method measurement")
      ->check(wholeIn(1024, uint64_t(1) << 28))
      ->capture_default_str();
  sub->add_option("--method-repeats", opt->methodRepeats, "timed runs per method (the median)")
      ->check(wholeIn(1, 100))
      ->capture_default_str();
  sub->add_option("--seed", opt->seed, "seed of the random cases")
      ->check(wholeIn(0, UINT64_MAX))
      ->capture_default_str();
  sub->add_flag("--reverse", opt->reverse,
                "run each driver's items in reverse order (verdicts must not change)");
  sub->add_option("--out", opt->out, "output folder")->capture_default_str();
  sub->add_option("--shard", opt->shard, "I/N: run every N-th item from the I-th (0-based)")
      ->capture_default_str();
  sub->add_option("--fraction", opt->fraction,
                  "N: run every N-th item, as deqp-runner's --fraction (with --fraction-start)")
      ->check(wholeIn(1, 1u << 20));
  sub->add_option("--fraction-start", opt->fractionStart,
                  "K: with --fraction, start at the K-th item (counted from 1)")
      ->check(wholeIn(1, 1u << 20));
  sub->add_option("--goldens", opt->goldens,
                  "folder of <driver>-expected.txt (or -fails.txt), -flakes.txt and -skips.txt "
                  "(default: the goldens/ of the program's source tree)");
  sub->add_option("--timeout", opt->timeout, "seconds an item may take before its worker is killed")
      ->check(wholeIn(1, 86400))
      ->capture_default_str();
  sub->callback([opt] {
    const int status = runAll(*opt);
    if (status != 0) throw RunFailed(status);
  });
}

}  // namespace envmap::cli
