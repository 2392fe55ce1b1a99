// Float32 facts the oracles measure with: bit patterns, ULP sizes, ULP distances.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace envmap {

constexpr double kFloatMin = 0x1p-126;        // smallest normal float32
constexpr double kFloatMax = 0x1.fffffep127;  // largest finite float32
constexpr double kFloatDenormMin = 0x1p-149;  // smallest denormal float32

inline uint32_t bitsOf(float f) {
  return std::bit_cast<uint32_t>(f);
}
inline float floatOf(uint32_t b) {
  return std::bit_cast<float>(b);
}

// The float32 ULP at magnitude m: 2^(e-23) where 2^e <= |m| < 2^(e+1); 2^-149 below FLT_MIN;
// +inf for an infinite or NaN m. Computed on the double's exponent bits, branch-free.
inline double ulpF32(double m) {
  const double pow2 = std::bit_cast<double>(std::bit_cast<uint64_t>(m) & 0x7ff0000000000000ull);
  return std::max(pow2 * 0x1p-23, kFloatDenormMin);
}

// floor(u) as an int, for |u| < 2^31: a truncation and a correction. Baseline x86-64 has no
// rounding instruction, so std::floor is a library call; the hot paths use this instead.
inline int floorToInt(double u) {
  const int i = static_cast<int>(u);
  return i - (double(i) > u);
}

// True for a nonzero float32 that is denormal (a GPU may flush it to zero, GLSL 4.60 §4.7.1).
inline bool isDenormal(float f) {
  return f != 0.0f && std::fabs(f) < static_cast<float>(kFloatMin);
}

// Float32 values as integers ordered like the reals: -0 and +0 both map to 0, each step of 1
// is one ULP. NaN has no place on this line; callers test for it first.
inline int64_t orderedF32(float f) {
  const int64_t i = static_cast<int32_t>(bitsOf(f));
  return i < 0 ? int64_t{INT32_MIN} - i : i;
}
inline float fromOrderedF32(int64_t o) {
  return floatOf(static_cast<uint32_t>(static_cast<int32_t>(o < 0 ? int64_t{INT32_MIN} - o : o)));
}

// ULP steps between a and b (0 when equal; +0 and -0 are equal). NaN gives UINT32_MAX.
inline uint32_t ulpDistance(float a, float b) {
  if (std::isnan(a) || std::isnan(b)) return UINT32_MAX;
  const int64_t d = orderedF32(a) - orderedF32(b);
  return static_cast<uint32_t>(std::min<int64_t>(d < 0 ? -d : d, UINT32_MAX));
}

// The float32 k ULP steps away from f (k may be negative), crossing zero as the ordered
// integers do and stopping at +-inf. Generators and tests use it to step towards or past a bound.
inline float stepUlps(float f, int64_t k) {
  constexpr int64_t kInf = 0x7f800000;  // orderedF32(+inf)
  return fromOrderedF32(std::clamp<int64_t>(orderedF32(f) + k, -kInf, kInf));
}

}  // namespace envmap
