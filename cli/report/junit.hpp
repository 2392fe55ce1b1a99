// JUnit XML of a run: a test suite per driver, a test case per case at a stage, per method
// measurement and per scene frame (outcome.hpp).
#pragma once

#include <string>

#include "results.hpp"

namespace envmap::report {

std::string junitXml(const RunResults& run);
std::string xmlEscape(const std::string& s);

}  // namespace envmap::report
