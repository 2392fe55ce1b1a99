#include "envmap/batch.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <memory>

#include "envmap/ball.hpp"
#include "envmap/cube.hpp"
#include "envmap/float_bits.hpp"
#include "envmap/linear.hpp"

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
inline double flag(bool c) {  // a flag as a number, 0 or 1
  return c ? 1.0 : 0.0;
}
}  // namespace

namespace {

constexpr int kBlock = 256;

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

namespace {

// quickJudgeLinear's constants for one tier.
struct LinearScale {
  double e, weight, tie, valueUlps;
  LinearScale(const LinearPrecision& p, int size)
      : e(p.coordError * size),
        weight(p.weightError),
        tie(1.0 - p.faceTie),
        valueUlps(p.valueUlps) {}
};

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

// One tier's box on an inner quad (quickJudgeLinear): the footprint inside the quad, the
// weights' snapping, the blend's slack; ok = 0 where the footprint leaves the quad.
struct TierBox {
  double ok, slack, loI, hiI, loJ, hiJ;
};
inline TierBox tierBox(LinearScale p, double u, double v, double i0, double j0, double largest) {
  const double ok = flag((floorOf(u - p.e) == i0) & (floorOf(u + p.e) == i0) &
                         (floorOf(v - p.e) == j0) & (floorOf(v + p.e) == j0));
  const double a0 = minOf(maxOf(u - p.e - i0, 0.0), 1.0), a1 = minOf(maxOf(u + p.e - i0, 0.0), 1.0);
  const double b0 = minOf(maxOf(v - p.e - j0, 0.0), 1.0), b1 = minOf(maxOf(v + p.e - j0, 0.0), 1.0);
  const double slack = p.valueUlps * ulpF32(largest);
  return {ok,
          slack,
          (i0 + maxOf(0.0, a0 - p.weight)) - slack,
          (i0 + minOf(1.0, a1 + p.weight)) + slack,
          (j0 + maxOf(0.0, b0 - p.weight)) - slack,
          (j0 + minOf(1.0, b1 + p.weight)) + slack};
}

// One channel of verdictFrom (linear.cpp): the exact blend x, the strict box [sLo, sHi] and
// the spec box [pLo, pHi] against the value g returned; the flags and units accumulate.
struct ChannelVerdict {
  double exact, inStrict, units;
};
inline ChannelVerdict addChannel(ChannelVerdict c, double g, double x, double sLo, double sHi,
                                 double pLo, double pHi) {
  const double err = std::fabs(g - x), half = maxOf(pHi - x, x - pLo);
  return {c.exact * flag(double(float(x)) == g), c.inStrict * flag((g >= sLo) & (g <= sHi)),
          maxOf(c.units, err / half)};  // 0 where err is: half > 0 (the slack)
}

// One block of LINEAR lookups of the texel-id cube in columns of doubles (D: direction, G: the
// blend returned), computing what quickJudgeLinear (linear.cpp) computes, in its order.
ENVMAP_KERNEL
void classifyLinearBlock(const double (*D)[kBlock], const double (*G)[kBlock], int n, int size,
                         LinearScale strict, LinearScale spec, double* __restrict cls,
                         double* __restrict units, double* __restrict texels) {
  const double n1 = double(size);
  for (int s = 0; s < n; ++s) {
    const double x = D[0][s], y = D[1][s], z = D[2][s];
    const double ax = std::fabs(x), ay = std::fabs(y), az = std::fabs(z);
    const auto [face, m, sc, tc, o1, o2] = onFace(x, y, z);  // selectFace, Table 8.19
    // isDefinedDirection; no other face within either tier's tie.
    double ok = flag((ax <= kFloatMax) & (ay <= kFloatMax) & (az <= kFloatMax) & (m >= kFloatMin));
    ok *= flag((o1 < m * spec.tie) & (o1 < m * strict.tie) & (o2 < m * spec.tie) &
               (o2 < m * strict.tie));
    const double u = 0.5 * (sc / m + 1.0) * n1 - 0.5, v = 0.5 * (tc / m + 1.0) * n1 - 0.5;
    const double i0 = floorOf(u), j0 = floorOf(v);  // NaN fails the comparisons below
    ok *= flag((i0 >= 0.0) & (j0 >= 0.0) & (i0 + 1.0 < n1) & (j0 + 1.0 < n1));
    const double largest = maxOf(maxOf(maxOf(face, i0 + 1.0), j0 + 1.0), 1.0);
    const double exI = i0 + (u - i0), exJ = j0 + (v - j0);
    const TierBox bs = tierBox(strict, u, v, i0, j0, largest),
                  bp = tierBox(spec, u, v, i0, j0, largest);
    ok *= bs.ok * bp.ok;
    // verdictFrom; a NaN fails every comparison, so it is never settled.
    ChannelVerdict c{1.0, 1.0, 0.0};
    c = addChannel(c, G[0][s], face, face - bs.slack, face + bs.slack, face - bp.slack,
                   face + bp.slack);
    c = addChannel(c, G[1][s], exI, bs.loI, bs.hiI, bp.loI, bp.hiI);
    c = addChannel(c, G[2][s], exJ, bs.loJ, bs.hiJ, bp.loJ, bp.hiJ);
    c = addChannel(c, G[3][s], 1.0, 1.0 - bs.slack, 1.0 + bs.slack, 1.0 - bp.slack, 1.0 + bp.slack);
    cls[s] = ok * (c.exact + 2.0 * (1.0 - c.exact) * c.inStrict);
    units[s] = c.units;
    texels[s] = maxOf(std::fabs(G[1][s] - exI), std::fabs(G[2][s] - exJ));
  }
}

// One block of textureLod samples in columns (D: P and lambda; G: the readback), each step as
// acceptMip (lod.cpp) and quickMip (mip_judge.cpp) take it, in the same double operations:
// lambda' = lod + bias, d' = level_base + clamp(clamp(lambda', min, max), 0, q), the windows
// widened by the tier's lambda error and (LINEAR) delta step; the texel index of each level
// floor(u) checked exactly as markExactTexelBlock checks it (a candidate that fails is left
// to the scalar look).
// (linear is a template parameter: a select on a loop-invariant bool does not vectorize.)
template <bool linear>
inline __attribute__((always_inline)) void mipLodBlock(
    const double (*D)[kBlock], const double (*G)[kBlock], int n, const MipSampler& ms,
    const LodPrecision& strict, const LodPrecision& spec, double* classes, double* units) {
  // Locals, so that the stores cannot alias them.
  const double base = ms.base, top = ms.top, q = ms.top - ms.base, minLod = ms.minLod,
               maxLod = ms.maxLod, bias = ms.bias, size = ms.size;
  const double sErr = strict.lodError, sStep = strict.fractionStep, pErr = spec.lodError,
               pStep = spec.fractionStep;
  auto coordinate = [=](double l) {  // levelCoordinate (lod.cpp)
    const double c = l < minLod ? minLod : maxLod < l ? maxLod : l;
    return base + (c < 0.0 ? 0.0 : q < c ? q : c);
  };
  for (int s = 0; s < n; ++s) {
    // The floats as doubles (exact), so every operation below is on doubles.
    const double x = D[0][s], y = D[1][s], z = D[2][s], lod = D[3][s];
    const double ax = std::fabs(x), ay = std::fabs(y), az = std::fabs(z);
    const bool zw = (az >= ax) & (az >= ay), yw = !zw & (ay >= ax), xw = !zw & !yw;
    const double m = zw ? az : yw ? ay : ax;
    const double major = zw ? z : yw ? y : x;
    const bool neg = major < 0.0;  // the sign bit where defined (|major| >= FLT_MIN)
    const double face = 2.0 * (2.0 * flag(zw) + flag(yw)) + flag(neg);
    const double sc = xw ? (neg ? z : -z) : yw ? x : (neg ? -x : x);
    const double tc = yw ? (neg ? -z : z) : -y;
    // An infinite lambda is clamped to the chain; NaN is undefined.
    const bool defined = (std::fabs(x) <= 0x1.fffffep127) & (std::fabs(y) <= 0x1.fffffep127) &
                         (std::fabs(z) <= 0x1.fffffep127) & (m >= kFloatMin) & (lod == lod);
    const double lp = (defined ? lod : 0.0) + bias;  // lambda'
    const double sLo = coordinate(lp - sErr), sHi = coordinate(lp + sErr);
    const double exactD = coordinate(lp);
    const double exactLevel = std::ceil(exactD + 0.5) - 1.0;
    const double lo =
        linear ? std::max(base, sLo - sStep) : std::clamp(std::ceil(sLo + 0.5) - 1.0, base, top);
    const double hi =
        linear ? std::min(top, sHi + sStep) : std::clamp(std::floor(sHi + 0.5), base, top);
    const double d = G[3][s];
    const bool inWindow = (d >= lo) & (d <= hi) & (d >= base) & (d <= top);
    const double dd = inWindow ? d : base;  // a level in range, for the arithmetic below
    const double hiLevel = std::floor(dd), delta = dd - hiLevel;
    const bool blend = delta > 0.0;
    const bool levelOk = inWindow & (linear | !blend) & (!blend | (hiLevel + 1.0 <= top));
    // The reference texel at level hiLevel (size na), then the coarser level's (index halved).
    // 2^-hiLevel built from its exponent bits (hiLevel + 2^52 holds hiLevel in its low bits),
    // as integer operations that vectorize.
    const int64_t level = std::bit_cast<int64_t>(hiLevel + 0x1p52) - 0x4330000000000000;
    const double scale = std::bit_cast<double>((1023 - level) << 52);
    const double floored = std::floor(size * scale);
    const double na = floored > 1.0 ? floored : 1.0;  // levelSize
    const double md = m, su = sc * na, tv = tc * na, last = na - 1.0;
    const double u = 0.5 * (sc / md + 1.0) * na, v = 0.5 * (tc / md + 1.0) * na;
    const double fu = std::floor(u), fv = std::floor(v);
    const double i = std::min(std::max(fu, 0.0), last), j = std::min(std::max(fv, 0.0), last);
    const bool inS = ((i == 0.0) | (su - (2.0 * i - na) * md >= 0.0)) &
                     ((i == last) | (su - (2.0 * i + 2.0 - na) * md < 0.0));
    const bool inT = ((j == 0.0) | (tv - (2.0 * j - na) * md >= 0.0)) &
                     ((j == last) | (tv - (2.0 * j + 2.0 - na) * md < 0.0));
    const double bi = blend ? std::floor(i * 0.5) : i, bj = blend ? std::floor(j * 0.5) : j;
    const double slack = blend ? 0x1p-12 + 0x1p-20 * na : 0.0;
    const bool texOk = (std::fabs(G[1][s] - ((1.0 - delta) * i + delta * bi)) <= slack) &
                       (std::fabs(G[2][s] - ((1.0 - delta) * j + delta * bj)) <= slack);
    // Combined as numbers (selects between bools of doubles' compares do not vectorize).
    const double ok =
        flag(defined) * flag(G[0][s] == face) * flag(levelOk) * flag(inS) * flag(inT) * flag(texOk);
    const double fBlend = flag(blend);
    const double fExact =
        (1.0 - fBlend) * flag(linear ? d == double(float(exactD)) : d == exactLevel);
    classes[s] = ok * (fExact + 2.0 * fBlend);  // 1 exact, 2 a blend (allowed), 0 unsettled
    // levelUnits (mip_judge.cpp) for a blend: the distance from the exact d' over the room the
    // spec window leaves on that side, at most 1 inside it.
    const double cLo = coordinate(lp - pErr) - pStep, cHi = coordinate(lp + pErr) + pStep;
    const double pLo = cLo > base ? cLo : base, pHi = cHi < top ? cHi : top;
    const double gap = exactD < d ? d - exactD : exactD > d ? exactD - d : 0.0;
    const double room = exactD < d ? pHi - exactD : exactD - pLo;
    const double ratio = gap / (room > 0.0 ? room : 1.0);
    units[s] = gap == 0.0 ? 0.0 : (room > 0.0) & (ratio < 1.0) ? ratio : 1.0;
  }
}

ENVMAP_KERNEL
void mipLodBlockNearest(const double (*D)[kBlock], const double (*G)[kBlock], int n,
                        const MipSampler& ms, const LodPrecision& strict, const LodPrecision& spec,
                        double* classes, double* units) {
  mipLodBlock<false>(D, G, n, ms, strict, spec, classes, units);
}
ENVMAP_KERNEL
void mipLodBlockLinear(const double (*D)[kBlock], const double (*G)[kBlock], int n,
                       const MipSampler& ms, const LodPrecision& strict, const LodPrecision& spec,
                       double* classes, double* units) {
  mipLodBlock<true>(D, G, n, ms, strict, spec, classes, units);
}

}  // namespace

namespace {

// compareLinearTiers' constants (compare.cpp) for one tier: its footprint's reach in texels,
// its face tie, its filter slack.
struct CompareScale {
  double e, tie, slack;
  CompareScale(const LinearPrecision& p, int size)
      : e(p.coordError * size + p.weightError),
        tie(1.0 - p.faceTie),
        slack(p.valueUlps * 0x1p-23) {}
};

// comparePasses as flags: which of D_ref < D_t, =, > the compare function accepts (bits 0, 1,
// 2), in CompareOp's order: NEVER none, LESS <, EQUAL =, LEQUAL < =, GREATER >, NOTEQUAL < >,
// GEQUAL = >, ALWAYS all.
struct PassMask {
  double lt, eq, gt;
  explicit PassMask(CompareOp op)
      : lt(flag(int(op) & 1)), eq(flag(int(op) & 2)), gt(flag(int(op) & 4)) {}
  double passes(double ref, double depth) const {
    return lt * flag(ref < depth) + eq * flag(ref == depth) + gt * flag(ref > depth);
  }
};
static_assert(int(CompareOp::LessOrEqual) == 3 && int(CompareOp::NotEqual) == 5 &&
              int(CompareOp::GreaterOrEqual) == 6 && int(CompareOp::Always) == 7);

// DepthFormat::reference as a clamp to [lo, hi]: [0, 1] for a fixed-point format, no bounds for
// a float's (clamping to infinities changes nothing).
struct ReferenceBounds {
  double lo, hi;
  explicit ReferenceBounds(const DepthFormat& f)
      : lo(f.fixedBits ? 0.0 : -INFINITY), hi(f.fixedBits ? 1.0 : INFINITY) {}
};

// One block of LINEAR depth comparisons in columns (D: direction and reference; G: the result
// returned), computing what compareLinearTiers and the compare judge compute where the
// direction lies clearly on one face, the strict footprint in one quad of it and the spec
// footprint in inner quads of it (their taps on that face, none missing), in the same double
// operations: the taps' comparisons once (compareResults, each one way: a reference within a
// fixed-point step of a depth, or a denormal one, is left to the full judgement), the exact
// blend by the exact weights, the strict blend's extremes at the corners of its weights' box,
// the spec tier's range of the taps, each widened by its slack. In three passes, so that the
// first and the last vectorize: where each footprint lies and its taps' texels; their depths
// read from the table; the comparisons and the verdict.
constexpr int kCompareTaps = 13;  // the spec footprint's 3 x 3 texels, then quad (i0, j0)'s 4
struct CompareColumns {
  double u[kBlock], v[kBlock], i0[kBlock], j0[kBlock], ok[kBlock], dRef[kBlock];
  double spanI[kBlock], spanJ[kBlock];  // the spec footprint's quads in i and j less one: 0, 1
  int tap[kCompareTaps][kBlock];
  double depth[kCompareTaps][kBlock];
};

ENVMAP_KERNEL
void compareLinearGeometry(const double (*D)[kBlock], int n, int size, CompareScale strict,
                           CompareScale spec, double refLo, double refHi, CompareColumns& c) {
  const double n1 = double(size);
  for (int s = 0; s < n; ++s) {
    const double x = D[0][s], y = D[1][s], z = D[2][s], ref = D[3][s];
    const double ax = std::fabs(x), ay = std::fabs(y), az = std::fabs(z);
    const OnFaceColumns at = onFace(x, y, z);  // selectFace, Table 8.19
    const double face = at.face, m = at.m, sc = at.sc, tc = at.tc, o1 = at.o1, o2 = at.o2;
    // Defined (the judge's NaN reference too) and clear of the other faces (onClearFace).
    double ok = flag((ax <= kFloatMax) & (ay <= kFloatMax) & (az <= kFloatMax) & (m >= kFloatMin) &
                     (ref == ref));
    ok *= flag((o1 < m * spec.tie) & (o1 < m * strict.tie) & (o2 < m * spec.tie) &
               (o2 < m * strict.tie));
    ok *= 1.0 - flag((ref != 0.0) & (std::fabs(ref) < kFloatMin));  // a denormal reference
    const double u = 0.5 * (sc / m + 1.0) * n1 - 0.5, v = 0.5 * (tc / m + 1.0) * n1 - 0.5;
    const double i0 = floorOf(u), j0 = floorOf(v);
    // The strict footprint within quad (i0, j0) (withinQuad); the spec one reaching quads
    // [qa, qb] x [qc, qd] (forEachReachableQuad's), all inner: their taps texels
    // [qa, qb + 1] x [qc, qd + 1], at most 3 x 3.
    ok *= flag((floorOf(u - strict.e) == i0) & (floorOf(u + strict.e) == i0) &
               (floorOf(v - strict.e) == j0) & (floorOf(v + strict.e) == j0));
    const double qa = floorOf(u - spec.e), qb = floorOf(u + spec.e);
    const double qc = floorOf(v - spec.e), qd = floorOf(v + spec.e);
    ok *= flag((qa >= 0.0) & (qc >= 0.0) & (qb + 2.0 <= n1) & (qd + 2.0 <= n1) & (qb - qa <= 1.0) &
               (qd - qc <= 1.0));
    c.u[s] = u, c.v[s] = v, c.i0[s] = i0, c.j0[s] = j0, c.ok[s] = ok;
    c.spanI[s] = qb - qa, c.spanJ[s] = qd - qc;
    c.dRef[s] = minOf(maxOf(ref, refLo), refHi);  // DepthFormat::reference
    // Each tap's texel, clamped to the face (where the sample is not settled, any texel).
    auto texel = [&](double i, double j) {
      const double ci = minOf(maxOf(0.0, i), n1 - 1.0), cj = minOf(maxOf(0.0, j), n1 - 1.0);
      return int((face * n1 + cj) * n1 + ci);
    };
#pragma GCC unroll 3
    for (int dj = 0; dj < 3; ++dj)
#pragma GCC unroll 3
      for (int di = 0; di < 3; ++di) c.tap[3 * dj + di][s] = texel(qa + di, qc + dj);
    // Quad (i0, j0)'s taps in gather order (i0, j1), (i1, j1), (i1, j0), (i0, j0).
    c.tap[9][s] = texel(i0, j0 + 1.0), c.tap[10][s] = texel(i0 + 1.0, j0 + 1.0);
    c.tap[11][s] = texel(i0 + 1.0, j0), c.tap[12][s] = texel(i0, j0);
  }
}

ENVMAP_KERNEL
void compareLinearVerdicts(const double* G, int n, PassMask pass, double fixed, double step,
                           CompareScale strict, CompareScale spec, const CompareColumns& c,
                           double* __restrict cls, double* __restrict units) {
  for (int s = 0; s < n; ++s) {
    const double dRef = c.dRef[s], u = c.u[s], v = c.v[s], i0 = c.i0[s], j0 = c.j0[s];
    double ok = c.ok[s];
    // The spec tier's range of the footprint's comparisons, each of which must go one way
    // only (compareResults: not within a fixed-point step of the reference, but at the ends).
    double cLo = 1.0, cHi = 0.0;
#pragma GCC unroll 9
    for (int k = 0; k < 9; ++k) {
      const double in = flag((k % 3 <= c.spanI[s] + 1.0) & (k / 3 <= c.spanJ[s] + 1.0));
      const double d = c.depth[k][s], p = pass.passes(dRef, d);
      const double end = flag((dRef == d) & ((d == 0.0) | (d == 1.0)));
      ok *= 1.0 - in * fixed * flag(std::fabs(dRef - d) < step) * (1.0 - end);
      cLo = minOf(cLo, in * p + (1.0 - in)), cHi = maxOf(cHi, in * p);
    }
    double t[4];
#pragma GCC unroll 4
    for (int k = 0; k < 4; ++k) t[k] = pass.passes(dRef, c.depth[9 + k][s]);
    auto blendAt = [&](double a, double b) {  // weights(a, b) (compare.cpp) on the taps
      double sum = 0.0;
      sum += (1.0 - a) * b * t[0];
      sum += a * b * t[1];
      sum += a * (1.0 - b) * t[2];
      sum += (1.0 - a) * (1.0 - b) * t[3];
      return sum;
    };
    const double exact = blendAt(u - i0, v - j0);
    const double a0 = minOf(maxOf(u - strict.e - i0, 0.0), 1.0),
                 a1 = minOf(maxOf(u + strict.e - i0, 0.0), 1.0);
    const double b0 = minOf(maxOf(v - strict.e - j0, 0.0), 1.0),
                 b1 = minOf(maxOf(v + strict.e - j0, 0.0), 1.0);
    const double k00 = blendAt(a0, b0), k01 = blendAt(a0, b1), k10 = blendAt(a1, b0),
                 k11 = blendAt(a1, b1);
    const double sLo = maxOf(0.0, minOf(minOf(k00, k01), minOf(k10, k11)) - strict.slack);
    const double sHi = minOf(1.0, maxOf(maxOf(k00, k01), maxOf(k10, k11)) + strict.slack);
    const double pLo = maxOf(0.0, cLo - spec.slack), pHi = minOf(1.0, cHi + spec.slack);
    // The judge's verdict: exact as a float, else within the strict interval (allowed); bound
    // units the distance from the exact blend over the spec interval's reach from it.
    const double g = G[s];
    const double isExact = flag(g == double(float(exact)));
    const double inStrict = flag((g >= sLo) & (g <= sHi));
    const double reach = maxOf(maxOf(pHi - exact, exact - pLo), 0x1p-24);
    cls[s] = ok * (isExact + 2.0 * (1.0 - isExact) * inStrict);
    units[s] = (1.0 - isExact) * (std::fabs(g - exact) / reach);
  }
}

// c: the block's columns, the caller's (55 KiB: made once a call, not once a block).
void classifyCompareLinearBlock(const double (*D)[kBlock], const double* G, int n, int size,
                                PassMask pass, const DepthFormat& f, const double* depths,
                                CompareScale strict, CompareScale spec, CompareColumns& c,
                                double* cls, double* units) {
  const ReferenceBounds r(f);
  compareLinearGeometry(D, n, size, strict, spec, r.lo, r.hi, c);
  for (int k = 0; k < kCompareTaps; ++k)
    for (int s = 0; s < n; ++s) c.depth[k][s] = depths[c.tap[k][s]];
  compareLinearVerdicts(G, n, pass, flag(f.fixedBits != 0), f.step(), strict, spec, c, cls, units);
}

}  // namespace

namespace {

// One block of NEAREST depth comparisons in columns (D: direction and reference; G: the result
// returned): 1 where the result is the comparison of nearestTexel's depth (cube.hpp), as the
// compare judge's exact result, else 0. The texel index is exactTexelFloor's, its tie at a
// texel boundary decided by the same exact sign.
ENVMAP_KERNEL
void compareNearestBlock(const double (*D)[kBlock], const double* G, int n, int size, PassMask pass,
                         double refLo, double refHi, const double* depths, double* __restrict cls) {
  const double n1 = double(size);
  int tap[kBlock];
  double defined[kBlock];
  for (int s = 0; s < n; ++s) {
    // sc, tc and m: the floats nearestTexel takes, exactly.
    const OnFaceColumns at = onFace(D[0][s], D[1][s], D[2][s]);
    const double m = at.m, face = at.face, sc = at.sc, tc = at.tc;  // lambdas capture these
    auto index = [&](double c) {                                    // exactTexelIndex
      double u = 0.5 * (c / m + 1.0) * n1;
      u = u > -1.0 ? (u < n1 + 1.0 ? u : n1 + 1.0) : -1.0;
      const double i = floorOf(u), k = i + flag(u - i >= 0.5);
      const double tie = flag(c * n1 + m * (n1 - 2.0 * k) < 0.0);
      const double e = std::fabs(u - k) < 0x1p-30 ? k - tie : i;
      return minOf(maxOf(e, 0.0), n1 - 1.0);
    };
    tap[s] = int((face * n1 + index(tc)) * n1 + index(sc));
    const double ref = D[3][s];  // defined: a finite direction and reference
    defined[s] = flag((std::fabs(D[0][s]) <= kFloatMax) & (std::fabs(D[1][s]) <= kFloatMax) &
                      (std::fabs(D[2][s]) <= kFloatMax) & (m >= kFloatMin) & (ref == ref));
  }
  for (int s = 0; s < n; ++s) {
    const double dRef = minOf(maxOf(D[3][s], refLo), refHi);  // DepthFormat::reference
    cls[s] = defined[s] * flag(G[s] == pass.passes(dRef, depths[tap[s]]));
  }
}

}  // namespace

void classifyCompareNearests(const glm::vec4* in, const glm::vec4* got, size_t n, int size,
                             CompareOp op, const DepthFormat& f, const double* depths,
                             uint8_t* cls) {
  double D[4][kBlock], G[kBlock], classes[kBlock];
  const ReferenceBounds r(f);
  for (size_t first = 0; first < n; first += kBlock) {
    const int m = int(std::min<size_t>(kBlock, n - first));
    for (int s = 0; s < m; ++s) {
      for (int k = 0; k < 4; ++k) D[k][s] = in[first + s][k];
      G[s] = got[first + s].x;
    }
    compareNearestBlock(D, G, m, size, PassMask(op), r.lo, r.hi, depths, classes);
    for (int s = 0; s < m; ++s) cls[first + s] = uint8_t(classes[s]);
  }
}

namespace {

// One block of textureGather readbacks in columns (D: direction; G: the two components' four
// taps): 1 where the exact footprint (exactGather, gather.hpp: the quad of floor(u), floor(v)) is
// an inner quad and every tap is its texel's id in both components (ids0, ids1), else 0.
ENVMAP_KERNEL
void gatherBlock(const double (*D)[kBlock], const double (*G)[kBlock], int n, int size,
                 const double* ids0, const double* ids1, double* __restrict cls) {
  const double n1 = double(size);
  int quad[kBlock];
  double inner[kBlock];
  for (int s = 0; s < n; ++s) {
    const double x = D[0][s], y = D[1][s], z = D[2][s];
    const double ax = std::fabs(x), ay = std::fabs(y), az = std::fabs(z);
    const auto [face, m, sc, tc, o1, o2] = onFace(x, y, z);  // selectFace, Table 8.19
    const double u = 0.5 * (sc / m + 1.0) * n1 - 0.5, v = 0.5 * (tc / m + 1.0) * n1 - 0.5;
    const double i0 = floorOf(u), j0 = floorOf(v);
    const double ok =
        flag((ax <= kFloatMax) & (ay <= kFloatMax) & (az <= kFloatMax) & (m >= kFloatMin) &
             (i0 >= 0.0) & (j0 >= 0.0) & (i0 + 1.0 < n1) & (j0 + 1.0 < n1));
    inner[s] = ok;
    quad[s] = int((face * n1 + (ok > 0.0 ? j0 : 0.0)) * n1 + (ok > 0.0 ? i0 : 0.0));
  }
  for (int s = 0; s < n; ++s) {
    // The taps in gather order (i0, j1), (i1, j1), (i1, j0), (i0, j0).
    const int t3 = quad[s], t2 = t3 + 1, t0 = t3 + size, t1 = t0 + 1;
    cls[s] = inner[s] * flag((G[0][s] == ids0[t0]) & (G[1][s] == ids0[t1]) & (G[2][s] == ids0[t2]) &
                             (G[3][s] == ids0[t3]) & (G[4][s] == ids1[t0]) & (G[5][s] == ids1[t1]) &
                             (G[6][s] == ids1[t2]) & (G[7][s] == ids1[t3]));
  }
}

}  // namespace

void classifyGathers(const glm::vec4* dirs, const glm::vec4* got, size_t n, int size,
                     const double* ids0, const double* ids1, uint8_t* cls) {
  double D[3][kBlock], G[8][kBlock], classes[kBlock];
  for (size_t first = 0; first < n; first += kBlock) {
    const int m = int(std::min<size_t>(kBlock, n - first));
    for (int s = 0; s < m; ++s) {
      for (int k = 0; k < 3; ++k) D[k][s] = dirs[first + s][k];
      for (int k = 0; k < 8; ++k) G[k][s] = got[2 * (first + s) + k / 4][k % 4];
    }
    gatherBlock(D, G, m, size, ids0, ids1, classes);
    for (int s = 0; s < m; ++s) cls[first + s] = uint8_t(classes[s]);
  }
}

void classifyCompareLinears(const glm::vec4* in, const glm::vec4* got, size_t n, int size,
                            CompareOp op, const DepthFormat& f, const double* depths,
                            const LinearPrecision& strict, const LinearPrecision& spec,
                            uint8_t* cls, double* units) {
  double D[4][kBlock], G[kBlock], classes[kBlock];
  const auto columns = std::make_unique<CompareColumns>();
  for (size_t first = 0; first < n; first += kBlock) {
    const int m = int(std::min<size_t>(kBlock, n - first));
    for (int s = 0; s < m; ++s) {
      for (int k = 0; k < 4; ++k) D[k][s] = in[first + s][k];
      G[s] = got[first + s].x;
    }
    classifyCompareLinearBlock(D, G, m, size, PassMask(op), f, depths, CompareScale(strict, size),
                               CompareScale(spec, size), *columns, classes, units + first);
    for (int s = 0; s < m; ++s) cls[first + s] = uint8_t(classes[s]);
  }
}

void classifyMipLods(const glm::vec4* in, const glm::vec4* got, size_t n, const MipSampler& s,
                     const LodPrecision& strict, const LodPrecision& spec, uint8_t* cls,
                     double* units) {
  double D[4][kBlock], G[4][kBlock], classes[kBlock];
  for (size_t first = 0; first < n; first += kBlock) {
    const int m = int(std::min<size_t>(kBlock, n - first));
    for (int k = 0; k < m; ++k)
      for (int c = 0; c < 4; ++c) D[c][k] = in[3 * (first + k)][c], G[c][k] = got[first + k][c];
    (s.linear ? mipLodBlockLinear : mipLodBlockNearest)(D, G, m, s, strict, spec, classes,
                                                        units + first);
    for (int k = 0; k < m; ++k) cls[first + k] = uint8_t(classes[k]);
  }
}

void classifyLinears(const glm::vec4* dirs, const glm::vec4* got, size_t n, int size,
                     const LinearPrecision& strict, const LinearPrecision& spec, uint8_t* cls,
                     double* units, double* texels) {
  double D[3][kBlock], G[4][kBlock], classes[kBlock];
  for (size_t first = 0; first < n; first += kBlock) {
    const int m = int(std::min<size_t>(kBlock, n - first));
    for (int s = 0; s < m; ++s) {
      for (int k = 0; k < 3; ++k) D[k][s] = dirs[first + s][k];
      for (int k = 0; k < 4; ++k) G[k][s] = got[first + s][k];
    }
    classifyLinearBlock(D, G, m, size, LinearScale(strict, size), LinearScale(spec, size), classes,
                        units + first, texels + first);
    for (int s = 0; s < m; ++s) cls[first + s] = uint8_t(classes[s]);
  }
}

}  // namespace envmap
