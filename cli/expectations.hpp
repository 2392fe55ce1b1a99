// Expected results and known flakes, kept per driver as Mesa's deqp-runner users keep them:
//
// <driver> is the driver's name with '/' as '-' (vulkan-swiftshader).
//   <dir>/<driver>-expected.txt   "test,Status" lines; '#' starts a comment; the reason for an
//                                 expectation goes on the comment line above it. Status is one
//                                 of Fail, QualityWarning, Crash, Timeout.
//   <dir>/<driver>-fails.txt      the same, under deqp-runner's name; a failures.csv line
//                                 ("test,Status,duration") reads as "test,Status". Status Warn
//                                 is QualityWarning.
//   <dir>/<driver>-flakes.txt     one regular expression per line (RE2 syntax: matched in
//                                 linear time, so no pattern can hang a run), matched against
//                                 whole test names; '#' comments; at most 1000 characters.
//   <dir>/<driver>-skips.txt      the same form: tests matched are not run (skipped, with the
//                                 file named as the reason), as deqp-runner's --skips.
// A UTF-8 byte-order mark before the first line is skipped; a line with an empty test name,
// an unknown status or a pattern RE2 refuses is an InputError naming the file and line.
//
// A test name is a case record's id, "<driver>.<case name>.<stage>" with every / as .
// (results.hpp): vulkan.swiftshader.lookup.corners.fragment.
// A listed test that ends as listed becomes expected-<status>; one that now passes becomes
// unexpected-pass, which fails the run, so the list is kept honest.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "status.hpp"

namespace re2 {
class RE2;
}

namespace envmap::cli {

struct Expectations {
  std::map<std::string, Status> expected;      // test -> fail, quality-warning, crash, timeout
  std::map<std::string, std::string> reasons;  // test -> the comment above it
  std::vector<std::shared_ptr<const re2::RE2>> flakes;
  std::vector<std::shared_ptr<const re2::RE2>> skips;  // tests not to run at all

  // Both files of `driver` in `dir`; a file that does not exist expects nothing. A malformed
  // line is an InputError naming the file and line.
  static Expectations load(const std::filesystem::path& dir, const std::string& driver);
  // The same from the two files' text, named `expected` and `flakes` in errors.
  static Expectations parse(const std::string& expectedText, const std::string& expected,
                            const std::string& flakesText, const std::string& flakes);

  bool knownFlake(const std::string& test) const;
  bool listedSkip(const std::string& test) const;
  // The status a test ends with, given what it did; `note` says why when it changes.
  Status apply(const std::string& test, Status actual, std::string& note) const;

 private:
  void addExpected(const std::string& text, const std::string& file);
  static void addPatterns(const std::string& text, const std::string& file,
                          std::vector<std::shared_ptr<const re2::RE2>>& into);
};

// The goldens folder: `given` when given (an InputError if it is no folder), else the first of
// <program's folder>/../goldens and <program's folder>/goldens that exists (the source tree's,
// for a program built in build/). Nothing, with one warning line on stderr naming where it
// looked, when there is none: then no failure is expected.
std::optional<std::filesystem::path> findGoldens(const std::string& given);

}  // namespace envmap::cli
