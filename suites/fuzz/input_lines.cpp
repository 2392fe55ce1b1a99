// libFuzzer: the input-line parser (cli/input.hpp) on any bytes. It must answer rows or an
// InputError, never crash; the first byte picks the number of columns.
#include <sstream>
#include <string>

#include "input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const int columns = 3 + data[0] % 5;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  try {
    for (const envmap::cli::InputRow& row : envmap::cli::readRows(in, "fuzz", columns))
      if (int(row.values.size()) != columns) __builtin_trap();
  } catch (const envmap::cli::InputError&) {
  }
  return 0;
}
