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

// quickJudgeLinear's constants for one tier.
struct LinearScale {
  double e, weight, tie, valueUlps;
  LinearScale(const LinearPrecision& p, int size)
      : e(p.coordError * size),
        weight(p.weightError),
        tie(1.0 - p.faceTie),
        valueUlps(p.valueUlps) {}
};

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
    const OnFaceColumns at = onFace(x, y, z);  // selectFace, Table 8.19
    const double m = at.m, face = at.face, sc = at.sc, tc = at.tc;
    // An infinite lambda is clamped to the chain; NaN is undefined.
    // Conditions as 0/1 numbers combined by products and maxima: selects between bools of
    // doubles' compares do not vectorize.
    const double defined =
        flag((std::fabs(x) <= 0x1.fffffep127) & (std::fabs(y) <= 0x1.fffffep127) &
             (std::fabs(z) <= 0x1.fffffep127) & (m >= kFloatMin) & (lod == lod));
    const double lp = (defined > 0.0 ? lod : 0.0) + bias;  // lambda'
    const double sLo = coordinate(lp - sErr), sHi = coordinate(lp + sErr);
    const double exactD = coordinate(lp);
    const double exactLevel = std::ceil(exactD + 0.5) - 1.0;
    const double lo =
        linear ? std::max(base, sLo - sStep) : std::clamp(std::ceil(sLo + 0.5) - 1.0, base, top);
    const double hi =
        linear ? std::min(top, sHi + sStep) : std::clamp(std::floor(sHi + 0.5), base, top);
    const double d = G[3][s];
    const double inWindow = flag((d >= lo) & (d <= hi) & (d >= base) & (d <= top));
    const double dd = inWindow > 0.0 ? d : base;  // a level in range, for the arithmetic below
    const double hiLevel = std::floor(dd), delta = dd - hiLevel;
    const double fBlend = flag(delta > 0.0);
    // inWindow, and (linear or no blend), and (no blend or a level above hiLevel).
    const double levelOk =
        inWindow * (linear ? 1.0 : 1.0 - fBlend) * maxOf(1.0 - fBlend, flag(hiLevel + 1.0 <= top));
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
    const double inS = maxOf(flag(i == 0.0), flag(su - (2.0 * i - na) * md >= 0.0)) *
                       maxOf(flag(i == last), flag(su - (2.0 * i + 2.0 - na) * md < 0.0));
    const double inT = maxOf(flag(j == 0.0), flag(tv - (2.0 * j - na) * md >= 0.0)) *
                       maxOf(flag(j == last), flag(tv - (2.0 * j + 2.0 - na) * md < 0.0));
    const double bi = fBlend > 0.0 ? std::floor(i * 0.5) : i;
    const double bj = fBlend > 0.0 ? std::floor(j * 0.5) : j;
    const double slack = fBlend * (0x1p-12 + 0x1p-20 * na);
    const double texOk = flag(std::fabs(G[1][s] - ((1.0 - delta) * i + delta * bi)) <= slack) *
                         flag(std::fabs(G[2][s] - ((1.0 - delta) * j + delta * bj)) <= slack);
    const double ok = defined * flag(G[0][s] == face) * levelOk * inS * inT * texOk;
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
