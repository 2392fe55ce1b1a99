// Reading the suite's text inputs: one sample per line, numbers separated by spaces, tabs or
// commas, decimal or C99 hex floats (also inf and nan), '#' starts a comment, blank lines are
// skipped. Every number is rounded to float32 as it is read: that is what the GPU receives.
#pragma once

#include <filesystem>
#include <istream>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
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

// `s` without leading and trailing blanks (spaces, tabs, carriage returns).
std::string trim(std::string_view s);

// A whole token as a float32 (decimal or C99 hex, inf, nan: strtof, correctly rounded), or
// nothing when the token is empty or is not entirely a number.
std::optional<float> parseNumber(const std::string& token);

// Text from input as an error message shows it: quoted, at most 40 characters (then "..."),
// control bytes and non-ASCII bytes as \xNN, so a message stays one short line.
std::string shown(std::string_view text);

// An output folder given as `option`: InputError when the path is empty, is a file, or sits
// below a file. Creates nothing; createOutDir does, once every input has been checked.
void checkOutDir(const std::filesystem::path& dir, const char* option);
void createOutDir(const std::filesystem::path& dir, const char* option);
// An output file given as `option`: InputError when it is empty, a folder, or its folder does
// not exist.
void checkOutFile(const std::filesystem::path& file, const char* option);
// An input file: InputError when it does not exist or is a folder.
void checkInFile(const std::filesystem::path& file, const char* what);

}  // namespace envmap::cli
