// What a run came to, read one way by every output: each case, method and scene frame as one
// test with its full name and status; the verdict and the counts per driver and status; the
// tests that fail the run, worst first, each with a diagnosis and the command that repeats it;
// and deqp-runner's results.csv and failures.csv.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "results.hpp"

namespace envmap::report {

enum class TestKind { Case, Method, Scene };
constexpr int kTestKinds = 3;
std::string_view testKindName(TestKind k);  // "cases", "methods", "scenes"

struct Test {
  TestKind kind;
  std::string driver;
  std::string id;           // the full name, as --filter and the expectations take it
  std::string group, leaf;  // junit's classname and name
  Status status;
  double seconds = 0.0;
  std::string headline;   // one line on how it ended: its reason, or how it fails
  std::string diagnosis;  // what the evidence points to, for a failure; else empty
  std::string detail;     // the worst samples, one per line
  std::string out;        // its summary and notes
};

// Every case, method and scene of the run, in the run's order.
std::vector<Test> testsOf(const RunResults& run);

// Counts per driver, kind and status.
using Counts = std::array<size_t, kStatuses.size()>;
using Tally = std::map<std::string, std::array<Counts, kTestKinds>>;
Tally tally(const std::vector<Test>& tests);
// Over every driver, per kind.
std::array<Counts, kTestKinds> totals(const Tally& t);
// The statuses present, in the table's order, with their counts.
std::vector<std::pair<Status, size_t>> present(const Counts& c);
// "540 cases (512 pass, 3 fail), 237 methods (...), 420 scenes (...)".
std::string countsLine(const Tally& t);

// "PASS", "FAIL" or "INTERRUPTED" (a run that stopped early, whatever it had found).
std::string verdictWord(const RunResults& run, const std::vector<Test>& tests);

// The tests that fail the run, worst first: crashes, timeouts, unexpected passes, then the
// other failures; in the run's order within each.
std::vector<const Test*> failuresOf(const std::vector<Test>& tests);

// What the evidence of a failing case points to ("one texel returned: the sampler did not
// filter"), or empty when it points nowhere in particular.
std::string diagnose(const CaseRecord& c);

// The command that runs `t` again as this run ran it, giving the same numbers.
std::string reproCommand(const RunResults& run, const Test& t);

// deqp-runner's outputs: results.csv, "test,status,duration" for every test, and
// failures.csv, the same lines for the tests that fail the run (its --baseline format).
std::string resultsCsv(const std::vector<Test>& tests);
std::string failuresCsv(const std::vector<Test>& tests);

}  // namespace envmap::report
