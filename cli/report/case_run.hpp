// One case at one stage on a driver, judged into its record: skipped with the driver's reason
// where it does not offer what the case needs, a driver error recorded as a failure, the
// characterized cases (undefined inputs) never failed. What `run`'s worker and the GoogleTest
// program (cli/gtest_main.cpp) both do with a case.
#pragma once

#include <cstdint>

#include "cases.hpp"
#include "results.hpp"

namespace envmap::report {

CaseRecord runCaseRecord(Driver& driver, const CaseSpec& spec, const ProbeSetup& setup,
                         const JudgeOptions& judge, uint64_t seed);

}  // namespace envmap::report
