#include "envmap/batch.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <memory>

#include "envmap/ball.hpp"
#include "envmap/cube.hpp"
#include "envmap/float_bits.hpp"
#include "envmap/linear.hpp"

#include "batch_kernel.hpp"

namespace envmap {

using namespace batch;

namespace {

// One block of lookups in columns (D: direction x, y, z; T: the texel's four channels).
// exactTexelIndex (cube.hpp) is floor(u), u = 0.5 (sc / ma + 1) size, clamped to the face; so
// texel i is exact when i <= u < i + 1, that is sc size - (2i - size) ma >= 0 (unless i = 0)
// and sc size - (2i + 2 - size) ma < 0 (unless i = size - 1). Every product is exact in
// double (24-bit floats times integers under 2^28) and the sign of a difference of exact
// doubles is exact, so this decides what exactTexelIndex decides, without a division.
ENVMAP_KERNEL
void markExactTexelBlock(const float (*D)[kBlock], const float (*T)[kBlock], int n, int size,
                         uint8_t* exact) {
  const double n1 = double(size), last = double(size - 1);
  for (int s = 0; s < n; ++s) {
    const float x = D[0][s], y = D[1][s], z = D[2][s];
    const float ax = std::fabs(x), ay = std::fabs(y), az = std::fabs(z);
    // selectFace: z beats y and x, then y beats x; the sign bit picks the face.
    const bool zw = (az >= ax) & (az >= ay), yw = !zw & (ay >= ax), xw = !zw & !yw;
    const float m = pick(zw, az, pick(yw, ay, ax));
    const float major = pick(zw, z, pick(yw, y, x));
    const bool neg = bitsOf(major) >> 31;  // the sign bit
    const float face = float(2 * (2 * int(zw) + int(yw)) + int(neg));
    // Table 8.19 (cube.hpp), as faceCoord evaluates it.
    const float sc = pick(xw, pick(neg, z, -z), pick(yw, x, pick(neg, -x, x)));
    const float tc = pick(yw, pick(neg, -z, z), -y);
    // isDefinedDirection: finite, major axis at least FLT_MIN.
    const bool defined = finite(x) & finite(y) & finite(z) & (m >= float(kFloatMin));
    const float ti = T[1][s], tj = T[2][s];
    const bool onI = (ti >= 0.0f) & (ti <= float(last)), onJ = (tj >= 0.0f) & (tj <= float(last));
    const float ci = pick(onI, ti, 0.0f), cj = pick(onJ, tj, 0.0f);  // converted only in range
    const bool whole = onI & onJ & (float(int(ci)) == ti) & (float(int(cj)) == tj);
    const double i = ti, j = tj, md = m, su = double(sc) * n1, tv = double(tc) * n1;
    const bool inS = ((i == 0.0) | (su - (2.0 * i - n1) * md >= 0.0)) &
                     ((i == last) | (su - (2.0 * i + 2.0 - n1) * md < 0.0));
    const bool inT = ((j == 0.0) | (tv - (2.0 * j - n1) * md >= 0.0)) &
                     ((j == last) | (tv - (2.0 * j + 2.0 - n1) * md < 0.0));
    exact[s] = defined & (T[0][s] == face) & whole & inS & inT & (T[3][s] == 1.0f);
  }
}

}  // namespace

void markExactTexels(const glm::vec4* dirs, size_t dirStride, const glm::vec4* texels,
                     size_t texelStride, size_t n, int size, uint8_t* exact) {
  float D[3][kBlock], T[4][kBlock];
  const float* dirF = &dirs[0].x;
  const float* texF = &texels[0].x;
  for (size_t first = 0; first < n; first += kBlock) {
    const int m = int(std::min<size_t>(kBlock, n - first));
    for (int s = 0; s < m; ++s) {
      const float* dp = dirF + 4 * dirStride * (first + s);
      const float* tp = texF + 4 * texelStride * (first + s);
      for (int k = 0; k < 3; ++k) D[k][s] = dp[k];
      for (int k = 0; k < 4; ++k) T[k][s] = tp[k];
    }
    markExactTexelBlock(D, T, m, size, exact + first);
  }
}

namespace {

// One block of heatCells in columns (D: the directions, as doubles: exact), in faceCoord's
// double operations on onFace's face and coordinates.
ENVMAP_KERNEL
void heatCellBlock(const double (*D)[kBlock], int n, int bins, int* __restrict cell) {
  const double nb = double(bins);
  for (int s = 0; s < n; ++s) {
    const double x = D[0][s], y = D[1][s], z = D[2][s];
    const OnFaceColumns at = onFace(x, y, z);  // selectFace, Table 8.19
    const bool defined = (std::fabs(x) <= kFloatMax) & (std::fabs(y) <= kFloatMax) &
                         (std::fabs(z) <= kFloatMax) & (at.m >= kFloatMin);
    const double sb = 0.5 * (at.sc / at.m + 1.0) * nb, tb = 0.5 * (at.tc / at.m + 1.0) * nb;
    const double si = minOf(maxOf(floorOf(sb), 0.0), nb - 1.0);  // int() then clamped: the
    const double ti = minOf(maxOf(floorOf(tb), 0.0), nb - 1.0);  // same for s, t in [0, 1]
    cell[s] = defined ? int((at.face * nb + ti) * nb + si) : -1;
  }
}

}  // namespace

void heatCells(const glm::vec4* dirs, size_t dirStride, size_t n, int bins, int* cell) {
  double D[3][kBlock];
  for (size_t first = 0; first < n; first += kBlock) {
    const int m = int(std::min<size_t>(kBlock, n - first));
    for (int s = 0; s < m; ++s)
      for (int k = 0; k < 3; ++k) D[k][s] = dirs[(first + s) * dirStride][k];
    heatCellBlock(D, m, bins, cell + first);
  }
}

namespace {

// One block of vector samples, from first on, in columns of doubles: I, N and eta (I's w) as
// probe.hpp lays them out, and the result returned. load() gives the block's sample count.
struct VectorColumns {
  double I[3][kBlock], N[3][kBlock], E[kBlock], G[3][kBlock];
  int load(const glm::vec4* in, const glm::vec4* got, size_t gotStride, size_t first, size_t n) {
    const int m = int(std::min<size_t>(kBlock, n - first));
    const float* inF = &in[0].x;
    const float* gotF = &got[0].x;
    for (int s = 0; s < m; ++s) {
      for (int k = 0; k < 3; ++k) {
        I[k][s] = inF[8 * (first + s) + k];
        N[k][s] = inF[8 * (first + s) + 4 + k];
        G[k][s] = gotF[4 * gotStride * (first + s) + k];
      }
      E[s] = inF[8 * (first + s) + 3];
    }
    return m;
  }
};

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
  VectorColumns v;
  int64_t classes[kBlock];
  for (size_t first = 0; first < n; first += kBlock) {
    const int m = v.load(in, got, gotStride, first, n);
    classifyReflectBlock(v.I, v.N, v.G, m, strictRoundUlps, specRoundUlps, classes, units + first,
                         ulps + first);
    std::copy(classes, classes + m, cls + first);
  }
}

namespace {

// refractFloor's (vector_acceptance.cpp) constants for one tier: roundUlps, and the factor of
// sqrt(k) for its own relative error.
struct FloorScale {
  double round, root;
  explicit FloorScale(const ArithmeticPrecision& p)
      : round(p.roundUlps),
        root((1.0 + p.divUlps * p.ulpScale * 0x1p-23) /
                 (1.0 - p.invSqrtUlps * p.ulpScale * 0x1p-23) -
             1.0) {}
};

// One block of refract samples in columns of doubles (E: eta), as classifyReflectBlock.
ENVMAP_KERNEL
void classifyRefractBlock(const double (*I)[kBlock], const double (*N)[kBlock], const double* E,
                          const double (*G)[kBlock], int n, FloorScale strict, FloorScale spec,
                          double* __restrict cls, double* __restrict units,
                          double* __restrict ulps) {
  constexpr double kLimit = 0x1p20;  // quickJudgeRefract's bound on the inputs
  for (int s = 0; s < n; ++s) {
    // refractCentre (vector_acceptance.cpp).
    const double e = E[s];
    const double d = (N[0][s] * I[0][s] + N[1][s] * I[1][s]) + N[2][s] * I[2][s];
    const double k = 1.0 - (e * e) * (1.0 - d * d);
    const double root = std::sqrt(std::max(k, 0.0));
    const double v = e * d + root;
    const double ulpV = ulpF32(std::fabs(v)), rootS = root * strict.root, rootP = root * spec.root;
    double worstUnits = 0.0, worstErr = 0.0, largest = 0.0, inexact = 0.0, outside = -1.0,
           gotSum = 0.0;
    // isDefinedVectorInput, and inputs small enough for the balls (quickJudgeRefract): each
    // |input| <= 2^20, which NaN fails.
    double bounded = flag(std::fabs(e) <= kLimit);
#pragma GCC unroll 3
    for (int c = 0; c < 3; ++c) {
      const double t = e * I[c][s] - v * N[c][s], nc = std::fabs(N[c][s]);
      const double err = std::fabs(G[c][s] - t);
      // refractFloor: the same sum for both tiers, scaled by each one's roundUlps.
      const double ulpSum = ulpF32(std::fabs(e * I[c][s])) + ulpF32(std::fabs(v * nc)) +
                            ulpF32(std::fabs(t)) + nc * ulpV;
      const double fS = strict.round * ulpSum + nc * rootS, fP = spec.round * ulpSum + nc * rootP;
      outside = std::max(outside, err - fS);  // the sign of a difference is exact
      worstUnits = std::max(worstUnits, err / fP);
      inexact = std::max(inexact, std::fabs(double(float(t)) - G[c][s]));
      worstErr = std::max(worstErr, err);
      largest = std::max(largest, std::fabs(t));
      bounded *= flag(std::fabs(I[c][s]) <= kLimit) * flag(nc <= kLimit);
      gotSum += std::fabs(G[c][s]);  // NaN and Inf stick
    }
    bounded *= flag(gotSum <= 0x1p130);
    const double zero = flag(gotSum == 0.0), refracts = flag(k >= 0.0);
    const double exact = flag(inexact == 0.0), inside = flag(outside <= 0.0);
    // k < 0: only the zero vector is settled (exact); k >= 0: an exact or strictly close vector.
    cls[s] = bounded * ((1.0 - refracts) * zero +
                        refracts * (1.0 - zero) * (exact + 2.0 * (1.0 - exact) * inside));
    units[s] = worstUnits;                              // read only for class 2
    ulps[s] = refracts * (worstErr / ulpF32(largest));  // 0 past the critical angle
  }
}

}  // namespace

void classifyRefracts(const glm::vec4* in, const glm::vec4* got, size_t gotStride, size_t n,
                      const ArithmeticPrecision& strict, const ArithmeticPrecision& spec,
                      uint8_t* cls, double* units, double* ulps) {
  VectorColumns v;
  double classes[kBlock];
  const FloorScale s(strict), p(spec);
  for (size_t first = 0; first < n; first += kBlock) {
    const int m = v.load(in, got, gotStride, first, n);
    classifyRefractBlock(v.I, v.N, v.E, v.G, m, s, p, classes, units + first, ulps + first);
    for (int k = 0; k < m; ++k) cls[first + k] = uint8_t(classes[k]);
  }
}

}  // namespace envmap
