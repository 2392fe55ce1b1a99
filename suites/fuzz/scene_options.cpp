// libFuzzer: what `scene` accepts as options, on any bytes: the error budget (parseBudget) and
// the validators of its numbers (wholeIn, numberIn). Each must refuse or accept, never crash,
// and what they accept must be a finite, in-range number: no NaN budget, no "0x1" level.
#include <cmath>
#include <cstdlib>
#include <string>

#include "options.hpp"
#include "scenes.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string why;
  if (const auto budget = envmap::parseBudget(text, why))
    if (!std::isfinite(budget->limit) || budget->limit < 0.0) __builtin_trap();
  std::string level = text;
  if (envmap::cli::wholeIn(0, 6)(level).empty()) {
    if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) __builtin_trap();
    if (std::strtoull(text.c_str(), nullptr, 10) > 6) __builtin_trap();
  }
  std::string fov = text;
  if (envmap::cli::numberIn(1.0, 150.0)(fov).empty()) {
    const double v = std::strtod(text.c_str(), nullptr);
    if (!std::isfinite(v) || v < 1.0 || v > 150.0) __builtin_trap();
  }
  return 0;
}
