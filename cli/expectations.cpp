#include "expectations.hpp"

#include <fstream>

#include <fmt/format.h>

#include "envmap/driver.hpp"
#include "input.hpp"

namespace envmap::cli {
namespace {

// deqp-runner's status names, and how results.json spells them.
const std::map<std::string, std::string> kStatuses = {{"Fail", "fail"},
                                                      {"QualityWarning", "quality-warning"},
                                                      {"Crash", "crash"},
                                                      {"Timeout", "timeout"}};

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

}  // namespace

Expectations Expectations::load(const std::filesystem::path& dir, const std::string& driver) {
  Expectations e;
  const std::filesystem::path expected = dir / (driverFileStem(driver) + "-expected.txt");
  if (std::ifstream in(expected); in) {
    std::string line, comment;
    for (int n = 1; std::getline(in, line); ++n) {
      line = trim(line);
      if (line.empty()) continue;
      if (line[0] == '#') {
        comment = trim(line.substr(1));
        continue;
      }
      const size_t comma = line.find(',');
      const auto status = comma == std::string::npos ? kStatuses.end()
                                                     : kStatuses.find(trim(line.substr(comma + 1)));
      if (status == kStatuses.end())
        throw InputError(
            fmt::format("{}:{}: expected 'test,Status' with Status one of Fail, QualityWarning, "
                        "Crash, Timeout",
                        expected.string(), n));
      const std::string test = trim(line.substr(0, comma));
      e.expected[test] = status->second;
      e.reasons[test] = comment;
      comment.clear();
    }
  }
  const std::filesystem::path flakes = dir / (driverFileStem(driver) + "-flakes.txt");
  if (std::ifstream in(flakes); in) {
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      line = trim(line);
      if (line.empty() || line[0] == '#') continue;
      try {
        e.flakes.emplace_back(line);
      } catch (const std::regex_error& err) {
        throw InputError(
            fmt::format("{}:{}: not a regular expression: {}", flakes.string(), n, err.what()));
      }
    }
  }
  return e;
}

bool Expectations::knownFlake(const std::string& test) const {
  for (const std::regex& r : flakes)
    if (std::regex_match(test, r)) return true;
  return false;
}

std::string Expectations::apply(const std::string& test, const std::string& actual,
                                std::string& note) const {
  const auto it = expected.find(test);
  if (it == expected.end()) return actual;
  const std::string why = reasons.at(test).empty() ? "" : " (" + reasons.at(test) + ")";
  if (actual == it->second) {
    note = "expected" + why;
    return "expected-" + actual;
  }
  if (actual == "pass" || actual == "quality-warning" || actual == "flake") {
    note = fmt::format("listed as {}{}, but it passed: take it off the list", it->second, why);
    return "unexpected-pass";
  }
  note = fmt::format("listed as {}{}, but it ended {}", it->second, why, actual);
  return actual;
}

}  // namespace envmap::cli
