// Regression checking's machinery, on small real runs: baselines and comparisons, expected
// failures, flakes, crashes and hangs isolated, shards merged. Faults are injected through the
// worker's test hooks (cli/run/worker.hpp), which leave a note on what they touched.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"

namespace envmap {
namespace {

namespace fs = std::filesystem;
using test::readJson;
using test::runCli;

const char* kTiny =
    "--no-methods --samples 4096 --filter 'random/lookup-64' --filter 'lookup/texel-boundaries-2' "
    "--filter 'lookup/texel-boundary-sweep'";

fs::path fresh(const std::string& name) {
  const fs::path dir =
      fs::path(testing::TempDir()) / fmt::format("envmap_mech_{}_{}", name, getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::map<std::string, nlohmann::json> byId(const nlohmann::json& results) {
  std::map<std::string, nlohmann::json> out;
  for (const auto& c : results.at("cases")) out[c.at("id")] = c;
  return out;
}

test::CliRun tinyRun(const fs::path& out, const std::string& env = "",
                     const std::string& extra = "") {
  const char* drivers = extra.find("--driver") == std::string::npos
                            ? "--driver gl-osmesa --driver vulkan/lavapipe"
                            : "";
  return runCli(fmt::format("run {} {} {} --out '{}'", kTiny, drivers, extra, out.string()), "",
                env);
}

TEST(Baseline, RecordedAndComparedTodayIsUnchanged) {
  const fs::path dir = fresh("today");
  ASSERT_EQ(tinyRun(dir / "run").status, 0);
  for (const char* driver : {"gl-osmesa", "vulkan/lavapipe"}) {
    std::string stem = driver;
    std::replace(stem.begin(), stem.end(), '/', '-');
    const fs::path baseline = dir / (stem + ".json");
    const test::CliRun rec =
        runCli(fmt::format("baseline record --driver {} --from '{}' --out '{}'", driver,
                           (dir / "run/results.json").string(), baseline.string()));
    ASSERT_EQ(rec.status, 0) << rec.err;
    const test::CliRun cmp = runCli(fmt::format("compare --baseline '{}' '{}'", baseline.string(),
                                                (dir / "run/results.json").string()));
    EXPECT_EQ(cmp.status, 0) << cmp.out << cmp.err;
    EXPECT_NE(cmp.out.find(": 6 unchanged 0 changed 0 fixed 0 regressed 0 new 0 missing"),
              std::string::npos)
        << cmp.out;
  }
}

// One digest and one alternative-choice list altered in the baseline, one verdict failed in the
// run: each is reported as what it is, and the regression fails the comparison.
TEST(Baseline, AlterationsAreReportedPrecisely) {
  const fs::path dir = fresh("altered");
  ASSERT_EQ(tinyRun(dir / "base", "", "--driver vulkan/lavapipe").status, 0);
  const fs::path baseline = dir / "vulkan.json";
  ASSERT_EQ(runCli(fmt::format("baseline record --driver vulkan/lavapipe --from '{}' --out '{}'",
                               (dir / "base/results.json").string(), baseline.string()))
                .status,
            0);
  nlohmann::json b = readJson(baseline);
  const std::string digestCase = "vulkan.lavapipe.random.lookup-64.fragment";
  const std::string altCase = "vulkan.lavapipe.lookup.texel-boundary-sweep.compute";
  uint64_t dropped = 0;
  for (auto& c : b.at("cases")) {
    if (c.at("id") == digestCase) c["digest"] = "0123456789abcdef";
    if (c.at("id") == altCase) {
      ASSERT_FALSE(c.at("alternatives").empty()) << "the sweep takes alternatives near boundaries";
      dropped = c.at("alternatives").at(0);
      c.at("alternatives").erase(c.at("alternatives").begin());
    }
  }
  std::ofstream(baseline) << b.dump();
  const test::CliRun run =
      tinyRun(dir / "now", "ENVMAP_INJECT_FAIL='vulkan.lavapipe.random.lookup-64.compute'");
  EXPECT_EQ(run.status, 1) << "the injected failure fails the run";
  const test::CliRun cmp = runCli(fmt::format("compare --baseline '{}' '{}'", baseline.string(),
                                              (dir / "now/results.json").string()));
  EXPECT_EQ(cmp.status, 1) << cmp.out;
  EXPECT_NE(cmp.out.find(": 3 unchanged 2 changed 0 fixed 1 regressed 0 new 0 missing"),
            std::string::npos)
      << cmp.out;
  EXPECT_NE(cmp.out.find("changed " + digestCase + ": readback digest 0123456789abcdef -> "),
            std::string::npos)
      << cmp.out;
  EXPECT_NE(cmp.out.find(
                fmt::format("changed {}: now takes an alternative at sample {}", altCase, dropped)),
            std::string::npos)
      << cmp.out;
  EXPECT_NE(cmp.out.find("regressed vulkan.lavapipe.random.lookup-64.compute: pass -> fail"),
            std::string::npos)
      << cmp.out;
  const nlohmann::json written = readJson(dir / "now/results.json").at("comparisons").at(0);
  EXPECT_EQ(written.at("counts").at("regressed"), 1);
  std::ifstream html(dir / "now/report.html");
  EXPECT_NE(std::string(std::istreambuf_iterator<char>(html), {}).find("Against the baselines"),
            std::string::npos);
}

TEST(Isolation, ACrashIsRecordedAndTheRestKept) {
  const fs::path dir = fresh("crash");
  const test::CliRun run =
      tinyRun(dir, "ENVMAP_INJECT_CRASH='gl-osmesa.lookup.texel-boundaries-2.fragment'");
  EXPECT_EQ(run.status, 1);
  const nlohmann::json r = readJson(dir / "results.json");
  EXPECT_EQ(r.at("state"), "complete");
  std::ifstream junit(dir / "junit.xml");
  EXPECT_NE(std::string(std::istreambuf_iterator<char>(junit), {}).find("<failure type=\"crash\""),
            std::string::npos)
      << "a crash is a failure in JUnit too";
  for (const auto& [id, c] : byId(r)) {
    if (id == "gl-osmesa.lookup.texel-boundaries-2.fragment") {
      EXPECT_EQ(c.at("status"), "crash");
      EXPECT_NE(c.at("reason").get<std::string>().find("signal 11"), std::string::npos)
          << c.at("reason");
    } else {
      EXPECT_EQ(c.at("status"), "pass") << id;
      EXPECT_GT(c.at("samples").get<uint64_t>(), 0u) << id;
    }
  }
}

TEST(Isolation, AHangIsATimeout) {
  const fs::path dir = fresh("hang");
  const test::CliRun run = tinyRun(
      dir, "ENVMAP_INJECT_HANG='vulkan.lavapipe.lookup.texel-boundaries-2.compute'", "--timeout 2");
  EXPECT_EQ(run.status, 1);
  const auto cases = byId(readJson(dir / "results.json"));
  EXPECT_EQ(cases.at("vulkan.lavapipe.lookup.texel-boundaries-2.compute").at("status"), "timeout");
  EXPECT_EQ(cases.at("vulkan.lavapipe.lookup.texel-boundary-sweep.fragment").at("status"), "pass");
}

TEST(Expectations, ExpectedFailuresAndUnexpectedPasses) {
  const fs::path dir = fresh("expected");
  const std::string failing = "vulkan.lavapipe.random.lookup-64.fragment",
                    passing = "vulkan.lavapipe.random.lookup-64.compute";
  std::ofstream(dir / "vulkan-lavapipe-expected.txt") << "# injected below\n"
                                                      << failing << ",Fail\n";
  const std::string env = fmt::format("ENVMAP_INJECT_FAIL='{}'", failing);
  const std::string flags = fmt::format("--driver vulkan/lavapipe --goldens '{}'", dir.string());
  const test::CliRun ok = tinyRun(dir / "ok", env, flags);
  EXPECT_EQ(ok.status, 0) << ok.out;
  EXPECT_EQ(byId(readJson(dir / "ok/results.json")).at(failing).at("status"), "expected-fail");
  std::ofstream(dir / "vulkan-lavapipe-expected.txt", std::ios::app) << "# no longer fails\n"
                                                                     << passing << ",Fail\n";
  const test::CliRun stale =
      tinyRun(dir / "stale", env, fmt::format("--goldens '{}'", dir.string()));
  EXPECT_EQ(stale.status, 1) << "a listed failure that passes fails the run";
  const auto cases = byId(readJson(dir / "stale/results.json"));
  EXPECT_EQ(cases.at(passing).at("status"), "unexpected-pass");
  EXPECT_EQ(cases.at(failing).at("status"), "expected-fail");
  std::ofstream(dir / "gl-osmesa-expected.txt") << "random.lookup,Broken\n";
  const test::CliRun bad = tinyRun(dir / "bad", "", fmt::format("--goldens '{}'", dir.string()));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(
      bad.err.find("gl-osmesa-expected.txt:1: 'random.lookup,Broken': expected 'test,Status'"),
      std::string::npos)
      << bad.err;
}

// A method takes the driver's expectations by its test name, as a case does: SwiftShader's
// compute-stage LINEAR bug fails the LINEAR method there, listed in the committed goldens.
TEST(Expectations, MethodsTakeThemToo) {
  const fs::path dir = fresh("methods");
  auto run = [&](const fs::path& goldens, const std::string& out) {
    return runCli(
        fmt::format("run --driver vulkan/swiftshader --filter 'methods/lookup/linear' "
                    "--stage compute --method-samples 65536 --goldens '{}' --out '{}'",
                    goldens.string(), (dir / out).string()));
  };
  const test::CliRun listed = run(ENVMAP_GOLDENS, "listed");
  if (listed.status == 3) GTEST_SKIP() << "SwiftShader is not here: " << listed.out;
  ASSERT_EQ(listed.status, 0) << listed.out << listed.err;
  auto method = [&](const std::string& out) {
    const nlohmann::json results = readJson(dir / out / "results.json");  // kept: no dangling
    for (const auto& m : results.at("methods"))
      if (m.at("driver") == "vulkan/swiftshader" && m.at("probe") == "linear") return m;
    return nlohmann::json();
  };
  const nlohmann::json m = method("listed");
  EXPECT_EQ(m.at("status"), "expected-fail") << m.dump().substr(0, 400);
  EXPECT_GT(m.at("fails").get<uint64_t>(), 0u)
      << "the samples still fail; only the verdict is expected";
  const test::CliRun unlisted = run(dir, "unlisted");  // no expectations at all
  EXPECT_EQ(unlisted.status, 1) << "an unexpected method failure fails the run";
  EXPECT_EQ(method("unlisted").at("status"), "fail");
}

TEST(Expectations, AFailureThatPassesWhenRunAgainIsAFlake) {
  const fs::path dir = fresh("flake");
  const std::string flaky = "gl-osmesa.lookup.texel-boundaries-2.compute";
  const std::string env = fmt::format("ENVMAP_INJECT_FLAKE='{}'", flaky);
  const std::string flags = fmt::format("--driver gl-osmesa --goldens '{}'", dir.string());
  const test::CliRun run = tinyRun(dir / "new", env, flags);
  EXPECT_EQ(run.status, 0) << "a flake is reported, not failed";
  const nlohmann::json c = byId(readJson(dir / "new/results.json")).at(flaky);
  EXPECT_EQ(c.at("status"), "flake");
  EXPECT_NE(c.at("notes").dump().find("a new flake"), std::string::npos) << c.at("notes");
  std::ofstream(dir / "gl-osmesa-flakes.txt")
      << "# known\ngl-osmesa\\.lookup\\.texel-boundaries-.*\n";
  ASSERT_EQ(tinyRun(dir / "known", env, flags).status, 0);
  EXPECT_NE(
      byId(readJson(dir / "known/results.json")).at(flaky).at("notes").dump().find("a known flake"),
      std::string::npos);
}

// Shards run separately and merged equal the unsharded run, case by case.
TEST(Shards, MergedEqualTheUnshardedRun) {
  const fs::path dir = fresh("merge");
  ASSERT_EQ(tinyRun(dir / "whole").status, 0);
  ASSERT_EQ(tinyRun(dir / "a", "", "--shard 0/3").status, 0);
  ASSERT_EQ(tinyRun(dir / "b", "", "--shard 1/3").status, 0);
  ASSERT_EQ(tinyRun(dir / "c", "", "--shard 2/3").status, 0);
  const test::CliRun merge =
      runCli(fmt::format("merge --out '{}' '{}' '{}' '{}'", (dir / "merged").string(),
                         (dir / "a/results.json").string(), (dir / "b/results.json").string(),
                         (dir / "c/results.json").string()));
  ASSERT_EQ(merge.status, 0) << merge.err;
  const auto whole = byId(readJson(dir / "whole/results.json")),
             merged = byId(readJson(dir / "merged/results.json"));
  ASSERT_EQ(whole.size(), merged.size());
  for (const auto& [id, c] : whole) {
    ASSERT_TRUE(merged.contains(id)) << id;
    for (const char* key :
         {"status", "samples", "counts", "digest", "alternatives", "max_bound_units", "series"})
      EXPECT_EQ(merged.at(id).at(key), c.at(key)) << id << " " << key;
  }
  EXPECT_TRUE(fs::exists(dir / "merged/report.html"));
  EXPECT_EQ(
      runCli(fmt::format("merge --out '{}' '{}' '{}'", (dir / "twice").string(),
                         (dir / "a/results.json").string(), (dir / "a/results.json").string()))
          .status,
      2)
      << "the same case twice is refused";
}

// The ctest suites shard through GoogleTest's own variables (shown on the oracle's quick tests).
const char* kQuickOracleTests =
    "--gtest_filter='Table8_19*:FaceTies*:FloatBits*:Nearest*:Linear*:Adjacency*'";
TEST(Shards, GoogleTestShardsTheSuites) {
  std::multiset<std::string> ran;
  for (int index : {0, 1}) {
    const test::CliRun r =
        test::runShell(fmt::format("GTEST_TOTAL_SHARDS=2 GTEST_SHARD_INDEX={} '{}' {}", index,
                                   ENVMAP_ORACLE_TESTS, kQuickOracleTests));
    ASSERT_EQ(r.status, 0) << r.err;
    for (size_t p = 0; (p = r.out.find("[       OK ] ", p)) != std::string::npos; ++p)
      ran.insert(r.out.substr(p + 13, r.out.find(' ', p + 13) - p - 13));
  }
  const test::CliRun all =
      test::runShell(fmt::format("'{}' {}", ENVMAP_ORACLE_TESTS, kQuickOracleTests));
  size_t total = 0;
  for (size_t p = 0; (p = all.out.find("[       OK ] ", p)) != std::string::npos; ++p) ++total;
  EXPECT_EQ(ran.size(), total);
  EXPECT_EQ(std::set<std::string>(ran.begin(), ran.end()).size(), total)
      << "no test ran in both shards";
}

}  // namespace
}  // namespace envmap
