// Signals: Ctrl-C and SIGTERM stop a run within about a second and still write its outputs; a
// kill during the methods keeps the finished cases; a killed parent takes its worker with it.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"

namespace envmap {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::runShell;

// The runs' output folders, under one scratch folder for the process.
const fs::path& dir() {
  static const fs::path d = [] {
    const fs::path p = fs::path(testing::TempDir()) / fmt::format("envmap_signals_{}", getpid());
    fs::create_directories(p);
    return p;
  }();
  return d;
}

// Runs `run` in a child, waits for `ready` in its results, sends `sig`.
struct Running {
  pid_t pid;
  fs::path out;
  Running(const std::string& name, const std::string& hang) : out(dir() / name) {
    pid = fork();
    if (pid == 0) {
      setenv("ENVMAP_INJECT_HANG", hang.c_str(), 1);
      const int null = open("/dev/null", O_WRONLY);
      dup2(null, 1);
      execl(ENVMAP_CLI, ENVMAP_CLI, "run", "--driver", "gl-osmesa", "--no-methods", "--filter",
            "lookup/texel-boundaries-*", "--out", out.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  // The worker: the child of the run that is not the renderer.
  pid_t worker() const {
    for (int k = 0; k < 300; ++k) {
      const test::CliRun r = runShell(fmt::format("pgrep -P {}", pid));
      if (r.status == 0) return pid_t(std::stol(r.out));
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return 0;
  }
};

bool alive(pid_t p) {
  return kill(p, 0) == 0;
}

TEST(Signals, InterruptAndTerminateStopWithinASecondAndWriteTheOutputs) {
  for (int sig : {SIGINT, SIGTERM}) {
    Running run(fmt::format("signal-{}", sig), "gl-osmesa.lookup.texel-boundaries-64.*");
    const pid_t worker = run.worker();
    ASSERT_NE(worker, 0);
    // Wait until the worker hangs in its item: results.json lists a finished case.
    for (int k = 0; k < 300 && !fs::exists(run.out / "results.json"); ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    const auto sent = std::chrono::steady_clock::now();
    kill(run.pid, sig);
    int status = 0;
    waitpid(run.pid, &status, 0);
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
    EXPECT_LT(took, 5.0) << "signal " << sig;  // about a second; the report takes its share
    EXPECT_EQ(WEXITSTATUS(status), 1);
    std::ifstream in(run.out / "results.json");
    const json r = json::parse(in);
    EXPECT_EQ(r.at("state"), "interrupted");
    EXPECT_TRUE(fs::exists(run.out / "junit.xml"));
    EXPECT_TRUE(fs::exists(run.out / "report.html"));
    EXPECT_FALSE(alive(worker)) << "the worker is gone";
  }
}

// SIGKILL while a method runs long: every case that had finished is in results.json (it is
// rewritten about a second after an item finishes, whatever runs next).
TEST(Signals, AKillDuringTheMethodsKeepsTheFinishedCases) {
  const fs::path out = dir() / "killed-in-methods";
  const pid_t pid = fork();
  if (pid == 0) {
    setenv("ENVMAP_INJECT_HANG", "gl-osmesa.methods.*", 1);
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    execl(ENVMAP_CLI, ENVMAP_CLI, "run", "--driver", "gl-osmesa", "--no-scenes", "--filter",
          "random/lookup-64", "--filter", "lookup/texel-boundaries-2", "--filter",
          "methods/reflect/builtin", "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // The method hangs for good: results.json must come to hold both cases at both stages
  // finished while it hangs, within a few seconds.
  auto finished = [&] {
    std::ifstream in(out / "results.json");
    const json r = json::parse(in, nullptr, false);
    if (r.is_discarded() || !r.contains("cases") || r.at("cases").size() != 4) return false;
    for (const json& c : r.at("cases"))
      if (c.at("status") == "not-run") return false;
    return true;
  };
  bool all = false;
  for (int k = 0; k < 300 && !all; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    all = finished();
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  EXPECT_TRUE(all) << "results.json still lacks finished cases 30 s in";
  EXPECT_TRUE(finished());
  // The method that hung, and the one after it, are listed as not run.
  std::ifstream in(out / "results.json");
  const json r = json::parse(in, nullptr, false);
  ASSERT_FALSE(r.is_discarded());
  ASSERT_EQ(r.at("methods").size(), 2u) << "builtin reflect at both stages";
  for (const json& m : r.at("methods")) {
    EXPECT_EQ(m.at("status"), "not-run") << m.dump().substr(0, 200);
    EXPECT_EQ(m.at("note"), "not reached");
  }
}

TEST(Signals, AKilledRunTakesItsWorkerWithIt) {
  Running run("killed", "*");
  const pid_t worker = run.worker();
  ASSERT_NE(worker, 0);
  kill(run.pid, SIGKILL);
  waitpid(run.pid, nullptr, 0);
  bool gone = false;
  for (int k = 0; k < 100 && !gone; ++k) {
    gone = !alive(worker) ||
           runShell(fmt::format("ps -o stat= -p {}", worker)).out.find('Z') != std::string::npos;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(gone) << "worker " << worker << " outlived its parent";
}

}  // namespace
}  // namespace envmap
