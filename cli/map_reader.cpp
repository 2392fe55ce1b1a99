#include "map_reader.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include <fmt/format.h>

#include "exits.hpp"

namespace envmap::cli {
namespace {

// Reads up to `size` bytes into `to`, as many as come before end of file.
size_t readFully(int fd, char* to, size_t size) {
  size_t got = 0;
  while (got < size) {
    const ssize_t n = read(fd, to + got, size - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += size_t(n);
  }
  return got;
}

// The stream's header line and texels (cube_picture.hpp), read straight into the cube; nothing
// when the stream ends early (the program's error says why) or is not one.
std::optional<StreamedCube> readStream(int fd, std::string& why) {
  std::string line;
  char c = 0;
  while (line.size() < 200 && readFully(fd, &c, 1) == 1 && c != '\n') line += c;
  if (c != '\n') return std::nullopt;
  std::optional<StreamedCube> s = cubeStreamHeader(line, why);
  if (!s) return std::nullopt;
  std::vector<float>& texels = s->cube->rgba32f;
  const size_t bytes = texels.size() * sizeof(float);
  if (readFully(fd, reinterpret_cast<char*>(texels.data()), bytes) != bytes) {
    why = "the stream of texels ended early";
    return std::nullopt;
  }
  if (readFully(fd, &c, 1) != 0) {
    why = "more bytes than the texels of its faces";
    return std::nullopt;
  }
  return s;
}

}  // namespace

std::filesystem::path mapsProgram() {
  std::error_code ec;
  return std::filesystem::read_symlink("/proc/self/exe", ec).parent_path() / "envmap-conform-maps";
}

PendingMap startUserMap(const std::string& path, const std::string& layout, int faceSize) {
  PendingMap m;
  m.path = path;
  m.start = std::chrono::steady_clock::now();
  const std::string program = mapsProgram().string();
  std::vector<std::string> args = {program, "dump", path, "--face-size", std::to_string(faceSize)};
  if (!layout.empty()) args.insert(args.end(), {"--layout", layout});
  int out[2], err[2];
  if (pipe(out) != 0 || pipe(err) != 0)
    throw std::runtime_error(fmt::format("pipe: {}", std::strerror(errno)));
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(fmt::format("fork: {}", std::strerror(errno)));
  if (pid == 0) {
    dup2(out[1], STDOUT_FILENO), dup2(err[1], STDERR_FILENO);
    for (int fd : {out[0], out[1], err[0], err[1]}) close(fd);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(program.c_str(), argv.data());
    fmt::print(stderr, "cannot run {} ({})\n", program, std::strerror(errno));
    _exit(127);
  }
  close(out[1]), close(err[1]);
  fcntl(out[0], F_SETPIPE_SZ, 1 << 20);  // fewer, larger transfers where the system allows
  m.pid = pid, m.out = out[0], m.err = err[0];
  return m;
}

UserMap finishUserMap(PendingMap& m) {
  const std::string& path = m.path;
  // The program writes its few lines to stderr before the texels, or its error and ends: so
  // stdout, then stderr, each to its end, never block each other.
  std::string why;
  std::optional<StreamedCube> s = readStream(m.out, why);
  close(m.out);
  std::string messages(1 << 16, '\0');
  messages.resize(readFully(m.err, messages.data(), messages.size()));
  close(m.err);
  int status = 0;
  while (waitpid(m.pid, &status, 0) < 0 && errno == EINTR) {
  }
  m.pid = -1;
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  // Its lines: "converted: ..." on success, else its one error line.
  std::vector<std::string> lines;
  for (size_t at = 0; at < messages.size();) {
    const size_t eol = std::min(messages.find('\n', at), messages.size());
    lines.push_back(messages.substr(at, eol - at));
    at = eol + 1;
  }
  const std::string last = lines.empty() ? "" : lines.back();
  if (code == 127) throw NotSupported(fmt::format("--map: {}", last));
  if (code != 0) {
    std::string why = last;
    for (const char* prefix : {"envmap-conform: error: ", "envmap-conform: internal error: "})
      if (why.rfind(prefix, 0) == 0) why = why.substr(std::strlen(prefix));
    if (code == 2) throw InputError(fmt::format("--map: {}", why));
    throw std::runtime_error(
        fmt::format("--map {}: envmap-conform-maps ended with status {}: {}", path, code, why));
  }
  if (!s)
    throw std::runtime_error(fmt::format("--map {}: {}", path, why.empty() ? "no stream" : why));
  UserMap u;
  u.format = s->format, u.layout = s->layout;
  u.map.source = std::move(s->cube);
  u.map.highDynamicRange = u.format == "exr" || u.format == "hdr";
  u.map.name = path;
  for (const std::string& l : lines)
    if (l.rfind("converted: ", 0) == 0) u.conversions.push_back(l.substr(11));
  u.loadSeconds = since(m.start);
  return u;
}

std::string UserMap::describe() const {
  std::string text =
      fmt::format("{}: {} {}, faces of {}, {} dynamic range, read in {:.2f} s\n", map.name, format,
                  layout, map.source->size, map.highDynamicRange ? "high" : "low", loadSeconds);
  for (const std::string& c : conversions) text += fmt::format("  converted: {}\n", c);
  return text;
}

}  // namespace envmap::cli
