#include "envmap/batch.hpp"

#include <algorithm>
#include <cmath>

#include "envmap/cube.hpp"
#include "envmap/float_bits.hpp"

namespace envmap {

#define ENVMAP_KERNEL __attribute__((target_clones("avx2", "default")))

namespace {

// Branch-free pieces: bitwise & instead of &&, selects the compiler turns into blends.
inline bool finite(float x) {
  return std::fabs(x) <= 0x1.fffffep127f;
}  // false for NaN
inline float pick(bool c, float a, float b) {
  return c ? a : b;
}
}  // namespace

ENVMAP_KERNEL
void markExactTexels(const glm::vec4* dirs, size_t dirStride, const glm::vec4* texels,
                     size_t texelStride, size_t n, int size, uint8_t* exact) {
  const float* dirF = &dirs[0].x;
  const float* texF = &texels[0].x;
  for (size_t s = 0; s < n; ++s) {
    const float* dp = dirF + 4 * dirStride * s;
    const float* tp = texF + 4 * texelStride * s;
    const glm::vec4 d(dp[0], dp[1], dp[2], dp[3]), t(tp[0], tp[1], tp[2], tp[3]);
    const float ax = std::fabs(d.x), ay = std::fabs(d.y), az = std::fabs(d.z);
    // selectFace: z beats y and x, then y beats x; the sign bit picks the face.
    const bool zw = (az >= ax) & (az >= ay), yw = !zw & (ay >= ax), xw = !zw & !yw;
    const float m = pick(zw, az, pick(yw, ay, ax));
    const float major = pick(zw, d.z, pick(yw, d.y, d.x));
    const bool neg = bitsOf(major) >> 31;  // the sign bit
    const int face = 2 * (2 * int(zw) + int(yw)) + int(neg);
    // Table 8.19 (cube.hpp), as faceCoord evaluates it.
    const float sc = pick(xw, pick(neg, d.z, -d.z), pick(yw, d.x, pick(neg, -d.x, d.x)));
    const float tc = pick(yw, pick(neg, -d.z, d.z), -d.y);
    const int i = exactTexelIndex(sc, m, size), j = exactTexelIndex(tc, m, size);
    // isDefinedDirection: finite, major axis at least FLT_MIN.
    const bool defined = finite(d.x) & finite(d.y) & finite(d.z) & (m >= float(kFloatMin));
    exact[s] =
        defined & (t.x == float(face)) & (t.y == float(i)) & (t.z == float(j)) & (t.w == 1.0f);
  }
}

namespace {

constexpr int kBlock = 256;

// One block of reflect samples in columns of doubles (the vectorizer wants unit strides and no
// bools: flags are computed as numbers).
ENVMAP_KERNEL
void classifyReflectBlock(const double (*I)[kBlock], const double (*N)[kBlock],
                          const double (*G)[kBlock], int n, double strictRoundUlps,
                          double specRoundUlps, int64_t* cls, double* units, double* ulps) {
  for (int s = 0; s < n; ++s) {
    // reflectCentre (vector_acceptance.cpp).
    const double p0 = N[0][s] * I[0][s], p1 = N[1][s] * I[1][s], p2 = N[2][s] * I[2][s];
    const double d = (p0 + p1) + p2, d2 = 2.0 * d;
    // floorUlps (vector_acceptance.cpp).
    const double dot = ulpF32(d) + ulpF32(p0) + ulpF32(p1) + ulpF32(p2);
    double worstUnits = 0.0, worstErr = 0.0, largest = 0.0, inexact = 0.0, outside = -1.0,
           sum = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double c = I[k][s] - d2 * N[k][s], n3 = std::fabs(N[k][s]);
      const double err = std::fabs(G[k][s] - c);
      const double f = ulpF32(c) + ulpF32(d2 * n3) + 2.0 * n3 * dot;
      inexact = std::max(inexact, std::fabs(double(float(c)) - G[k][s]));
      outside = std::max(outside, err - strictRoundUlps * f);
      sum += std::fabs(I[k][s]) + std::fabs(N[k][s]) + std::fabs(G[k][s]);  // NaN, Inf stick
      worstUnits = std::max(worstUnits, err / (specRoundUlps * f));
      worstErr = std::max(worstErr, err);
      largest = std::max(largest, std::fabs(c));
    }
    const int64_t exact = inexact == 0.0, inside = outside <= 0.0, defined = sum <= 0x1p130;
    cls[s] = defined * (exact + 2 * (1 - exact) * inside);  // 0, 1 or 2
    units[s] = worstUnits;                                  // read only for class 2
    ulps[s] = worstErr / ulpF32(largest);                   // normwise, as the scalar oracle
  }
}

}  // namespace

void classifyReflects(const glm::vec4* in, const glm::vec4* got, size_t gotStride, size_t n,
                      double strictRoundUlps, double specRoundUlps, uint8_t* cls, double* units,
                      double* ulps) {
  double I[3][kBlock], N[3][kBlock], G[3][kBlock];
  int64_t classes[kBlock];
  const float* inF = &in[0].x;
  const float* gotF = &got[0].x;
  for (size_t first = 0; first < n; first += kBlock) {
    const int m = int(std::min<size_t>(kBlock, n - first));
    for (int s = 0; s < m; ++s)
      for (int k = 0; k < 3; ++k) {
        I[k][s] = inF[8 * (first + s) + k];
        N[k][s] = inF[8 * (first + s) + 4 + k];
        G[k][s] = gotF[4 * gotStride * (first + s) + k];
      }
    classifyReflectBlock(I, N, G, m, strictRoundUlps, specRoundUlps, classes, units + first,
                         ulps + first);
    std::copy(classes, classes + m, cls + first);
  }
}

}  // namespace envmap
