// Verdicts that hold on any implementation: the same alone, in the full run and in reverse
// order; a driver that cannot start is not a pass; a report renders whatever the results hold,
// and a run whose report cannot be rendered still finishes with its own status.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"

namespace envmap {
namespace {

namespace fs = std::filesystem;
using test::readJson;
using test::runCli;

fs::path fresh(const std::string& name) {
  return test::freshDir("trust_" + name);
}

// id -> "status digest" of every case that ran.
std::map<std::string, std::string> verdicts(const fs::path& results) {
  std::map<std::string, std::string> out;
  const nlohmann::json all = readJson(results);
  for (const auto& c : all.at("cases"))
    if (c.at("status") != "skipped")
      out[c.at("id")] = c.at("status").get<std::string>() + " " + c.at("digest").get<std::string>();
  return out;
}

// The Vulkan drivers to check: lavapipe, and SwiftShader where it is offered (its compute-stage
// LINEAR edges depend on a draw having sampled the image: shared images would hide that).
std::string vulkanDrivers() {
  std::string drivers = "--driver vulkan/lavapipe";
  if (runCli("probe --driver vulkan/swiftshader --probe lookup -", "0 0 1\n").status == 0)
    drivers += " --driver vulkan/swiftshader";
  return drivers;
}

TEST(Isolation, AloneInTheFullRunAndReversedTheVerdictsAgree) {
  const fs::path dir = fresh("order");
  const std::string drivers = vulkanDrivers() + " --driver gl-osmesa";
  const std::string cases =
      "--no-methods --samples 4096 --filter 'linear/seamless-*' --filter 'linear-corners/*' "
      "--filter 'lookup/corners' --filter 'random/lookup-64'";
  for (const char* order : {"", "--reverse"}) {
    const test::CliRun r =
        runCli(fmt::format("run {} {} {} --goldens '{}' --out '{}'", drivers, cases, order,
                           ENVMAP_GOLDENS, (dir / (*order ? "reversed" : "full")).string()));
    ASSERT_EQ(r.status, 0) << r.out << r.err;
  }
  const auto full = verdicts(dir / "full/results.json");
  EXPECT_EQ(full, verdicts(dir / "reversed/results.json"));
  // Compute first and alone, with no draw before it.
  for (const char* one : {"linear/seamless-random", "linear-corners/exact-corners-edges"}) {
    const fs::path alone = dir / "alone";
    const test::CliRun r =
        runCli(fmt::format("run {} --no-methods --filter '{}' --stage compute --goldens '{}' "
                           "--out '{}'",
                           drivers, one, ENVMAP_GOLDENS, alone.string()));
    ASSERT_EQ(r.status, 0) << r.out << r.err;
    for (const auto& [id, verdict] : verdicts(alone / "results.json")) {
      ASSERT_TRUE(full.contains(id)) << id;
      EXPECT_EQ(verdict, full.at(id)) << id << ": alone vs in the full run";
    }
  }
  fs::remove_all(dir);
}

TEST(MissingDriver, ARequestedDriverThatCannotStartIsNotAPass) {
  const fs::path dir = fresh("missing");
  const test::CliRun none = runCli(fmt::format(
      "run --driver vulkan --device 'no such gpu' --no-methods --out '{}'", dir.string()));
  EXPECT_EQ(none.status, 3) << none.out << none.err;
  EXPECT_NE(none.err.find("no vulkan device named or containing 'no such gpu' (offered: "),
            std::string::npos)
      << none.err;
  EXPECT_EQ(none.err.find("not available here: not available here"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir)) << "nothing written";
  const test::CliRun unknown =
      runCli(fmt::format("run --driver vulkan/nosuch --out '{}'", dir.string()));
  EXPECT_EQ(unknown.status, 3) << unknown.err;
  EXPECT_NE(unknown.err.find("no driver vulkan/nosuch here"), std::string::npos) << unknown.err;
  EXPECT_EQ(
      runCli("bench --driver vulkan --device 'no such gpu' --samples 1024 --repeats 1").status, 3);
  // softpipe offers OpenGL 3.3 core only: the reason says what was offered.
  const test::CliRun soft = runCli(
      fmt::format("run --driver gl-osmesa --filter 'random/lookup-64' --no-methods --out '{}'",
                  dir.string()),
      "", "GALLIUM_DRIVER=softpipe");
  EXPECT_EQ(soft.status, 3) << soft.out << soft.err;
  EXPECT_NE(soft.out.find("offers OpenGL 3.3 core, 4.5 core needed"), std::string::npos)
      << soft.out;
  EXPECT_EQ(readJson(dir / "results.json").at("unavailable").size(), 1u);
  fs::remove_all(dir);
}

// --no-methods leaves the scene to --no-scenes: the scene alone, by its name.
TEST(Selection, TheSceneRunsWithoutTheMethodsAndByItsName) {
  const fs::path dir = fresh("scene");
  const test::CliRun r = runCli(fmt::format(
      "run --driver gl-osmesa --no-methods --filter 'scene/*' --out '{}'", dir.string()));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const nlohmann::json all = readJson(dir / "results.json");
  EXPECT_GT(all.at("scenes").size(), 10u);
  EXPECT_TRUE(all.at("methods").empty());
  EXPECT_TRUE(all.at("cases").empty());
  fs::remove_all(dir);
}

// Every chart input that has no finite log: inf, -inf, NaN, null, a sweep infinite throughout.
void poison(nlohmann::json& results) {
  bool allInfinite = false;
  int k = 0;
  for (auto& c : results.at("cases")) {
    if (c.at("series").empty()) continue;
    for (auto& s : c.at("series")) {
      static const nlohmann::json kBad[] = {"inf", "nan", nullptr, "-inf"};
      s["max_bound_units"] = allInfinite ? kBad[k++ % 4] : nlohmann::json("inf");
    }
    c["max_bound_units"] = "inf";
    allInfinite = true;
  }
  for (auto& m : results.at("methods")) m["p999_ulps"] = "inf", m["max_ulps"] = "nan";
}

TEST(Report, RendersResultsWithInfinitiesNansAndNulls) {
  const fs::path dir = fresh("poison");
  const test::CliRun run = runCli(
      fmt::format("run --driver gl-osmesa --samples 4096 --method-samples 4096 --method-repeats 1 "
                  "--filter 'lookup/texel-boundary-sweep' --filter 'lookup/corner-sweep' "
                  "--filter 'methods/reflect/builtin' --out '{}'",
                  (dir / "run").string()));
  ASSERT_EQ(run.status, 0) << run.err;
  nlohmann::json results = readJson(dir / "run/results.json");
  poison(results);
  std::ofstream(dir / "poisoned.json") << results.dump();
  const test::CliRun merged = runCli(fmt::format("merge --out '{}' '{}'", (dir / "merged").string(),
                                                 (dir / "poisoned.json").string()));
  EXPECT_EQ(merged.status, 0) << merged.out << merged.err;
  EXPECT_TRUE(fs::exists(dir / "merged/report.html")) << merged.err;
  EXPECT_EQ(merged.err.find("no report.html"), std::string::npos) << merged.err;
  // What was read as infinite is written back as "inf", never null.
  const nlohmann::json back = readJson(dir / "merged/results.json");
  for (const auto& c : back.at("cases")) EXPECT_EQ(c.at("max_bound_units"), "inf") << c.at("id");
  fs::remove_all(dir);
}

TEST(Report, AFailingRunFinishesWithItsReportAndAnHonestHeadline) {
  const fs::path dir = fresh("failing");
  fs::create_directories(dir / "no-goldens");
  const bool swiftshader = vulkanDrivers().find("swiftshader") != std::string::npos;
  // SwiftShader's real corner bug where it is here, else a failure injected on lavapipe.
  const test::CliRun run =
      runCli(fmt::format("run --driver {} --no-methods --filter 'lookup/corners' --goldens '{}' "
                         "--out '{}'",
                         swiftshader ? "vulkan/swiftshader" : "vulkan/lavapipe",
                         (dir / "no-goldens").string(), (dir / "run").string()),
             "", swiftshader ? "" : "ENVMAP_INJECT_FAIL='*'");
  EXPECT_EQ(run.status, 1) << run.out << run.err;
  EXPECT_NE(run.out.find("envmap-conform run: FAIL: "), std::string::npos) << run.out;
  EXPECT_TRUE(fs::exists(dir / "run/report.html"));
  EXPECT_TRUE(fs::exists(dir / "run/junit.xml"));
  if (swiftshader) {
    EXPECT_NE(run.out.find("wrong face (up to "), std::string::npos) << run.out;
    EXPECT_EQ(run.out.find("inf texels"), std::string::npos) << run.out;
    const auto c = readJson(dir / "run/results.json").at("cases").at(0);
    EXPECT_GT(c.at("failures").at("wrong-face").at("count").get<int>(), 0);
    EXPECT_TRUE(c.at("failures").at("wrong-face").at("worst").is_number());
  }
  // The report cannot be written (a file where its charts folder goes): the run still ends
  // with its own status and keeps results.json and junit.xml.
  const fs::path blocked = dir / "blocked";
  fs::create_directories(blocked);
  std::ofstream(blocked / "charts") << "not a folder";
  const test::CliRun noReport = runCli(fmt::format(
      "run --driver gl-osmesa --no-methods --filter 'lookup/texel-boundary-sweep' --out '{}'",
      blocked.string()));
  EXPECT_EQ(noReport.status, 0) << noReport.err;
  EXPECT_NE(noReport.err.find("no report.html:"), std::string::npos) << noReport.err;
  EXPECT_TRUE(fs::exists(blocked / "results.json"));
  EXPECT_TRUE(fs::exists(blocked / "junit.xml"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace envmap
