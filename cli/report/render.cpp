#include "render.hpp"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

#include <fmt/format.h>

#include "junit.hpp"
#include "outcome.hpp"

namespace envmap::report {

std::optional<std::string> renderReport(const std::filesystem::path& resultsJson,
                                        const std::filesystem::path& outDir, int timeoutSeconds) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path renderer = self.parent_path() / "envmap-conform-report";
  if (ec || !std::filesystem::exists(renderer))
    return fmt::format("the report renderer {} is missing", renderer.string());
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return fmt::format("cannot start the report renderer: {}", std::strerror(errno));
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // the renderer dies with its parent
    execl(renderer.c_str(), renderer.c_str(), resultsJson.c_str(), outDir.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(timeoutSeconds);
  int status = 0;
  while (true) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) return "lost the report renderer";
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return fmt::format("the report renderer took more than {} s and was stopped", timeoutSeconds);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (WIFSIGNALED(status))
    return fmt::format("the report renderer was killed by signal {} ({})", WTERMSIG(status),
                       strsignal(WTERMSIG(status)));
  if (WEXITSTATUS(status) != 0)
    return fmt::format("the report renderer exited with status {}", WEXITSTATUS(status));
  return std::nullopt;
}

std::optional<std::string> writeRunOutputs(const std::filesystem::path& dir,
                                           const RunResults& run) {
  writeAtomically(dir / "results.json", toJson(run).dump(1) + "\n");
  writeAtomically(dir / "junit.xml", junitXml(run));
  const std::vector<Test> tests = testsOf(run);
  writeAtomically(dir / "results.csv", resultsCsv(tests));
  writeAtomically(dir / "failures.csv", failuresCsv(tests));
  std::optional<std::string> why = renderReport(dir / "results.json", dir);
  if (why)
    fmt::print(stderr,
               "envmap-conform: no report.html: {} (results.json, junit.xml and the CSV files are "
               "kept)\n",
               *why);
  return why;
}

}  // namespace envmap::report
