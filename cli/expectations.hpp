// Expected results and known flakes, kept per driver as Mesa's deqp-runner users keep them:
//
// <driver> is the driver's name with '/' as '-' (vulkan-swiftshader).
//   <dir>/<driver>-expected.txt   "test,Status" lines; '#' starts a comment; the reason for an
//                                 expectation goes on the comment line above it. Status is one
//                                 of Fail, QualityWarning, Crash, Timeout.
//   <dir>/<driver>-flakes.txt     one regular expression per line (RE2 syntax: matched in
//                                 linear time, so no pattern can hang a run), matched against
//                                 whole test names; '#' comments; at most 1000 characters.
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
#include <string>
#include <vector>

namespace re2 {
class RE2;
}

namespace envmap::cli {

struct Expectations {
  std::map<std::string, std::string> expected;  // test -> status as results.json spells it
  std::map<std::string, std::string> reasons;   // test -> the comment above it
  std::vector<std::shared_ptr<const re2::RE2>> flakes;

  // Both files of `driver` in `dir`; a file that does not exist expects nothing. A malformed
  // line is an InputError naming the file and line.
  static Expectations load(const std::filesystem::path& dir, const std::string& driver);
  // The same from the two files' text, named `expected` and `flakes` in errors.
  static Expectations parse(const std::string& expectedText, const std::string& expected,
                            const std::string& flakesText, const std::string& flakes);

  bool knownFlake(const std::string& test) const;
  // The status a test ends with, given what it did; `note` says why when it changes.
  std::string apply(const std::string& test, const std::string& actual, std::string& note) const;
};

}  // namespace envmap::cli
