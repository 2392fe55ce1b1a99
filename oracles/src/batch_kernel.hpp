// What the batch kernels (batch.cpp, batch_filter.cpp, batch_mip.cpp, batch_depth.cpp) share:
// blocks of kBlock samples in columns, branch-free pieces the vectorizer turns into blends, and
// face selection without branches. The files are built without trapping math (CMakeLists.txt).
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "envmap/float_bits.hpp"

namespace envmap::batch {

#define ENVMAP_KERNEL __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))

// Samples a block: 64 keeps a kernel's columns (the trilinear kernels' up to about 50 rows of
// doubles) in the first-level cache; 256 judged the trilinear bench rows about 1.6 times slower
// and 32 about 1.2 times (bench --stage compute, 4M samples), the others alike or a little.
constexpr int kBlock = 64;
// The widest vector's doubles (AVX-512's 8): a kernel given a multiple of it runs no scalar
// remainder.
constexpr int kLanes = 8;
inline int padded(int n) {
  return std::min(kBlock, (n + kLanes - 1) / kLanes * kLanes);
}

// Branch-free pieces: bitwise & instead of &&, selects the compiler turns into blends.
inline bool finite(float x) {
  return std::fabs(x) <= 0x1.fffffep127f;
}  // false for NaN
inline float pick(bool c, float a, float b) {
  return c ? a : b;
}
inline double flag(bool c) {  // a flag as a number, 0 or 1
  return c ? 1.0 : 0.0;
}

// floor(u), the value floorToInt gives for |u| < 2^31: one instruction from SSE4.1 on, which
// the AVX2 build vectorizes (a truncation and a correction defeat its if-conversion).
inline double floorOf(double u) {
  return std::floor(u);
}
inline double maxOf(double a, double b) {  // std::max and std::min, by value
  return a < b ? b : a;
}
inline double minOf(double a, double b) {
  return b < a ? b : a;
}

// A direction's defined-ness as a flag (isDefinedDirection: finite, major magnitude m at least
// FLT_MIN).
inline double definedFlag(double x, double y, double z, double m) {
  return flag((std::fabs(x) <= kFloatMax) & (std::fabs(y) <= kFloatMax) &
              (std::fabs(z) <= kFloatMax) & (m >= kFloatMin));
}

// selectFace's choice as 0/1 flags (fx, fy, fz: the major axis) and the major component's sign,
// for every defined direction; m the major magnitude. Table 8.19's numerators of any vector v
// under that choice: sc, tc, and rc (the major axis's component, signed as the face).
struct FaceChoice {
  double fx, fy, fz, fneg, sign, m;
  double sNumerator(double x, double /*y*/, double z) const {
    return fx * (-sign * z) + fy * x + fz * (sign * x);
  }
  double tNumerator(double /*x*/, double y, double z) const {
    return fy * (sign * z) + (1.0 - fy) * -y;
  }
  double rNumerator(double x, double y, double z) const {
    return sign * (fz * z + fy * y + fx * x);
  }
};
inline FaceChoice faceChoice(double x, double y, double z) {
  const double ax = std::fabs(x), ay = std::fabs(y), az = std::fabs(z);
  const double fz = flag((az >= ax) & (az >= ay)), fy = (1.0 - fz) * flag(ay >= ax);
  const double fx = 1.0 - fz - fy;
  const double major = fz * z + fy * y + fx * x;
  const double fneg = flag(major < 0.0);  // the sign bit, for every defined direction (m > 0)
  return {fx, fy, fz, fneg, 1.0 - 2.0 * fneg, maxOf(maxOf(ax, ay), az)};
}

// selectFace and Table 8.19 as faceCoord evaluates them, on doubles (the floats, exactly) and
// without branches: selects as arithmetic on 0/1 flags (exact: one term is the value, the
// others zero). face in Face's order, m the major magnitude, o1 and o2 the other two.
struct OnFaceColumns {
  double face, m, sc, tc, o1, o2;
};
inline OnFaceColumns onFace(double x, double y, double z) {
  const FaceChoice c = faceChoice(x, y, z);
  const double ax = std::fabs(x), ay = std::fabs(y), az = std::fabs(z);
  return {4.0 * c.fz + 2.0 * c.fy + c.fneg,
          c.m,
          c.sNumerator(x, y, z),
          c.tNumerator(x, y, z),
          c.fz * ax + (1.0 - c.fz) * az,
          c.fy * ax + (1.0 - c.fy) * ay};
}

// A mip level's size, levelSize's max(size >> level, 1) for a whole level in a double: 2^-level
// built from its exponent bits (level + 2^52 holds level in its low bits), as integer
// operations that vectorize.
inline double levelSizeOf(double size, double level) {
  const int64_t l = std::bit_cast<int64_t>(level + 0x1p52) - 0x4330000000000000;
  const double floored = std::floor(size * std::bit_cast<double>((1023 - l) << 52));
  return floored > 1.0 ? floored : 1.0;
}

}  // namespace envmap::batch
