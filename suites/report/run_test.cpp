// `envmap-conform run` end to end on this machine's drivers: the output folder, results.json's
// schema, JUnit, the report in a real headless browser, shards and interruption.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"

namespace envmap {
namespace {

namespace fs = std::filesystem;
using test::readJson;
using test::runCli;

fs::path tempDir(const std::string& name) {
  return test::freshDir("run_" + name);
}

const char* kSmall =
    "--driver gl-osmesa --driver vulkan/lavapipe --samples 20000 --method-samples 16384 "
    "--method-repeats 1 --filter 'random/lookup-64' "
    "--filter 'lookup/texel-boundary-sweep' --filter 'methods/reflect/*'";

// One small run, checked as a user and a CI system read it (one test: a run is the expensive
// part, and ctest gives every test a process of its own).
class SmallRun {
 public:
  SmallRun()
      : dir_(tempDir("small")),
        run_(runCli(fmt::format("run {} --out '{}'", kSmall, dir_.string()))) {}
  void outputFolder() const;
  void resultsSchema() const;
  void junit() const;
  void headlessBrowser() const;

 private:
  fs::path dir_;
  test::CliRun run_;
};

TEST(Run, OutputsSchemaJunitAndTheReportInABrowser) {
  const SmallRun run;
  {
    SCOPED_TRACE("output folder");
    run.outputFolder();
  }
  {
    SCOPED_TRACE("results.json");
    run.resultsSchema();
  }
  {
    SCOPED_TRACE("junit.xml");
    run.junit();
  }
  {
    SCOPED_TRACE("report.html in Chromium");
    run.headlessBrowser();
  }
}

void SmallRun::outputFolder() const {
  ASSERT_EQ(run_.status, 0) << run_.out << run_.err;
  for (const char* f : {"results.json", "junit.xml", "report.html", "charts/speed-reflect.svg",
                        "charts/stability-lookup.texel-boundary-sweep.svg"})
    EXPECT_TRUE(fs::exists(dir_ / f)) << f;
  EXPECT_NE(run_.out.find("envmap-conform run: PASS: "), std::string::npos) << run_.out;
}

void SmallRun::resultsSchema() const {
  ASSERT_EQ(run_.status, 0) << run_.err;
  const nlohmann::json r = readJson(dir_ / "results.json");
  EXPECT_EQ(r["schema"], "envmap-conform/results");
  EXPECT_EQ(r["version"], 1);
  EXPECT_EQ(r["state"], "complete");
  const size_t drivers = r["drivers"].size() + r["unavailable"].size();
  EXPECT_EQ(drivers, 2u);
  EXPECT_EQ(r["cases"].size(), 2 * 2 * r["drivers"].size());  // two cases, two stages
  for (const auto& c : r["cases"]) {
    EXPECT_EQ(c["status"], "pass") << c["id"];
    EXPECT_GT(c["samples"].get<uint64_t>(), 0u);
    for (const char* key : {"counts", "histograms", "timings", "worst", "series", "notes"})
      EXPECT_TRUE(c.contains(key)) << key;
    uint64_t total = 0;
    for (const auto& [verdict, n] : c["counts"].items()) total += n.get<uint64_t>();
    EXPECT_EQ(total, c["samples"].get<uint64_t>());
    if (c["name"] == "lookup/texel-boundary-sweep") {
      EXPECT_EQ(c["series"].size(), 24u);
    }
  }
  // Seven reflect methods on two stages: all seven on lavapipe, five on desktop GL (no mediump,
  // no float16 there: those two are listed as skipped, with the reason).
  EXPECT_EQ(r["methods"].size(), 2u * (7 + 7));
  size_t skipped = 0;
  for (const auto& m : r["methods"]) {
    if (m["status"] == "skipped") {
      ++skipped;
      EXPECT_EQ(m["driver"], "gl-osmesa");
      EXPECT_FALSE(m["note"].get<std::string>().empty());
      continue;
    }
    EXPECT_GT(m["samples_per_s"].get<double>(), 0.0);
    // Exact order statistics, in order; reflect's p99.9 is a measured value, not a bin edge.
    const double p50 = m["p50_ulps"], p99 = m["p99_ulps"], p999 = m["p999_ulps"],
                 top = m["max_ulps"];
    EXPECT_LE(p50, p99);
    EXPECT_LE(p99, p999);
    EXPECT_LE(p999, top);
    EXPECT_GT(p999, 0.0);
    EXPECT_NE(p999, 2.875) << "the histogram bin edge, not the sample";
    // The viewer's error in degrees, in order, and no texel size for a vector operation.
    const double d999 = m["p999_deg"], dmax = m["max_deg"];
    EXPECT_GT(d999, 0.0);
    EXPECT_LE(d999, dmax);
    const bool binary16 = m["method"] == "mediump" || m["method"] == "float16";
    EXPECT_LT(dmax, binary16 ? 1.0 : 1e-3) << "reflect in float32 is within a thousandth of a "
                                              "degree, in binary16 within a degree";
    if (binary16 && m["driver"] == "vulkan/lavapipe" && m["method"] == "float16") {
      EXPECT_GT(dmax, 1e-2) << "float16 is real 16-bit arithmetic on lavapipe";
    }
    EXPECT_EQ(m["texel_deg"], 0.0);
  }
  EXPECT_EQ(skipped, 4u);
}

void SmallRun::junit() const {
  ASSERT_EQ(run_.status, 0) << run_.err;
  std::ifstream in(dir_ / "junit.xml");
  const std::string xml((std::istreambuf_iterator<char>(in)), {});
  // The 8 cases (two on two stages on two drivers) and the 28 methods (7 reflect methods on two
  // stages on two drivers; 4 of them skipped on GL), each a test case.
  EXPECT_NE(xml.find("<testsuites name=\"envmap-conform\" tests=\"36\" failures=\"0\" "
                     "skipped=\"4\""),
            std::string::npos)
      << xml.substr(0, 300);
  EXPECT_NE(xml.find("classname=\"vulkan/lavapipe.methods/reflect/builtin\""), std::string::npos);
  EXPECT_NE(xml.find("<testsuite name=\"vulkan/lavapipe\""), std::string::npos);
  EXPECT_NE(xml.find("classname=\"gl-osmesa.lookup/texel-boundary-sweep\""), std::string::npos);
}

// The report in Debian's Chromium, headless: it must load with every chart and heat map, and a
// screenshot is kept beside it.
void SmallRun::headlessBrowser() const {
  ASSERT_EQ(run_.status, 0) << run_.err;
  const char* chromium = "/usr/bin/chromium";
  ASSERT_TRUE(fs::exists(chromium)) << "no /usr/bin/chromium: ci/setup installs it";
  const std::string flags = fmt::format(
      "--headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
      "--disable-background-networking --disable-component-update --disable-sync "
      "--user-data-dir='{}' --virtual-time-budget=5000",
      (dir_ / "chromium-profile").string());
  const std::string url = "file://" + fs::absolute(dir_ / "report.html").string();
  const test::CliRun dom =
      test::runShell(fmt::format("{} {} --dump-dom '{}'", chromium, flags, url));
  ASSERT_EQ(dom.status, 0) << dom.err;
  const size_t check = dom.out.find("id=\"load-check\"");
  ASSERT_NE(check, std::string::npos) << dom.out.substr(0, 2000);
  const std::string tag = dom.out.substr(check, dom.out.find('>', check) - check);
  EXPECT_NE(tag.find("data-ok=\"yes\""), std::string::npos) << dom.out.substr(check, 400);
  // The first screen: the verdict before anything else, then the failures (none here).
  const size_t verdict = dom.out.find("id=\"verdict\"");
  EXPECT_LT(verdict, dom.out.find("<h2")) << "the verdict comes first";
  EXPECT_NE(dom.out.find("<b>PASS</b>", verdict), std::string::npos);
  EXPECT_NE(dom.out.find("Failures (0)"), std::string::npos);
  // The load time Chromium measured (a figure, not a timed test: machines are shared).
  const size_t ms = tag.find("data-load-ms=\"");
  ASSERT_NE(ms, std::string::npos) << tag;
  std::printf("report.html: first screen loaded in %s ms\n",
              tag.substr(ms + 14, tag.find('"', ms + 14) - ms - 14).c_str());
  const fs::path shot = dir_ / "report.png";
  const test::CliRun png = test::runShell(fmt::format(
      "{} {} --window-size=1280,2400 --screenshot='{}' '{}'", chromium, flags, shot.string(), url));
  ASSERT_EQ(png.status, 0) << png.err;
  EXPECT_GT(fs::file_size(shot), 20000u);
}

// Interrupted mid-run: the finished cases keep their results, the rest say they did not run.
TEST(RunInterrupted, LeavesFinishedCasesAndAClearStatus) {
  const fs::path dir = tempDir("interrupted");
  fs::create_directories(dir);
  const pid_t pid = fork();
  if (pid == 0) {
    execl(ENVMAP_CLI, ENVMAP_CLI, "run", "--samples", "4000000", "--filter", "random/*", "--out",
          dir.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait for the first finished case, then interrupt.
  for (int k = 0; k < 600; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!fs::exists(dir / "results.json")) continue;
    const std::string text = [&] {
      std::ifstream in(dir / "results.json");
      return std::string((std::istreambuf_iterator<char>(in)), {});
    }();
    if (text.find("\"status\": \"pass\"") != std::string::npos) break;
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const nlohmann::json r = readJson(dir / "results.json");
  EXPECT_EQ(r["state"], "interrupted");
  size_t finished = 0, notRun = 0;
  for (const auto& c : r["cases"]) {
    if (c["status"] == "pass") ++finished;
    if (c["status"] == "not-run") {
      ++notRun;
      EXPECT_EQ(c["reason"], "interrupted");
    }
  }
  EXPECT_GT(finished, 0u);
  EXPECT_GT(notRun, 0u);
  EXPECT_TRUE(fs::exists(dir / "report.html"));
}

TEST(RunUsage, BadOptionsExitTwo) {
  EXPECT_EQ(runCli("run --shard 3/2 --out /tmp/envmap-never").status, 2);
  const test::CliRun none = runCli("run --filter 'no/such/case' --out /tmp/envmap-never");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("no case matches --filter no/such/case"), std::string::npos) << none.err;
}

}  // namespace
}  // namespace envmap
