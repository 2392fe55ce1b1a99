// Talking to child processes: whole lines from a pipe with a time limit, how a child ended,
// and the drivers on offer asked in a child (enumerating loads every Vulkan ICD, and the
// workers are forked from the supervisor, which must stay free of driver state).
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "envmap/driver.hpp"

namespace envmap::cli {

// Set by SIGINT or SIGTERM: the run stops (supervisor.cpp).
extern std::atomic<bool> interrupted;

// Reads whole lines from a worker, waiting at most `timeout` for each.
class LineReader {
 public:
  explicit LineReader(int fd) : fd_(fd) {}
  enum class Status { Line, Eof, Timeout, Interrupted };
  // `idle` runs while nothing arrives (at least every 200 ms).
  Status next(std::string& line, std::chrono::seconds timeout,
              const std::function<void()>& idle = {});

 private:
  int fd_;
  std::string buf_;
};

// "killed by signal 11 (Segmentation fault)", "exited with status 3".
std::string exitDescription(int status);

// What offeredDrivers() says, asked in a child process; every backend named unavailable with
// the reason when the child fails or does not answer within 120 s.
std::vector<DriverOffer> discoverDrivers();

}  // namespace envmap::cli
