#include "render.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <stdexcept>

#include <fmt/format.h>

namespace envmap::report {

void renderReport(const std::filesystem::path& resultsJson, const std::filesystem::path& outDir) {
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe");
  const std::filesystem::path renderer = self.parent_path() / "envmap-conform-report";
  if (!std::filesystem::exists(renderer))
    throw std::runtime_error(fmt::format("{}: the report renderer is missing", renderer.string()));
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    execl(renderer.c_str(), renderer.c_str(), resultsJson.c_str(), outDir.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(fmt::format("rendering {} failed", (outDir / "report.html").string()));
}

}  // namespace envmap::report
