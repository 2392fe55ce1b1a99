// What the batch kernels (batch.cpp, batch_filter.cpp, batch_depth.cpp) share: blocks of
// kBlock samples in columns, branch-free pieces the vectorizer turns into blends, and face
// selection without branches. The files are built without trapping math (CMakeLists.txt).
#pragma once

#include <cmath>

#include "envmap/float_bits.hpp"

namespace envmap::batch {

#define ENVMAP_KERNEL __attribute__((target_clones("avx2", "default")))

constexpr int kBlock = 256;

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

// selectFace and Table 8.19 as faceCoord evaluates them, on doubles (the floats, exactly) and
// without branches: selects as arithmetic on 0/1 flags (exact: one term is the value, the
// others zero). face in Face's order, m the major magnitude, o1 and o2 the other two.
struct OnFaceColumns {
  double face, m, sc, tc, o1, o2;
};
inline OnFaceColumns onFace(double x, double y, double z) {
  const double ax = std::fabs(x), ay = std::fabs(y), az = std::fabs(z);
  const double fz = flag((az >= ax) & (az >= ay)), fy = (1.0 - fz) * flag(ay >= ax);
  const double fx = 1.0 - fz - fy;
  const double m = maxOf(maxOf(ax, ay), az), major = fz * z + fy * y + fx * x;
  const double fneg = flag(major < 0.0);  // the sign bit, for every defined direction (m > 0)
  const double sign = 1.0 - 2.0 * fneg;
  return {4.0 * fz + 2.0 * fy + fneg,
          m,
          fx * (-sign * z) + fy * x + fz * (sign * x),
          fy * (sign * z) + (1.0 - fy) * -y,
          fz * ax + (1.0 - fz) * az,
          fy * ax + (1.0 - fy) * ay};
}

}  // namespace envmap::batch
