#include "envmap/batch.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "envmap/ball.hpp"
#include "envmap/cube.hpp"
#include "envmap/float_bits.hpp"
#include "envmap/linear.hpp"
#include "envmap/lod.hpp"

#include "batch_kernel.hpp"

namespace envmap {

using namespace batch;

namespace {

// quickJudgeLinear's constants for one tier, on a face of `size` texels.
struct LinearScale {
  double e, weight, tie, valueUlps;
  LinearScale(const LinearPrecision& p, double size)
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

// A mip sample's rows: lambda_base, exact and each tier's bounds (the kLambdaRows that
// gradRhoBlock's scale factors give), then the bias lambda' adds: the sum of the sampler's and
// the shader's, and the ends of its range (biasRange, lod.cpp: past +-2, anything from +-2 to
// the sum, for the driver's limit may be any from 2).
enum LambdaRow { kExact, kStrictLo, kStrictHi, kSpecLo, kSpecHi, kLambdaRows };
enum BiasRow { kBiasSum = kLambdaRows, kBiasLo, kBiasHi, kMipRows };

// The sampler's and tiers' numbers the mip kernels read, as locals (so that the stores cannot
// alias them).
struct MipConstants {
  double base, top, q, minLod, maxLod, size, sErr, sStep, pErr, pStep;
  MipConstants(const MipSampler& ms, const LodPrecision& strict, const LodPrecision& spec)
      : base(ms.base),
        top(ms.top),
        q(ms.top - ms.base),
        minLod(ms.minLod),
        maxLod(ms.maxLod),
        size(ms.size),
        sErr(strict.lodError),
        sStep(strict.fractionStep),
        pErr(spec.lodError),
        pStep(spec.fractionStep) {}
  double coordinate(double l) const {  // levelCoordinate (lod.cpp)
    const double c = l < minLod ? minLod : maxLod < l ? maxLod : l;
    return base + (c < 0.0 ? 0.0 : q < c ? q : c);
  }
};

// A sample's level windows from its rows (L[r][s]: LambdaRow, BiasRow), each step as acceptMip
// (lod.cpp) takes it, in the same double operations: lambda' = lambda_base + bias (a bound
// plus its end of the bias range), d' = level_base + clamp(clamp(lambda', min, max), 0, q), the
// windows widened by the tier's lambda error and (LINEAR) delta step. defined: the direction's,
// the lambdas' and the bias's (NaN is undefined; an infinite lambda or bias is clamped to the
// chain). [lo, hi] the strict window, [pLo, pHi] the spec's (LINEAR).
struct LevelWindows {
  double defined, exactD, exactLevel, lo, hi, pLo, pHi;
};
template <bool linear>
inline __attribute__((always_inline)) LevelWindows levelWindows(const MipConstants& c,
                                                                const double (*L)[kBlock], int s,
                                                                double directionDefined) {
  const double eL = L[kExact][s], sL = L[kStrictLo][s], sH = L[kStrictHi][s], pL = L[kSpecLo][s],
               pH = L[kSpecHi][s];
  const double bS = L[kBiasSum][s], bL = L[kBiasLo][s], bH = L[kBiasHi][s];
  const double defined = directionDefined * flag((eL == eL) & (sL == sL) & (sH == sH) & (pL == pL) &
                                                 (pH == pH) & (bS == bS));
  // lambda' (acceptMip's add: inf + -inf, a point footprint biased by inf, is the bias).
  auto biased = [](double l, double b) {
    const double x = l + b;
    return x == x ? x : b;
  };
  const double sLo = c.coordinate(biased(sL, bL) - c.sErr),
               sHi = c.coordinate(biased(sH, bH) + c.sErr);
  const double exactD = c.coordinate(biased(eL, bS));
  const double lo = linear ? std::max(c.base, sLo - c.sStep)
                           : std::clamp(std::ceil(sLo + 0.5) - 1.0, c.base, c.top);
  const double hi =
      linear ? std::min(c.top, sHi + c.sStep) : std::clamp(std::floor(sHi + 0.5), c.base, c.top);
  const double cLo = c.coordinate(biased(pL, bL) - c.pErr) - c.pStep;
  const double cHi = c.coordinate(biased(pH, bH) + c.pErr) + c.pStep;
  return {defined,
          exactD,
          std::ceil(exactD + 0.5) - 1.0,
          lo,
          hi,
          cLo > c.base ? cLo : c.base,
          cHi < c.top ? cHi : c.top};
}

// levelUnits (mip_judge.cpp) for LINEAR between levels inside the spec window: the distance
// from the exact d' over the room the window leaves on that side, at most 1.
inline double blendUnits(double d, const LevelWindows& w) {
  const double gap = w.exactD < d ? d - w.exactD : w.exactD > d ? w.exactD - d : 0.0;
  const double room = w.exactD < d ? w.pHi - w.exactD : w.exactD - w.pLo;
  const double ratio = gap / (room > 0.0 ? room : 1.0);
  return gap == 0.0 ? 0.0 : (room > 0.0) & (ratio < 1.0) ? ratio : 1.0;
}

// One block of mip samples in columns (D: P; L: lambda_base, the exact one and each tier's
// bounds before the bias; G: the readback), NEAREST within a level, as quickMip (mip_judge.cpp)
// takes it: the level windows (levelWindows), the texel index of each level floor(u) checked
// exactly as markExactTexelBlock checks it (a candidate that fails is left to the scalar look).
// Conditions are 0/1 numbers combined by products and maxima: selects between bools of
// doubles' compares do not vectorize. (linear is a template parameter: a select on a
// loop-invariant bool does not vectorize either.)
template <bool linear>
inline __attribute__((always_inline)) void mipLodBlock(
    const double (*D)[kBlock], const double (*L)[kBlock], const double (*G)[kBlock], int n,
    const MipSampler& ms, const LodPrecision& strict, const LodPrecision& spec,
    double* __restrict classes, double* __restrict units) {
  const MipConstants c(ms, strict, spec);
  const double base = c.base, top = c.top, size = c.size;
  for (int s = 0; s < n; ++s) {
    // The floats as doubles (exact), so every operation below is on doubles.
    const double x = D[0][s], y = D[1][s], z = D[2][s];
    const OnFaceColumns at = onFace(x, y, z);  // selectFace, Table 8.19
    const double m = at.m, face = at.face, sc = at.sc, tc = at.tc;
    const LevelWindows w = levelWindows<linear>(c, L, s, definedFlag(x, y, z, m));
    const double defined = w.defined, exactD = w.exactD, exactLevel = w.exactLevel, lo = w.lo,
                 hi = w.hi, pLo = w.pLo, pHi = w.pHi;
    const double d = G[3][s];
    const double inWindow = flag((d >= lo) & (d <= hi) & (d >= base) & (d <= top));
    // LINEAR: a blend in the spec window past the strict one is a quality warning.
    const double inSpec = linear ? flag(d >= pLo) * flag(d <= pHi) : 0.0;
    const double inAny = maxOf(inWindow, inSpec);
    // A level in range for the arithmetic below (d itself where a window holds it; a select
    // on inAny would not vectorize).
    const double dd = minOf(maxOf(base, d), top);
    const double hiLevel = std::floor(dd), delta = dd - hiLevel;
    const double fBlend = flag(delta > 0.0);
    // inAny, and (linear or no blend), and (no blend or a level above hiLevel).
    const double levelOk =
        inAny * (linear ? 1.0 : 1.0 - fBlend) * maxOf(1.0 - fBlend, flag(hiLevel + 1.0 <= top));
    // The reference texel at level hiLevel (size na), then the coarser level's (index halved).
    const double na = levelSizeOf(size, hiLevel);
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
    // 1 exact, 2 a blend in the strict window (allowed), 3 one past it in the spec's (a
    // quality warning), 0 unsettled.
    classes[s] = ok * (inWindow * (fExact + 2.0 * fBlend) + (1.0 - inWindow) * 3.0 * fBlend);
    units[s] = blendUnits(d, w);  // a blend's
  }
}

ENVMAP_KERNEL
void mipLodBlockNearest(const double (*D)[kBlock], const double (*L)[kBlock],
                        const double (*G)[kBlock], int n, const MipSampler& ms,
                        const LodPrecision& strict, const LodPrecision& spec,
                        double* __restrict classes, double* __restrict units) {
  mipLodBlock<false>(D, L, G, n, ms, strict, spec, classes, units);
}
ENVMAP_KERNEL
void mipLodBlockLinear(const double (*D)[kBlock], const double (*L)[kBlock],
                       const double (*G)[kBlock], int n, const MipSampler& ms,
                       const LodPrecision& strict, const LodPrecision& spec,
                       double* __restrict classes, double* __restrict units) {
  mipLodBlock<true>(D, L, G, n, ms, strict, spec, classes, units);
}

// Where a direction (Table 8.19's sc, tc over m) falls on a level of na texels: u = s na - 1/2,
// v = t na - 1/2 (faceCoord's s, t), and the corner (i0, j0) of its quad.
struct LevelCoords {
  double u, v, i0, j0;
};
inline LevelCoords levelCoords(double na, double m, double sc, double tc) {
  const double u = 0.5 * (sc / m + 1.0) * na - 0.5, v = 0.5 * (tc / m + 1.0) * na - 0.5;
  return {u, v, floorOf(u), floorOf(v)};  // NaN fails every comparison made of them
}

// One channel (face, i or j) of a level's boxes where every tier's footprint lies in one quad:
// the exact blend and each tier's [lo, hi] as acceptLinear builds them from that quad.
struct Channel {
  double ex, tLo, tHi, pLo, pHi;
};

// A quad in columns: its four taps' first C channels as QuadTable holds them (the missing
// corner its average; the trilinear kernels read face, i, j: w is 1 in every texel of the
// texel-id cube), and 1 at the missing tap, else 0.
template <int C>
struct QuadTapsOf {
  double t[4][C][kBlock], missing[4][kBlock];
};
using QuadTaps = QuadTapsOf<3>;  // the trilinear kernels' channels face, i, j

inline double lerpOf(double a, double b, double t) {  // linear.cpp's lerp, a channel
  return a + (b - a) * t;
}

// One tier's weight box on a quad (weightBox, linear.cpp) and the blend's slack; ok = 0 where
// the footprint leaves the quad (withinQuad).
struct TierWeights {
  double ok, a0, a1, b0, b1, slack;
};
inline __attribute__((always_inline)) TierWeights tierWeights(const LinearPrecision& p, double na,
                                                              const LevelCoords& c,
                                                              double largest) {
  const auto [u, v, i0, j0] = c;
  const double e = p.coordError * na;
  const double a0 = minOf(maxOf(u - e - i0, 0.0), 1.0), a1 = minOf(maxOf(u + e - i0, 0.0), 1.0);
  const double b0 = minOf(maxOf(v - e - j0, 0.0), 1.0), b1 = minOf(maxOf(v + e - j0, 0.0), 1.0);
  return {flag((floorOf(u - e) == i0) & (floorOf(u + e) == i0) & (floorOf(v - e) == j0) &
               (floorOf(v + e) == j0)),
          maxOf(0.0, a0 - p.weightError),
          minOf(1.0, a1 + p.weightError),
          maxOf(0.0, b0 - p.weightError),
          minOf(1.0, b1 + p.weightError),
          p.valueUlps * ulpF32(largest)};
}

// foldQuad's [lo, hi] (linear.cpp) of one channel: the blends of taps x0 .. x3 at the corners
// of the weight box w, folded into lo and hi.
inline __attribute__((always_inline)) void foldBlends(double x0, double x1, double x2, double x3,
                                                      const TierWeights& w, double& lo,
                                                      double& hi) {
  auto at = [&](double a) __attribute__((always_inline)) {
    const double top = lerpOf(x0, x1, a), bottom = lerpOf(x2, x3, a);
    const double y0 = lerpOf(top, bottom, w.b0), y1 = lerpOf(top, bottom, w.b1);
    lo = minOf(minOf(lo, y0), y1);
    hi = maxOf(maxOf(hi, y0), y1);
  };
  at(w.a0);
  at(w.a1);
}

// One channel of any one quad (an outer one too, seamless or not) from its taps t0 .. t3 (m:
// the missing tap's flags): each tier's fold, the missing tap at both ends of the other three's
// range where the tier takes a range for it (range 1), widened by its slack.
struct Taps {
  double t[4], m[4];
};
inline __attribute__((always_inline)) Channel quadChannel(const Taps& x, double alpha, double beta,
                                                          const TierWeights& wt,
                                                          const TierWeights& wp, double rangeT,
                                                          double rangeP, double veT, double veP) {
  double mLo = INFINITY, mHi = -INFINITY;  // the other three's range
#pragma GCC unroll 4
  for (int k = 0; k < 4; ++k) {
    mLo = minOf(mLo, x.m[k] > 0.0 ? INFINITY : x.t[k]);
    mHi = maxOf(mHi, x.m[k] > 0.0 ? -INFINITY : x.t[k]);
  }
  auto fold = [&](const TierWeights& w, double range, double ve, double& lo, double& hi)
      __attribute__((always_inline)) {
    lo = INFINITY, hi = -INFINITY;
    auto end = [&](int k, double e) __attribute__((always_inline)) {
      return x.m[k] * range > 0.0 ? e : x.t[k];
    };
    foldBlends(end(0, mLo), end(1, mLo), end(2, mLo), end(3, mLo), w, lo, hi);
    foldBlends(end(0, mHi), end(1, mHi), end(2, mHi), end(3, mHi), w, lo, hi);
    lo -= w.slack + ve, hi += w.slack + ve;
  };
  Channel c;
  c.ex = lerpOf(lerpOf(x.t[0], x.t[1], alpha), lerpOf(x.t[2], x.t[3], alpha), beta);
  fold(wt, rangeT, veT, c.tLo, c.tHi);
  fold(wp, rangeP, veP, c.pLo, c.pHi);
  return c;
}

// Sample s's quad from the taps' columns q, a channel each (t), and each tier's weights on
// a face of n1 texels (tierWeights), their slack from foldQuad's largest |texel| of the tier:
// from `largest` up (1 where the w channel, 1 in every texel of the texel-id cube, is not read).
template <int C>
inline __attribute__((always_inline)) void readQuad(const QuadTapsOf<C>& q, int s, double n1,
                                                    const LevelCoords& c,
                                                    const LinearPrecision& strict,
                                                    const LinearPrecision& spec, double rangeT,
                                                    double rangeP, double largest, Taps (&t)[C],
                                                    TierWeights& wt, TierWeights& wp) {
  double largestT = largest, largestP = largest;
#pragma GCC unroll 4
  for (int tap = 0; tap < 4; ++tap)
#pragma GCC unroll 4
    for (int ch = 0; ch < C; ++ch) {
      t[ch].t[tap] = q.t[tap][ch][s], t[ch].m[tap] = q.missing[tap][s];
      // A range's ends are texels of the quad; an average is a value of its own.
      const double v = std::fabs(t[ch].t[tap]);
      largestT = maxOf(largestT, t[ch].m[tap] * rangeT > 0.0 ? 0.0 : v);
      largestP = maxOf(largestP, t[ch].m[tap] * rangeP > 0.0 ? 0.0 : v);
    }
  wt = tierWeights(strict, n1, c, largestT);
  wp = tierWeights(spec, n1, c, largestP);
}

// One channel of judgeMipFiltered (mip_judge.cpp): level a's [lo, hi] and exact value, blended
// with level b's by delta where blend, widened by the blend's slack.
struct BlendedChannel {
  double lo, hi, exact;
};
inline BlendedChannel blendChannel(double blend, double delta, double slack, double loA, double hiA,
                                   double exA, double loB, double hiB, double exB) {
  const double lo = ((1.0 - delta) * loA + delta * loB) - slack;
  const double hi = ((1.0 - delta) * hiA + delta * hiB) + slack;
  const double ex = (1.0 - delta) * exA + delta * exB;
  return {blend > 0.0 ? lo : loA, blend > 0.0 ? hi : hiA, blend > 0.0 ? ex : exA};
}

// judgeMipFiltered's channels, accumulated: in each tier's blended box, exactly the blend, the
// bound units (off over the spec box's room on that side).
struct FilteredChannels {
  double inT, inP, exact, units;
};
inline FilteredChannels addFiltered(FilteredChannels f, double g, const BlendedChannel& t,
                                    const BlendedChannel& p) {
  const double e = t.exact, room = g > e ? p.hi - e : e - p.lo, off = std::fabs(g - e);
  return {f.inT * flag((g >= t.lo) & (g <= t.hi)), f.inP * flag((g >= p.lo) & (g <= p.hi)),
          f.exact * flag(g == double(float(e))),
          maxOf(f.units, off == 0.0 ? 0.0 : off / (room > 0.0 ? room : 1.0))};
}

// Where the inner-quad kernel leaves a sample for the quads' (QuadRow rows, a column a
// sample): the level it blends from (-1 where the sample is not the quads' to judge: undefined,
// a face not clear, off the chain), whether it blends, the face, each level's quad corner.
enum QuadRow { kQuadLevel, kQuadBlend, kQuadFace, kQuadI0, kQuadJ0, kQuadI1, kQuadJ1, kQuadRows };

// One block of trilinear samples (LINEAR within each level and between levels; columns as
// mipLodBlock's) as judgeMipFiltered (mip_judge.cpp) judges them, in the same double
// operations: filteredLevel's d, the level windows, each level's boxes on one quad blended by
// delta, the channels' bound units and texel error. cls 1, 2, 3: Exact, Allowed,
// QualityWarning; 0 where a tier's footprint leaves a quad, the face is not clear, or the
// sample fails (the full judgement names failures). anyQuad false: each level's footprint in
// one inner quad, its boxes in closed form (innerQuadBoxes, linear.cpp), and Q where the
// levels' quads are (QuadRow); true: any quads, from their taps (A the level hiLevel's, B the
// next one's).
template <bool anyQuad>
inline __attribute__((always_inline)) void filteredBlock(
    const double (*__restrict D)[kBlock], const double (*__restrict L)[kBlock],
    const double (*__restrict G)[kBlock], const QuadTaps* A, const QuadTaps* B, int n,
    const MipSampler& ms, const LodPrecision& strict, const LodPrecision& spec,
    const LinearPrecision& strictLinear, const LinearPrecision& specLinear,
    double* __restrict classes, double* __restrict units, double* __restrict texels,
    double (*__restrict Q)[kBlock]) {
  const MipConstants c(ms, strict, spec);
  // Locals, so that the stores cannot alias them.
  const LinearPrecision lStrict = strictLinear, lSpec = specLinear;
  const double base = c.base, top = c.top, size = c.size;
  const double sTie = 1.0 - lStrict.faceTie, pTie = 1.0 - lSpec.faceTie;
  const double rangeT = lStrict.cornerAverage ? 0.0 : 1.0, rangeP = lSpec.cornerAverage ? 0.0 : 1.0;
  for (int s = 0; s < n; ++s) {
    const double x = D[0][s], y = D[1][s], z = D[2][s];
    const auto [face, m, sc, tc, o1, o2] = onFace(x, y, z);  // selectFace, Table 8.19
    const LevelWindows w = levelWindows<true>(c, L, s, definedFlag(x, y, z, m));
    // onClearFace: no other face within either tier's tie.
    double ok =
        w.defined * flag((o1 < m * pTie) & (o1 < m * sTie) & (o2 < m * pTie) & (o2 < m * sTie));
    // filteredLevel: the nearest whole level where within 16 ULPs of it (floor(a + 1/2) is
    // round(a) wherever that matters: a tie is half a level from both).
    const double a = G[3][s], k = std::floor(a + 0.5);
    const double d = std::fabs(a - k) <= 16.0 * ulpF32(maxOf(1.0, k)) ? k : a;
    ok *= flag((d >= base) & (d <= top));  // onChain (NaN and infinities fail)
    const double dd = minOf(maxOf(base, d), top);
    const double hiLevel = std::floor(dd), delta = dd - hiLevel, blend = flag(delta > 0.0);
    const double na = levelSizeOf(size, hiLevel), nb = levelSizeOf(size, hiLevel + 1.0);
    const LevelCoords ca = levelCoords(na, m, sc, tc), cb = levelCoords(nb, m, sc, tc);
    Channel a0, a1, a2, b0, b1, b2;  // each level's channels face, i, j
    double okA, okB;
    if constexpr (anyQuad) {
      auto level = [&](const QuadTaps& q, double nl, const LevelCoords& cl, double& okL, Channel& f,
                       Channel& i, Channel& j) __attribute__((always_inline)) {
        Taps t[3];
        TierWeights wt, wp;
        readQuad(q, s, nl, cl, lStrict, lSpec, rangeT, rangeP, 1.0, t, wt, wp);  // w: 1
        okL = wt.ok * wp.ok;
        const double alpha = cl.u - cl.i0, beta = cl.v - cl.j0;
        f = quadChannel(t[0], alpha, beta, wt, wp, rangeT, rangeP, lStrict.valueError[0],
                        lSpec.valueError[0]);
        i = quadChannel(t[1], alpha, beta, wt, wp, rangeT, rangeP, lStrict.valueError[1],
                        lSpec.valueError[1]);
        j = quadChannel(t[2], alpha, beta, wt, wp, rangeT, rangeP, lStrict.valueError[2],
                        lSpec.valueError[2]);
      };
      level(*A, na, ca, okA, a0, a1, a2);
      level(*B, nb, cb, okB, b0, b1, b2);
    } else {
      auto level = [&](double nl, const LevelCoords& cl, double& okL, Channel& f, Channel& i,
                       Channel& j) __attribute__((always_inline)) {
        const auto [u, v, i0, j0] = cl;
        const double largest = maxOf(maxOf(maxOf(face, i0 + 1.0), j0 + 1.0), 1.0);
        const TierBox t = tierBox(LinearScale(lStrict, nl), u, v, i0, j0, largest),
                      p = tierBox(LinearScale(lSpec, nl), u, v, i0, j0, largest);
        okL = flag((i0 >= 0.0) & (j0 >= 0.0) & (i0 + 1.0 < nl) & (j0 + 1.0 < nl)) * t.ok * p.ok;
        f = {face, face - t.slack, face + t.slack, face - p.slack, face + p.slack};
        i = {i0 + (u - i0), t.loI, t.hiI, p.loI, p.hiI};
        j = {j0 + (v - j0), t.loJ, t.hiJ, p.loJ, p.hiJ};
      };
      level(na, ca, okA, a0, a1, a2);
      level(nb, cb, okB, b0, b1, b2);
      Q[kQuadLevel][s] = ok > 0.0 ? hiLevel : -1.0;
      Q[kQuadBlend][s] = blend, Q[kQuadFace][s] = face;
      Q[kQuadI0][s] = ca.i0, Q[kQuadJ0][s] = ca.j0, Q[kQuadI1][s] = cb.i0, Q[kQuadJ1][s] = cb.j0;
    }
    ok *= okA * maxOf(1.0 - blend, okB);
    const double slack = 0x1p-12 + 0x1p-20 * na;  // blendSlack
    auto blended = [&](const Channel& p, const Channel& q, bool spec)
        __attribute__((always_inline)) {
      return spec ? blendChannel(blend, delta, slack, p.pLo, p.pHi, p.ex, q.pLo, q.pHi, q.ex)
                  : blendChannel(blend, delta, slack, p.tLo, p.tHi, p.ex, q.tLo, q.tHi, q.ex);
    };
    const BlendedChannel tf = blended(a0, b0, false), pf = blended(a0, b0, true);
    const BlendedChannel ti = blended(a1, b1, false), pi = blended(a1, b1, true);
    const BlendedChannel tj = blended(a2, b2, false), pj = blended(a2, b2, true);
    const double g0 = G[0][s], g1 = G[1][s], g2 = G[2][s];
    FilteredChannels f{1.0, 1.0, flag(d == double(float(w.exactD))), 0.0};
    f = addFiltered(f, g0, tf, pf);
    f = addFiltered(f, g1, ti, pi);
    f = addFiltered(f, g2, tj, pj);
    const double okT = flag((d >= w.lo) & (d <= w.hi)) * f.inT;
    const double okP = flag((d >= w.pLo) & (d <= w.pHi)) * f.inP;
    const double exact = f.exact;
    classes[s] = ok * maxOf(exact, maxOf(2.0 * (1.0 - exact) * okT,
                                         3.0 * (1.0 - exact) * (1.0 - okT) * okP));
    units[s] = maxOf(blendUnits(d, w), f.units);
    texels[s] = maxOf(std::fabs(g1 - ti.exact), std::fabs(g2 - tj.exact));
  }
}

ENVMAP_KERNEL
void mipFilteredBlock(const double (*__restrict D)[kBlock], const double (*__restrict L)[kBlock],
                      const double (*__restrict G)[kBlock], int n, const MipSampler& ms,
                      const LodPrecision& strict, const LodPrecision& spec,
                      const LinearPrecision& lStrict, const LinearPrecision& lSpec,
                      double* __restrict classes, double* __restrict units,
                      double* __restrict texels, double (*__restrict Q)[kBlock]) {
  filteredBlock<false>(D, L, G, nullptr, nullptr, n, ms, strict, spec, lStrict, lSpec, classes,
                       units, texels, Q);
}
ENVMAP_KERNEL
void mipQuadsBlock(const double (*__restrict D)[kBlock], const double (*__restrict L)[kBlock],
                   const double (*__restrict G)[kBlock], const QuadTaps& A, const QuadTaps& B,
                   int n, const MipSampler& ms, const LodPrecision& strict,
                   const LodPrecision& spec, const LinearPrecision& lStrict,
                   const LinearPrecision& lSpec, double* __restrict classes,
                   double* __restrict units, double* __restrict texels) {
  filteredBlock<true>(D, L, G, &A, &B, n, ms, strict, spec, lStrict, lSpec, classes, units, texels,
                      nullptr);
}

// Where each LINEAR lookup of a block lands (face, the quad's corner i0, j0, as doubles) on a
// face of n1 texels, and ok = 1 where it is defined and clear of the other faces (onClearFace).
enum PlaceRow { kPlaceOk, kPlaceFace, kPlaceI0, kPlaceJ0, kPlaceRows };
ENVMAP_KERNEL
void placeLinearBlock(const double (*__restrict D)[kBlock], int n, double n1, double sTie,
                      double pTie, double (*__restrict P)[kBlock]) {
  for (int s = 0; s < n; ++s) {
    const double x = D[0][s], y = D[1][s], z = D[2][s];
    const auto [face, m, sc, tc, o1, o2] = onFace(x, y, z);  // selectFace, Table 8.19
    const LevelCoords c = levelCoords(n1, m, sc, tc);
    P[kPlaceOk][s] = definedFlag(x, y, z, m) *
                     flag((o1 < m * pTie) & (o1 < m * sTie) & (o2 < m * pTie) & (o2 < m * sTie));
    P[kPlaceFace][s] = face, P[kPlaceI0][s] = c.i0, P[kPlaceJ0][s] = c.j0;
  }
}

// One block of LINEAR lookups, each on the one quad whose taps T holds (any quad, of any cube
// QuadTable tabulates), as quickJudgeQuad (linear.cpp) judges them, in the same double
// operations: both tiers' footprints in that quad, foldQuad's boxes of all four channels,
// verdictFrom's verdict, bound units and texel error. cls 1, 2, 3: Exact, Allowed,
// QualityWarning; 0 where a footprint leaves the quad, the face is not clear, or it fails.
ENVMAP_KERNEL
void linearQuadsBlock(const double (*__restrict D)[kBlock], const double (*__restrict G)[kBlock],
                      const QuadTapsOf<4>& T, int n, double n1, const LinearPrecision& strictLinear,
                      const LinearPrecision& specLinear, double* __restrict cls,
                      double* __restrict units, double* __restrict texels) {
  // Locals, so that the stores cannot alias them.
  const LinearPrecision lStrict = strictLinear, lSpec = specLinear;
  const double sTie = 1.0 - lStrict.faceTie, pTie = 1.0 - lSpec.faceTie;
  const double rangeT = lStrict.cornerAverage ? 0.0 : 1.0, rangeP = lSpec.cornerAverage ? 0.0 : 1.0;
  for (int s = 0; s < n; ++s) {
    const double x = D[0][s], y = D[1][s], z = D[2][s];
    const auto [face, m, sc, tc, o1, o2] = onFace(x, y, z);  // selectFace, Table 8.19
    double ok = definedFlag(x, y, z, m) *
                flag((o1 < m * pTie) & (o1 < m * sTie) & (o2 < m * pTie) & (o2 < m * sTie));
    const LevelCoords c = levelCoords(n1, m, sc, tc);
    Taps t[4];
    TierWeights wt, wp;
    readQuad(T, s, n1, c, lStrict, lSpec, rangeT, rangeP, 0.0, t, wt, wp);
    ok *= wt.ok * wp.ok;
    const double alpha = c.u - c.i0, beta = c.v - c.j0;
    double exact = 1.0, inT = 1.0, inP = 1.0, u = 0.0, ex[4];
#pragma GCC unroll 4
    for (int ch = 0; ch < 4; ++ch) {  // verdictFrom
      const Channel b = quadChannel(t[ch], alpha, beta, wt, wp, rangeT, rangeP,
                                    lStrict.valueError[ch], lSpec.valueError[ch]);
      const double g = G[ch][s], err = std::fabs(g - b.ex);
      const double half = maxOf(b.pHi - b.ex, b.ex - b.pLo);
      exact *= flag(double(float(b.ex)) == g);
      inT *= flag((g >= b.tLo) & (g <= b.tHi));
      inP *= flag((g >= b.pLo) & (g <= b.pHi));
      u = maxOf(u, err == 0.0 ? 0.0 : err / half);  // a NaN is never settled
      ex[ch] = b.ex;
    }
    cls[s] = ok * maxOf(exact, (1.0 - exact) * maxOf(2.0 * inT, 3.0 * (1.0 - inT) * inP));
    units[s] = u;
    texels[s] = maxOf(std::fabs(G[1][s] - ex[1]), std::fabs(G[2][s] - ex[2]));
  }
}

// textureGrad's scale factors of a block (D: P, dPdx, dPdy in columns 0 .. 8), before the
// logarithm: per sample the exact rho_max and each tier's bounds (rows as LambdaRow), as
// faceDerivatives, derivativeLengths, lambdaRange and exactLambdaOf (lod.cpp) take them, in the
// same double operations, on the face faceChoice selects (its numerators applied to the
// derivatives too); finite[s] = 0 where a derivative is
// infinite or NaN (undefined).
ENVMAP_KERNEL
void gradRhoBlock(const double (*D)[kBlock], int n, double w, const LodPrecision& strict,
                  const LodPrecision& spec, double (*__restrict R)[kBlock],
                  double* __restrict finite) {
  const double sLoF = 1.0 - strict.derivError, sHiF = 1.0 + strict.derivError;
  const double pLoF = 1.0 - spec.derivError, pHiF = 1.0 + spec.derivError;
  const double root2 = std::sqrt(2.0);
  for (int s = 0; s < n; ++s) {
    const double x = D[0][s], y = D[1][s], z = D[2][s];
    const FaceChoice f = faceChoice(x, y, z);
    const double rc = f.m, sc = f.sNumerator(x, y, z), tc = f.tNumerator(x, y, z);
    double fin = 1.0, dv[4];
    for (int g = 0; g < 2; ++g) {  // dPdx, then dPdy
      const double gx = D[3 + 3 * g][s], gy = D[4 + 3 * g][s], gz = D[5 + 3 * g][s];
      fin *= flag((std::fabs(gx) <= kFloatMax) & (std::fabs(gy) <= kFloatMax) &
                  (std::fabs(gz) <= kFloatMax));
      // The numerators' derivatives: sSign g[sAxis], tSign g[tAxis], rSign g[r].
      const double gs = f.sNumerator(gx, gy, gz), gt = f.tNumerator(gx, gy, gz);
      const double gr = f.rNumerator(gx, gy, gz);
      dv[2 * g] = 0.5 * (rc * gs - sc * gr) / (rc * rc);
      dv[2 * g + 1] = 0.5 * (rc * gt - tc * gr) / (rc * rc);
    }
    const double sx = dv[0], tx = dv[1], sy = dv[2], ty = dv[3];
    const double lenX = std::sqrt(sx * sx + tx * tx), lenY = std::sqrt(sy * sy + ty * ty);
    const double ux = std::fabs(sx) * w, vx = std::fabs(tx) * w;
    const double uy = std::fabs(sy) * w, vy = std::fabs(ty) * w;
    const double len = maxOf(lenX * w, lenY * w);
    R[kExact][s] = maxOf(lenX, lenY) * w;
    R[kStrictLo][s] = len * sLoF, R[kStrictHi][s] = len * sHiF;
    R[kSpecLo][s] = maxOf(maxOf(ux, vx), maxOf(uy, vy)) * pLoF;
    R[kSpecHi][s] = maxOf(root2 * (ux + vx), root2 * (uy + vy)) * pHiF;
    finite[s] = fin;
  }
}

// A block's columns for the mip kernels: D the direction (and, but for textureLod, dPdx and
// dPdy), G the readback, L the lambda rows: the lod itself in every row (textureLod), or log2 of
// gradRhoBlock's scale factors (lambdaOf), a sample at a time; for texture()'s implicit
// derivatives the union over the quad's pixels, each on its own face (acceptFor, mip_judge.cpp:
// the level windows are monotonic in lambda, so the union of the windows is the window of the
// least lower and the greatest upper lambda).
struct MipColumns {
  double D[9][kBlock], L[kMipRows][kBlock], G[4][kBlock], finite[kBlock];
  double P[9][kBlock], R[kLambdaRows][kBlock];  // a quad's other pixel, and its rows
  void fill(const glm::vec4* in, const glm::vec4* got, int m, int w, double samplerBias,
            LevelChoice how, const LodPrecision& strict, const LodPrecision& spec) {
    for (int k = 0; k < m; ++k) {
      for (int c = 0; c < 3; ++c) D[c][k] = in[3 * k][c];
      for (int c = 0; c < 4; ++c) G[c][k] = got[k][c];
      // biasRange's sum s.bias + q.bias, and its range's ends.
      const double sum =
          samplerBias + (how == LevelChoice::ImplicitBias ? double(in[3 * k].w) : 0.0);
      L[kBiasSum][k] = sum, L[kBiasLo][k] = std::min(sum, 2.0), L[kBiasHi][k] = std::max(sum, -2.0);
    }
    if (how == LevelChoice::Lod) {  // textureLod: lambda_base is the lod itself, in every tier
      for (int k = 0; k < m; ++k)
        for (int r = 0; r < kLambdaRows; ++r) L[r][k] = in[3 * k].w;
      return;
    }
    for (int k = 0; k < m; ++k)
      for (int c = 0; c < 6; ++c) D[3 + c][k] = in[3 * k + 1 + c / 3][c % 3];
    lambdas(D, m, w, strict, spec, L);
    if (how == LevelChoice::Grad) return;
    for (int corner = 0; corner < 4; ++corner) {
      bool used[kBlock];
      for (int k = 0; k < m; ++k) {  // the pixel at the corner, as acceptFor makes it (float)
        const glm::vec4* q = in + 3 * k;
        const glm::vec3 dir(q[0]), dx(q[1]), dy(q[2]);
        const glm::vec3 p0 = dir - q[1].w * dx - q[2].w * dy;
        const glm::vec3 other = p0 + float(corner & 1) * dx + float(corner >> 1) * dy;
        used[k] = other != dir && isDefinedDirection(other);
        for (int c = 0; c < 3; ++c) P[c][k] = used[k] ? other[c] : dir[c];
        for (int c = 3; c < 9; ++c) P[c][k] = D[c][k];
      }
      lambdas(P, m, w, strict, spec, R);
      for (int k = 0; k < m; ++k) {
        if (!used[k]) continue;
        L[kStrictLo][k] = std::min(L[kStrictLo][k], R[kStrictLo][k]);
        L[kSpecLo][k] = std::min(L[kSpecLo][k], R[kSpecLo][k]);
        L[kStrictHi][k] = std::max(L[kStrictHi][k], R[kStrictHi][k]);
        L[kSpecHi][k] = std::max(L[kSpecHi][k], R[kSpecHi][k]);
      }
    }
  }
  // The rows of directions and derivatives in columns X.
  void lambdas(const double (*X)[kBlock], int m, int w, const LodPrecision& strict,
               const LodPrecision& spec, double (*rows)[kBlock]) {
    gradRhoBlock(X, m, w, strict, spec, rows, finite);
    for (int r = 0; r < kLambdaRows; ++r)
      for (int k = 0; k < m; ++k) rows[r][k] = finite[k] > 0.0 ? lambdaOf(rows[r][k]) : NAN;
  }
};

// Level `size`'s quad (i0, j0) of face f into column k of q: from the level's table, or for an
// inner quad of a face too large for one, its texel ids; false where neither holds it.
template <int C>
bool putTaps(const std::optional<QuadTable>& table, int size, int f, int i0, int j0,
             QuadTapsOf<C>& q, int k) {
  if (table) {
    if (i0 < -1 || j0 < -1 || i0 >= size || j0 >= size) return false;
    const QuadTexels& t = table->at(Face(f), i0, j0);
    for (int tap = 0; tap < 4; ++tap) {
      for (int ch = 0; ch < C; ++ch) q.t[tap][ch][k] = t.t[size_t(tap)][ch];
      q.missing[tap][k] = flag(tap == t.missing);
    }
    return true;
  }
  if (i0 < 0 || j0 < 0 || i0 + 1 >= size || j0 + 1 >= size) return false;
  for (int tap = 0; tap < 4; ++tap) {
    const glm::dvec4 id = texelIdValue({Face(f), i0 + (tap & 1), j0 + (tap >> 1)}, size);
    for (int ch = 0; ch < C; ++ch) q.t[tap][ch][k] = id[ch];
    q.missing[tap][k] = 0.0;
  }
  return true;
}

// The samples of a block that the inner-quad kernel left where a level's quad is an outer one,
// compacted with both levels' taps (B: A's again where the sample does not blend): the quads
// kernel's columns, and what it makes of them.
struct QuadBlock {
  double Q[kQuadRows][kBlock];  // the inner-quad kernel's, a column a sample of the block
  double D[3][kBlock], L[kMipRows][kBlock], G[4][kBlock];
  QuadTaps A, B;
  double classes[kBlock], units[kBlock], texels[kBlock];
  int sample[kBlock];  // the column's sample in the block
  int gather(const MipColumns& c, int m, const double* classes,
             const std::vector<std::optional<QuadTable>>& tables, const MipSampler& s) {
    int k = 0;
    for (int i = 0; i < m; ++i) {
      if (classes[i] != 0.0 || Q[kQuadLevel][i] < 0.0) continue;
      const int a = int(Q[kQuadLevel][i]), f = int(Q[kQuadFace][i]);
      const int b = Q[kQuadBlend][i] > 0.0 ? a + 1 : a;
      const int i0 = int(Q[kQuadI0][i]), j0 = int(Q[kQuadJ0][i]);
      const int i1 = b > a ? int(Q[kQuadI1][i]) : i0, j1 = b > a ? int(Q[kQuadJ1][i]) : j0;
      const int na = s.levelSize(a), nb = s.levelSize(b);
      auto inner = [](int size, int u, int v) {
        return u >= 0 && v >= 0 && u + 1 < size && v + 1 < size;
      };
      if ((inner(na, i0, j0) && inner(nb, i1, j1)) ||  // the inner kernel's verdict stands
          !putTaps(tables[size_t(a)], na, f, i0, j0, A, k) ||
          !putTaps(tables[size_t(b)], nb, f, i1, j1, B, k))
        continue;
      for (int r = 0; r < 3; ++r) D[r][k] = c.D[r][i];
      for (int r = 0; r < kMipRows; ++r) L[r][k] = c.L[r][i];
      for (int r = 0; r < 4; ++r) G[r][k] = c.G[r][i];
      sample[k++] = i;
    }
    return k;
  }
};

// The mip kernels' blocks: the columns of each block of samples filled, then kernel(columns,
// its first sample, its count).
template <typename Kernel>
void forEachMipBlock(const glm::vec4* in, const glm::vec4* got, size_t n, const MipSampler& s,
                     LevelChoice how, const LodPrecision& strict, const LodPrecision& spec,
                     uint8_t* cls, Kernel kernel) {
  const auto c = std::make_unique_for_overwrite<MipColumns>();
  double classes[kBlock];
  for (size_t first = 0; first < n; first += kBlock) {
    const int m = int(std::min<size_t>(kBlock, n - first));
    c->fill(in + 3 * first, got + first, m, s.levelSize(s.base), s.bias, how, strict, spec);
    kernel(*c, first, m, classes);
    for (int k = 0; k < m; ++k) cls[first + k] = uint8_t(classes[k]);
  }
}

}  // namespace

void classifyMipLevels(const glm::vec4* in, const glm::vec4* got, size_t n, const MipSampler& s,
                       LevelChoice how, const LodPrecision& strict, const LodPrecision& spec,
                       uint8_t* cls, double* units) {
  forEachMipBlock(in, got, n, s, how, strict, spec, cls,
                  [&](const MipColumns& c, size_t first, int m, double* classes) {
                    (s.linear ? mipLodBlockLinear : mipLodBlockNearest)(
                        c.D, c.L, c.G, m, s, strict, spec, classes, units + first);
                  });
}

void classifyMipFiltered(const glm::vec4* in, const glm::vec4* got, size_t n, const MipSampler& s,
                         bool seamless, LevelChoice how, const LodPrecision& strict,
                         const LodPrecision& spec, const LinearPrecision& lStrict,
                         const LinearPrecision& lSpec, uint8_t* cls, double* units,
                         double* texels) {
  std::vector<std::optional<QuadTable>> tables(size_t(std::max(s.top, 0)) + 1);
  for (int l = std::max(s.base, 0); l <= s.top; ++l)
    tables[size_t(l)] = quadTable(s.levelSize(l), seamless, texelIdValue);
  const auto q = std::make_unique_for_overwrite<QuadBlock>();
  forEachMipBlock(in, got, n, s, how, strict, spec, cls,
                  [&](const MipColumns& c, size_t first, int m, double* classes) {
                    mipFilteredBlock(c.D, c.L, c.G, m, s, strict, spec, lStrict, lSpec, classes,
                                     units + first, texels + first, q->Q);
                    const int k = q->gather(c, m, classes, tables, s);
                    if (k == 0) return;
                    mipQuadsBlock(q->D, q->L, q->G, q->A, q->B, k, s, strict, spec, lStrict, lSpec,
                                  q->classes, q->units, q->texels);
                    for (int i = 0; i < k; ++i) {
                      if (q->classes[i] == 0.0) continue;
                      const size_t t = size_t(q->sample[i]);
                      classes[t] = q->classes[i];
                      units[first + t] = q->units[i], texels[first + t] = q->texels[i];
                    }
                  });
}

void classifyLinears(const glm::vec4* dirs, const glm::vec4* got, size_t n, int size, bool seamless,
                     TexelValue value, const LinearPrecision& strict, const LinearPrecision& spec,
                     uint8_t* cls, double* units, double* texels) {
  struct Columns {
    double D[3][kBlock], G[4][kBlock], classes[kBlock], P[kPlaceRows][kBlock];
    // The lookups the inner-quad kernel left, on a quad of the table, compacted.
    double QD[3][kBlock], QG[4][kBlock], qClasses[kBlock], qUnits[kBlock], qTexels[kBlock];
    QuadTapsOf<4> T;
    int sample[kBlock];
  };
  const auto c = std::make_unique_for_overwrite<Columns>();
  const std::optional<QuadTable> table = quadTable(size, seamless, value);
  const bool ids = value == texelIdValue;  // the inner-quad kernel's closed form
  for (size_t first = 0; first < n; first += kBlock) {
    const int m = int(std::min<size_t>(kBlock, n - first));
    for (int s = 0; s < m; ++s) {
      for (int k = 0; k < 3; ++k) c->D[k][s] = dirs[first + s][k];
      for (int k = 0; k < 4; ++k) c->G[k][s] = got[first + s][k];
    }
    if (ids)
      classifyLinearBlock(c->D, c->G, m, size, LinearScale(strict, size), LinearScale(spec, size),
                          c->classes, units + first, texels + first);
    else
      std::fill(c->classes, c->classes + m, 0.0);
    if (table) {
      placeLinearBlock(c->D, m, size, 1.0 - strict.faceTie, 1.0 - spec.faceTie, c->P);
      int k = 0;
      for (int s = 0; s < m; ++s) {
        if (c->classes[s] != 0.0 || c->P[kPlaceOk][s] == 0.0 ||
            !putTaps(table, size, int(c->P[kPlaceFace][s]), int(c->P[kPlaceI0][s]),
                     int(c->P[kPlaceJ0][s]), c->T, k))
          continue;
        for (int r = 0; r < 3; ++r) c->QD[r][k] = c->D[r][s];
        for (int r = 0; r < 4; ++r) c->QG[r][k] = c->G[r][s];
        c->sample[k++] = s;
      }
      if (k > 0)
        linearQuadsBlock(c->QD, c->QG, c->T, k, size, strict, spec, c->qClasses, c->qUnits,
                         c->qTexels);
      for (int i = 0; i < k; ++i) {
        if (c->qClasses[i] == 0.0) continue;
        const size_t s = size_t(c->sample[i]);
        c->classes[s] = c->qClasses[i];
        units[first + s] = c->qUnits[i], texels[first + s] = c->qTexels[i];
      }
    }
    for (int s = 0; s < m; ++s) cls[first + s] = uint8_t(c->classes[s]);
  }
}

}  // namespace envmap
