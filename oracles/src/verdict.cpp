#include "envmap/verdict.hpp"

#include <array>

namespace envmap {

std::string_view verdictName(Verdict v) {
  static constexpr std::array<std::string_view, kVerdictCount> kNames = {
      "exact", "allowed", "quality-warning", "fail", "undefined"};
  return kNames[int(v)];
}

}  // namespace envmap
