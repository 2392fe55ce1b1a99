#include "input.hpp"

#include <unistd.h>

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
      const std::optional<float> value = parseNumber(token);
      if (!value)
        throw InputError(fmt::format("{}:{}: {} is not a number", source, number, shown(token)));
      row.values.push_back(*value);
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
  checkInFile(path, "input");
  std::ifstream file(path);
  if (!file) throw InputError(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
  return readRows(file, path, columns);
}

std::string trim(std::string_view s) {
  const size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : std::string(s.substr(a, b - a + 1));
}

std::optional<float> parseNumber(const std::string& token) {
  char* stop = nullptr;
  const float value = std::strtof(token.c_str(), &stop);  // correctly rounded to float32
  if (token.empty() || stop != token.c_str() + token.size()) return std::nullopt;
  return value;
}

std::string shown(std::string_view text) {
  constexpr size_t kMax = 40;
  std::string out = "'";
  for (size_t k = 0; k < text.size() && k < kMax; ++k) {
    const unsigned char c = static_cast<unsigned char>(text[k]);
    if (c < 0x20 || c >= 0x7f)
      out += fmt::format("\\x{:02x}", c);
    else
      out += char(c);
  }
  out += text.size() > kMax ? fmt::format("'... ({} bytes)", text.size()) : "'";
  return out;
}

namespace {

// Checked before any work, not after it: a folder that cannot be written in (read-only, no
// permission) is named now, with the reason.
void checkWritable(const std::filesystem::path& folder, const std::filesystem::path& given,
                   const char* option) {
  if (::access(folder.c_str(), W_OK) != 0)
    throw InputError(fmt::format("{} {}: cannot write in {}: {}", option, given.string(),
                                 folder.string(), std::strerror(errno)));
}

}  // namespace

void checkOutDir(const std::filesystem::path& dir, const char* option) {
  namespace fs = std::filesystem;
  if (dir.empty()) throw InputError(fmt::format("{}: an empty path is not a folder", option));
  bool writable = false;  // checked on the nearest folder that exists
  for (fs::path p = fs::absolute(dir); !p.empty(); p = p.parent_path()) {
    std::error_code ec;
    if (fs::exists(p, ec) && !fs::is_directory(p, ec))
      throw InputError(
          fmt::format("{} {}: {} is a file, not a folder", option, dir.string(), p.string()));
    if (!writable && fs::is_directory(p, ec)) {
      checkWritable(p, dir, option);
      writable = true;
    }
    if (p == p.parent_path()) break;
  }
}

void createOutDir(const std::filesystem::path& dir, const char* option) {
  checkOutDir(dir, option);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw InputError(fmt::format("{} {}: cannot create: {}", option, dir.string(), ec.message()));
}

void checkOutFile(const std::filesystem::path& file, const char* option) {
  namespace fs = std::filesystem;
  if (file.empty()) throw InputError(fmt::format("{}: an empty path is not a file", option));
  if (fs::is_directory(file))
    throw InputError(fmt::format("{} {}: is a folder, not a file", option, file.string()));
  const fs::path parent = fs::absolute(file).parent_path();
  if (!fs::is_directory(parent))
    throw InputError(
        fmt::format("{} {}: the folder {} does not exist", option, file.string(), parent.string()));
  checkWritable(parent, file, option);
}

void checkInFile(const std::filesystem::path& file, const char* what) {
  namespace fs = std::filesystem;
  if (fs::is_directory(file))
    throw InputError(fmt::format("{} {}: is a folder, not a file", what, file.string()));
  if (!fs::exists(file))
    throw InputError(fmt::format("{}: cannot open: {} does not exist", file.string(), what));
}

}  // namespace envmap::cli
