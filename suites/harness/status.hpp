// The status of a judged item (a case at a stage, a method measurement, a scene frame): the one
// table of statuses, their names in results.json, deqp-runner's word for each, and what each
// does to a run. No status is spelled anywhere else.
#pragma once

#include <array>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

namespace envmap {

enum class Status {
  Pass,                    // every sample within the spec
  QualityWarning,          // within the spec, but beyond the quality bar or position-dependent
  Fail,                    // a sample outside the spec, or a driver error
  Nondeterministic,        // bits changed when the case ran again
  PositionDependent,       // bits changed with a sample's position where precision was declared
  Skipped,                 // the driver does not offer what the item needs (its reason says)
  NotRun,                  // not reached: the run stopped early or a shard took it elsewhere
  Crash,                   // the driver's process died in it
  Timeout,                 // the driver's process hung in it
  ExpectedFail,            // failed, as the driver's expectations list it
  ExpectedQualityWarning,  // warned, as listed
  ExpectedCrash,           // crashed, as listed
  ExpectedTimeout,         // hung, as listed
  UnexpectedPass,          // listed as failing, but passed: the list must be kept honest
  Flake,                   // failed, then passed when run again
};

struct StatusInfo {
  Status status;
  std::string_view name;  // results.json, junit.xml, the report
  std::string_view deqp;  // deqp-runner's results.csv word
  bool failsRun;          // the run exits 1
};

inline constexpr std::array<StatusInfo, 15> kStatuses = {{
    {Status::Pass, "pass", "Pass", false},
    {Status::QualityWarning, "quality-warning", "Warn", false},
    {Status::Fail, "fail", "Fail", true},
    {Status::Nondeterministic, "nondeterministic", "Fail", true},
    {Status::PositionDependent, "position-dependent", "Fail", true},
    {Status::Skipped, "skipped", "Skip", false},
    {Status::NotRun, "not-run", "Missing", false},
    {Status::Crash, "crash", "Crash", true},
    {Status::Timeout, "timeout", "Timeout", true},
    {Status::ExpectedFail, "expected-fail", "ExpectedFail", false},
    {Status::ExpectedQualityWarning, "expected-quality-warning", "ExpectedFail", false},
    {Status::ExpectedCrash, "expected-crash", "ExpectedFail", false},
    {Status::ExpectedTimeout, "expected-timeout", "ExpectedFail", false},
    {Status::UnexpectedPass, "unexpected-pass", "UnexpectedImprovement(Pass)", true},
    {Status::Flake, "flake", "Flake", false},
}};

inline constexpr const StatusInfo& info(Status s) {
  return kStatuses[size_t(s)];
}
inline std::string statusName(Status s) {
  return std::string(info(s).name);
}
inline bool failsRun(Status s) {
  return info(s).failsRun;
}
// Ran and was judged (not skipped, not reached).
inline bool wasRun(Status s) {
  return s != Status::Skipped && s != Status::NotRun;
}
// Any of the four expected-* statuses.
inline bool isExpected(Status s) {
  return s == Status::ExpectedFail || s == Status::ExpectedQualityWarning ||
         s == Status::ExpectedCrash || s == Status::ExpectedTimeout;
}
// The expected-* status of an outcome an expectations file may list (fail, quality-warning,
// crash, timeout); nullopt for any other.
inline std::optional<Status> expectedOf(Status s) {
  switch (s) {
    case Status::Fail:
      return Status::ExpectedFail;
    case Status::QualityWarning:
      return Status::ExpectedQualityWarning;
    case Status::Crash:
      return Status::ExpectedCrash;
    case Status::Timeout:
      return Status::ExpectedTimeout;
    default:
      return std::nullopt;
  }
}
inline std::optional<Status> statusFromName(std::string_view name) {
  for (const StatusInfo& i : kStatuses)
    if (i.name == name) return i.status;
  return std::nullopt;
}

inline std::ostream& operator<<(std::ostream& os, Status s) {
  return os << info(s).name;
}

static_assert([] {
  for (size_t i = 0; i < kStatuses.size(); ++i)
    if (size_t(kStatuses[i].status) != i) return false;
  return true;
}());

}  // namespace envmap
