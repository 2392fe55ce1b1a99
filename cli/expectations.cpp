#include "expectations.hpp"

#include <fstream>
#include <optional>
#include <sstream>

#include <re2/re2.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "envmap/driver.hpp"
#include "input.hpp"

namespace envmap::cli {
namespace {

// The outcomes a list may expect, by the words the files use.
const std::map<std::string, Status> kListable = {{"Fail", Status::Fail},
                                                 {"QualityWarning", Status::QualityWarning},
                                                 {"Warn", Status::QualityWarning},
                                                 {"Crash", Status::Crash},
                                                 {"Timeout", Status::Timeout}};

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
  Expectations e;
  auto file = [&](const char* suffix) { return dir / (driverFileStem(driver) + suffix); };
  for (const char* suffix : {"-expected.txt", "-fails.txt"})
    e.addExpected(textOf(file(suffix)).value_or(""), file(suffix).string());
  e.addPatterns(textOf(file("-flakes.txt")).value_or(""), file("-flakes.txt").string(), e.flakes);
  e.addPatterns(textOf(file("-skips.txt")).value_or(""), file("-skips.txt").string(), e.skips);
  return e;
}

Expectations Expectations::parse(const std::string& expectedText, const std::string& expected,
                                 const std::string& flakesText, const std::string& flakes) {
  Expectations e;
  e.addExpected(expectedText, expected);
  e.addPatterns(flakesText, flakes, e.flakes);
  return e;
}

void Expectations::addExpected(const std::string& text, const std::string& file) {
  const std::vector<std::string> lines = linesOf(text, file);
  std::string comment;
  for (size_t n = 1; n <= lines.size(); ++n) {
    const std::string line = trim(lines[n - 1]);
    if (line.empty()) continue;
    if (line[0] == '#') {
      comment = trim(line.substr(1));
      continue;
    }
    // "test,Status", or deqp-runner's failures.csv line "test,Status,duration".
    const size_t comma = line.find(',');
    const size_t second = comma == std::string::npos ? comma : line.find(',', comma + 1);
    const std::string word =
        comma == std::string::npos ? "" : trim(line.substr(comma + 1, second - comma - 1));
    const auto status = kListable.find(word);
    if (status == kListable.end())
      throw InputError(
          fmt::format("{}:{}: {}: expected 'test,Status' with Status one of Fail, "
                      "QualityWarning (or Warn), Crash, Timeout",
                      file, n, shown(line)));
    const std::string test = trim(line.substr(0, comma));
    if (test.empty())
      throw InputError(fmt::format("{}:{}: {}: the test name is empty", file, n, shown(line)));
    expected[test] = status->second;
    reasons[test] = comment;
    comment.clear();
  }
}

void Expectations::addPatterns(const std::string& text, const std::string& file,
                               std::vector<std::shared_ptr<const re2::RE2>>& into) {
  const std::vector<std::string> patterns = linesOf(text, file);
  for (size_t n = 1; n <= patterns.size(); ++n) {
    const std::string line = trim(patterns[n - 1]);
    if (line.empty() || line[0] == '#') continue;
    RE2::Options options;
    options.set_log_errors(false);
    auto pattern = std::make_shared<const RE2>(line, options);
    if (!pattern->ok())
      throw InputError(
          fmt::format("{}:{}: not a regular expression: {}", file, n, shown(pattern->error())));
    into.push_back(std::move(pattern));
  }
}

namespace {
bool anyMatch(const std::vector<std::shared_ptr<const re2::RE2>>& patterns,
              const std::string& test) {
  for (const auto& pattern : patterns)
    if (RE2::FullMatch(test, *pattern)) return true;
  return false;
}
}  // namespace

bool Expectations::knownFlake(const std::string& test) const {
  return anyMatch(flakes, test);
}
bool Expectations::listedSkip(const std::string& test) const {
  return anyMatch(skips, test);
}

Status Expectations::apply(const std::string& test, Status actual, std::string& note) const {
  const auto it = expected.find(test);
  if (it == expected.end()) return actual;
  const std::string why = reasons.at(test).empty() ? "" : " (" + reasons.at(test) + ")";
  if (actual == it->second) {
    note = "expected" + why;
    return *expectedOf(actual);
  }
  if (actual == Status::Pass || actual == Status::QualityWarning || actual == Status::Flake) {
    note = fmt::format("listed as {}{}, but it passed: take it off the list",
                       statusName(it->second), why);
    return Status::UnexpectedPass;
  }
  note = fmt::format("listed as {}{}, but it ended {}", statusName(it->second), why,
                     statusName(actual));
  return actual;
}

std::optional<std::filesystem::path> findGoldens(const std::string& given) {
  namespace fs = std::filesystem;
  if (!given.empty()) {
    if (!fs::is_directory(given))
      throw InputError(fmt::format("--goldens {}: no such folder", shown(given)));
    return fs::path(given);
  }
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec).parent_path();
  std::vector<std::string> looked;
  for (const fs::path& dir : {self.parent_path() / "goldens", self / "goldens"}) {
    if (fs::is_directory(dir, ec)) return dir.lexically_normal();
    looked.push_back(dir.lexically_normal().string());
  }
  fmt::print(stderr,
             "envmap-conform: warning: no goldens folder in {}: no failure is expected (give "
             "--goldens)\n",
             fmt::join(looked, " or "));
  return std::nullopt;
}

}  // namespace envmap::cli
