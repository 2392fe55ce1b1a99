#include "envmap/verdict.hpp"

#include <array>

namespace envmap {

namespace {
constexpr std::array<std::string_view, kVerdictCount> kNames = {
    "exact", "allowed", "quality-warning", "fail", "undefined"};
}  // namespace

std::string_view verdictName(Verdict v) {
  return kNames[int(v)];
}

std::optional<Verdict> verdictFromName(std::string_view name) {
  for (int v = 0; v < kVerdictCount; ++v)
    if (kNames[v] == name) return Verdict(v);
  return std::nullopt;
}

}  // namespace envmap
