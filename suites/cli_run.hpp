// Running build/envmap-conform as a user runs it, for the CLI tests.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_paths.hpp"

namespace envmap::test {

struct CliRun {
  int status;
  std::string out, err;
};

// Any shell command line, its stdout and stderr captured.
inline CliRun runShell(const std::string& command, const std::string& stdinText = "") {
  // ctest runs tests in parallel: each process gets files of its own.
  const std::string base = fmt::format("{}envmap_cli_{}", testing::TempDir(), getpid());
  const std::string in = base + ".in", err = base + ".err";
  std::ofstream(in) << stdinText;
  const std::string cmd = fmt::format("{} < '{}' 2> '{}'", command, in, err);
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  const int status = pclose(pipe);
  std::stringstream errText;
  errText << std::ifstream(err).rdbuf();
  return {WEXITSTATUS(status), out, errText.str()};
}

// A fresh, empty-to-be folder for one test: "<temp>/envmap_<name>_<pid>", removed if there.
inline std::filesystem::path freshDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(testing::TempDir()) / fmt::format("envmap_{}_{}", name, getpid());
  std::filesystem::remove_all(dir);
  return dir;
}

// A JSON file the CLI wrote, parsed.
inline nlohmann::json readJson(const std::filesystem::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

// build/envmap-conform with `args`; `env` is prepended (e.g. "VK_ICD_FILENAMES=/x.json").
inline CliRun runCli(const std::string& args, const std::string& stdinText = "",
                     const std::string& env = "") {
  return runShell(fmt::format("{} '{}' {}", env, ENVMAP_CLI, args), stdinText);
}

}  // namespace envmap::test
