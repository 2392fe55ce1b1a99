// How a command ends, the one list: each exit status and the exception that carries it to
// main.cpp, which prints the one line and returns the status.
//   0  done, nothing failed
//   1  the run failed (RunFailed), a driver error, a disk error, or a refusal (RecordRefused)
//   2  bad usage or bad input (InputError, input.hpp; CLI11's parse errors)
//   3  a requested driver or probe is not supported here (NotSupported)
#pragma once

#include <exception>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "input.hpp"

namespace envmap::cli {

constexpr int kNotSupported = 3;

struct NotSupported : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A run that finished with failures that fail it (expectations.hpp), or was interrupted; or a
// driver requested that is unavailable (status kNotSupported).
struct RunFailed : std::runtime_error {
  explicit RunFailed(int status) : std::runtime_error("run failed"), status(status) {}
  int status;
};

// A command that refuses to go on with what it was given, for a reason that is not bad usage
// (exit 1): e.g. recording a baseline from a run that did not complete.
struct RecordRefused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A program's main: `prog` with no command or one that is not among `commands` is one line and
// exit 2; else app parses and runs, and each exception above becomes its line and status.
// `more` answers the program's own exceptions (printing its line, returning the status), and
// nothing for those it does not know, which are internal errors (exit 1).
using MoreExits = std::function<std::optional<int>(const std::exception&)>;
int runMain(CLI::App& app, int argc, char** argv, const std::string& prog,
            const std::vector<std::string>& commands, const MoreExits& more = {});

}  // namespace envmap::cli
