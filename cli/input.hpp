// Reading the suite's text inputs: one sample per line, numbers separated by spaces, tabs or
// commas, decimal or C99 hex floats (also inf and nan), '#' starts a comment, blank lines are
// skipped. Every number is rounded to float32 as it is read: that is what the GPU receives.
#pragma once

#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

namespace envmap::cli {

// A bad input, already worded "SOURCE:LINE: what is wrong".
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct InputRow {
  int line;  // 1-based line number in the source
  std::vector<float> values;
};

// All rows of `in`, each with exactly `columns` numbers, or InputError naming the first bad line.
std::vector<InputRow> readRows(std::istream& in, const std::string& source, int columns);

// Rows from a path, or standard input for "-".
std::vector<InputRow> readRowsFrom(const std::string& path, int columns);

}  // namespace envmap::cli
