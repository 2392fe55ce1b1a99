#include "expectations.hpp"

#include <fstream>
#include <optional>
#include <sstream>

#include <re2/re2.h>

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

constexpr size_t kMaxLine = 1000;

// The lines of a file's text, a byte-order mark before the first skipped; InputError for a
// line too long to be an expectation or a pattern.
std::vector<std::string> linesOf(const std::string& text, const std::string& file) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (lines.empty() && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    if (line.size() > kMaxLine)
      throw InputError(fmt::format("{}:{}: a line of {} bytes (at most {})", file, lines.size() + 1,
                                   line.size(), kMaxLine));
    lines.push_back(std::move(line));
  }
  return lines;
}

// The file's text, or nothing when it does not exist.
std::optional<std::string> textOf(const std::filesystem::path& file) {
  if (std::filesystem::is_directory(file))
    throw InputError(fmt::format("{}: is a folder, not a file", file.string()));
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

Expectations Expectations::load(const std::filesystem::path& dir, const std::string& driver) {
  const std::filesystem::path expected = dir / (driverFileStem(driver) + "-expected.txt");
  const std::filesystem::path flakes = dir / (driverFileStem(driver) + "-flakes.txt");
  return parse(textOf(expected).value_or(""), expected.string(), textOf(flakes).value_or(""),
               flakes.string());
}

Expectations Expectations::parse(const std::string& expectedText, const std::string& expected,
                                 const std::string& flakesText, const std::string& flakes) {
  Expectations e;
  const std::vector<std::string> lines = linesOf(expectedText, expected);
  std::string comment;
  for (size_t n = 1; n <= lines.size(); ++n) {
    const std::string line = trim(lines[n - 1]);
    if (line.empty()) continue;
    if (line[0] == '#') {
      comment = trim(line.substr(1));
      continue;
    }
    const size_t comma = line.find(',');
    const auto status =
        comma == std::string::npos ? kStatuses.end() : kStatuses.find(trim(line.substr(comma + 1)));
    if (status == kStatuses.end())
      throw InputError(
          fmt::format("{}:{}: {}: expected 'test,Status' with Status one of Fail, "
                      "QualityWarning, Crash, Timeout",
                      expected, n, shown(line)));
    const std::string test = trim(line.substr(0, comma));
    if (test.empty())
      throw InputError(fmt::format("{}:{}: {}: the test name is empty", expected, n, shown(line)));
    e.expected[test] = status->second;
    e.reasons[test] = comment;
    comment.clear();
  }
  const std::vector<std::string> patterns = linesOf(flakesText, flakes);
  for (size_t n = 1; n <= patterns.size(); ++n) {
    const std::string line = trim(patterns[n - 1]);
    if (line.empty() || line[0] == '#') continue;
    RE2::Options options;
    options.set_log_errors(false);
    auto pattern = std::make_shared<const RE2>(line, options);
    if (!pattern->ok())
      throw InputError(
          fmt::format("{}:{}: not a regular expression: {}", flakes, n, shown(pattern->error())));
    e.flakes.push_back(std::move(pattern));
  }
  return e;
}

bool Expectations::knownFlake(const std::string& test) const {
  for (const auto& pattern : flakes)
    if (RE2::FullMatch(test, *pattern)) return true;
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
