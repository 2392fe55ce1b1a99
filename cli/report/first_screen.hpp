// The report's first screen: the verdict in one line (PASS, FAIL or INTERRUPTED, with the counts
// of cases, methods and scenes per status), the table of contents, the summary per driver and
// the failures, worst first, each with its headline, diagnosis and the command that repeats it.
#pragma once

#include <string>
#include <vector>

#include "outcome.hpp"
#include "results.hpp"

namespace envmap::report {

// `under` goes right below the verdict (the run's version, state and times).
std::string firstScreen(const RunResults& run, const std::vector<Test>& tests,
                        const std::string& under);

// How many failures the first screen lists in full; the rest are counted and linked.
constexpr size_t kFailuresShown = 50;

}  // namespace envmap::report
