#include "report/hostile.hpp"

#include <unistd.h>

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

// A small real results.json, made once, for the results-file mutations.
const json& results() {
  static const json r = [] {
    const fs::path out = dir() / "good";
    const test::CliRun run =
        runCli(fmt::format("run --driver gl-osmesa --no-methods --samples 4096 --filter "
                           "'lookup/texel-boundary-sweep' --filter 'random/lookup-64' --out '{}'",
                           out.string()));
    EXPECT_EQ(run.status, 0) << run.err;
    std::ifstream in(out / "results.json");
    return json::parse(in);
  }();
  return r;
}

// A small real scene study's results (one cube frame), made once, for the scene fields.
const fs::path& sceneRun() {
  static const fs::path out = [] {
    const fs::path o = dir() / "scene-good";
    const test::CliRun run = runCli(fmt::format(
        "scene --driver gl-osmesa --object cube --material mirror --sizes 8 --formats rgba8 "
        "--filters nearest --shading per-vertex --width 32 --height 32 --repeats 1 --out '{}'",
        o.string()));
    EXPECT_EQ(run.status, 0) << run.err;
    return o;
  }();
  return out;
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
