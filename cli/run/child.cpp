#include "child.hpp"

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "worker.hpp"

namespace envmap::cli {

using nlohmann::json;

std::atomic<bool> interrupted{false};

LineReader::Status LineReader::next(std::string& line, std::chrono::seconds timeout,
                                    const std::function<void()>& idle) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    if (const size_t nl = buf_.find('\n'); nl != std::string::npos) {
      line = buf_.substr(0, nl);
      buf_.erase(0, nl + 1);
      return Status::Line;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return Status::Timeout;
    if (interrupted) return Status::Interrupted;
    pollfd p{fd_, POLLIN, 0};
    const int ready = poll(&p, 1, int(std::min<int64_t>(left.count(), 200)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) {
      if (idle) idle();
      continue;
    }
    char chunk[65536];
    const ssize_t n = read(fd_, chunk, sizeof chunk);
    if (n <= 0) return Status::Eof;
    buf_.append(chunk, size_t(n));
  }
}

std::string exitDescription(int status) {
  if (WIFSIGNALED(status))
    return fmt::format("killed by signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
  return fmt::format("exited with status {}", WEXITSTATUS(status));
}

std::vector<DriverOffer> discoverDrivers() {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    dieWithParent();
    json list = json::array();
    for (const DriverOffer& o : offeredDrivers())
      list.push_back({{"name", o.name}, {"device", o.device}, {"reason", o.reason}});
    const std::string text = list.dump() + "\n";
    for (size_t off = 0; off < text.size();) {
      const ssize_t n = write(fds[1], text.data() + off, text.size() - off);
      if (n <= 0) _exit(3);
      off += size_t(n);
    }
    _exit(0);
  }
  close(fds[1]);
  LineReader reader(fds[0]);
  std::string line;
  const auto got = reader.next(line, std::chrono::seconds(120));
  close(fds[0]);
  if (got == LineReader::Status::Timeout) kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  std::vector<DriverOffer> offers;
  if (got == LineReader::Status::Line)
    for (const json& o : json::parse(line))
      offers.push_back({o.at("name"), o.at("device"), o.at("reason"), ""});
  if (offers.empty())
    for (const std::string& backend : driverNames())
      offers.push_back({backend, "",
                        fmt::format("enumerating drivers failed: {}",
                                    got == LineReader::Status::Timeout ? "no answer within 120 s"
                                                                       : exitDescription(status)),
                        ""});
  return offers;
}

}  // namespace envmap::cli
