// The classes a sample's result can fall in, shared by every oracle.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace envmap {

enum class Verdict : uint8_t {
  Exact,           // equals the exact reference (rounded to float32 where it is a float)
  Allowed,         // differs, but within the strict tier: Pass
  QualityWarning,  // outside the strict tier, inside what the spec text allows
  Fail,            // outside the spec tier
  Undefined,       // the spec leaves this input undefined: characterized, never judged
};
constexpr int kVerdictCount = 5;

std::string_view verdictName(Verdict v);
std::optional<Verdict> verdictFromName(std::string_view name);

// Two named precision tiers of one precision struct (see cube.hpp, vector_acceptance.hpp).
template <typename Precision>
struct Tiers {
  Precision strict = Precision::strict();
  Precision spec = Precision::spec();
};

// Exact when `exact`; else the first tier that accepts; else Fail.
inline Verdict classify(bool exact, bool strictOk, bool specOk) {
  if (exact) return Verdict::Exact;
  if (strictOk) return Verdict::Allowed;
  return specOk ? Verdict::QualityWarning : Verdict::Fail;
}

}  // namespace envmap
