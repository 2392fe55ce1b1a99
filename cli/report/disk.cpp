// Writing the run's files: whole or not at all (results.hpp).
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>

#include <fmt/format.h>

#include "results.hpp"

namespace envmap::report {

void writeAtomically(const std::filesystem::path& path, const std::string& text) {
  const std::string tmp = path.string() + ".tmp";
  // Nothing half-written stays behind: the temporary goes, and the error says why (the OS's
  // reason: no space left, read-only file system, permission denied).
  auto fail = [&](const char* what, int err, bool remove) {
    if (remove) ::unlink(tmp.c_str());
    throw DiskError(
        fmt::format("{}: cannot {}: {}", remove ? tmp : path.string(), what, std::strerror(err)));
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("create", errno, false);
  for (size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      fail("write", err, true);
    }
    done += size_t(n);
  }
  if (::close(fd) != 0) fail("write", errno, true);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("rename its temporary", errno, true);
}

std::string nowIso8601() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace envmap::report
