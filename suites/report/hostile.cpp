#include "report/hostile.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "cli_run.hpp"

namespace envmap::test {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path& dir() {
  static const fs::path d = [] {
    const fs::path p = fs::path(testing::TempDir()) / fmt::format("envmap_hostile_{}", getpid());
    fs::remove_all(p);
    fs::create_directories(p / "goldens");
    std::ofstream(p / "file") << "a file";
    return p;
  }();
  return d;
}

// Where the seeds lie: $ENVMAP_HOSTILE_SEEDS, which ctest's fixture HostileSeeds fills once
// for every test process, or this process's own folder when the program is run alone.
fs::path seedsDir() {
  const char* shared = std::getenv("ENVMAP_HOSTILE_SEEDS");
  return shared != nullptr && *shared != '\0' ? fs::path(shared) : dir();
}

// A small real run (results.json) and a small real scene study (one cube frame) into `under`.
void makeSeeds(const fs::path& under) {
  const test::CliRun run =
      runCli(fmt::format("run --driver gl-osmesa --no-methods --samples 4096 --filter "
                         "'lookup/texel-boundary-sweep' --filter 'random/lookup-64' --out '{}'",
                         (under / "good").string()));
  ASSERT_EQ(run.status, 0) << run.err;
  const test::CliRun scene = runCli(fmt::format(
      "scene --driver gl-osmesa --object cube --material mirror --sizes 8 --formats rgba8 "
      "--filters nearest --shading per-vertex --width 32 --height 32 --repeats 1 --out '{}'",
      (under / "scene-good").string()));
  ASSERT_EQ(scene.status, 0) << scene.err;
}

// The seeds' folder, made here first where the fixture has not made it (a process of its own).
const fs::path& seeds() {
  static const fs::path at = [] {
    const fs::path s = seedsDir();
    if (!fs::exists(s / "good" / "results.json") || !fs::exists(s / "scene-good" / "results.json"))
      makeSeeds(s);
    return s;
  }();
  return at;
}

const json& results() {
  static const json r = test::readJson(seeds() / "good" / "results.json");
  return r;
}

fs::path sceneRun() {
  return seeds() / "scene-good";
}

std::string writeJson(const std::string& name, json r, const std::function<void(json&)>& change) {
  change(r);
  const fs::path file = dir() / (name + ".json");
  std::ofstream(file) << r.dump();
  return file.string();
}

std::string writeResults(const std::string& name, const std::function<void(json&)>& change) {
  return writeJson(name, results(), change);
}

std::string writeSceneResults(const std::string& name, const std::function<void(json&)>& change) {
  return writeJson(name, test::readJson(sceneRun() / "results.json"), change);
}

std::string compareWithAltered(const std::string& name, const std::function<void(json&)>& change) {
  const std::string baseline =
      writeJson(name, test::readJson(fs::path(ENVMAP_GOLDENS) / "gl-osmesa.json"), change);
  return fmt::format("compare --baseline '{}' {}", baseline,
                     writeResults(name + "-run", [](json&) {}));
}

std::string quoted(const fs::path& p) {
  return fmt::format("'{}'", p.string());
}

}  // namespace envmap::test
