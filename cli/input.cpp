#include "input.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>

#include <fmt/format.h>

namespace envmap::cli {

std::vector<InputRow> readRows(std::istream& in, const std::string& source, int columns) {
  std::vector<InputRow> rows;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    InputRow row{number, {}};
    size_t pos = 0;
    while (true) {
      pos = line.find_first_not_of(" \t\r,", pos);
      if (pos == std::string::npos) break;
      const size_t end = line.find_first_of(" \t\r,", pos);
      const std::string token = line.substr(pos, end - pos);
      char* stop = nullptr;
      const float value = std::strtof(token.c_str(), &stop);  // correctly rounded to float32
      if (stop != token.c_str() + token.size())
        throw InputError(fmt::format("{}:{}: '{}' is not a number", source, number, token));
      row.values.push_back(value);
      pos = end;
    }
    if (row.values.empty()) continue;
    if (int(row.values.size()) != columns)
      throw InputError(fmt::format("{}:{}: expected {} numbers, found {}", source, number, columns,
                                   row.values.size()));
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<InputRow> readRowsFrom(const std::string& path, int columns) {
  if (path == "-") return readRows(std::cin, "<stdin>", columns);
  std::ifstream file(path);
  if (!file) throw InputError(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
  return readRows(file, path, columns);
}

}  // namespace envmap::cli
