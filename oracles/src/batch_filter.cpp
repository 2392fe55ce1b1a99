#include "envmap/batch.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <memory>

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

enum LambdaRow { kExact, kStrictLo, kStrictHi, kSpecLo, kSpecHi, kLambdaRows };

// The sampler's and tiers' numbers the mip kernels read, as locals (so that the stores cannot
// alias them).
struct MipConstants {
  double base, top, q, minLod, maxLod, bias, size, sErr, sStep, pErr, pStep;
  MipConstants(const MipSampler& ms, const LodPrecision& strict, const LodPrecision& spec)
      : base(ms.base),
        top(ms.top),
        q(ms.top - ms.base),
        minLod(ms.minLod),
        maxLod(ms.maxLod),
        bias(ms.bias),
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

// A sample's level windows from its lambda rows (L[r][s]), each step as acceptMip (lod.cpp)
// takes it, in the same double operations: lambda' = lambda_base + bias, d' = level_base +
// clamp(clamp(lambda', min, max), 0, q), the windows widened by the tier's lambda error and
// (LINEAR) delta step. defined: the direction's and the lambdas' (NaN is undefined; an infinite
// lambda is clamped to the chain). [lo, hi] the strict window, [pLo, pHi] the spec's (LINEAR).
struct LevelWindows {
  double defined, exactD, exactLevel, lo, hi, pLo, pHi;
};
template <bool linear>
inline __attribute__((always_inline)) LevelWindows levelWindows(const MipConstants& c,
                                                                const double (*L)[kBlock], int s,
                                                                double directionDefined) {
  const double eL = L[kExact][s], sL = L[kStrictLo][s], sH = L[kStrictHi][s], pL = L[kSpecLo][s],
               pH = L[kSpecHi][s];
  const double defined =
      directionDefined * flag((eL == eL) & (sL == sL) & (sH == sH) & (pL == pL) & (pH == pH));
  auto biased = [&](double l) { return (defined > 0.0 ? l : 0.0) + c.bias; };  // lambda'
  const double sLo = c.coordinate(biased(sL) - c.sErr), sHi = c.coordinate(biased(sH) + c.sErr);
  const double exactD = c.coordinate(biased(eL));
  const double lo = linear ? std::max(c.base, sLo - c.sStep)
                           : std::clamp(std::ceil(sLo + 0.5) - 1.0, c.base, c.top);
  const double hi =
      linear ? std::min(c.top, sHi + c.sStep) : std::clamp(std::floor(sHi + 0.5), c.base, c.top);
  const double cLo = c.coordinate(biased(pL) - c.pErr) - c.pStep;
  const double cHi = c.coordinate(biased(pH) + c.pErr) + c.pStep;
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

// One level's boxes of the texel-id cube where the footprints lie in one inner quad: per tier
// tierBox's, on the level of na texels (innerQuadBoxes, linear.cpp); ok = 0 elsewhere.
struct LevelBoxes {
  double ok, exI, exJ;
  TierBox t, p;
};
inline LevelBoxes levelBoxesAt(double na, double face, double m, double sc, double tc,
                               const LinearPrecision& strict, const LinearPrecision& spec) {
  const double u = 0.5 * (sc / m + 1.0) * na - 0.5, v = 0.5 * (tc / m + 1.0) * na - 0.5;
  const double i0 = floorOf(u), j0 = floorOf(v);  // NaN fails the comparisons below
  const double largest = maxOf(maxOf(maxOf(face, i0 + 1.0), j0 + 1.0), 1.0);
  LevelBoxes b{flag((i0 >= 0.0) & (j0 >= 0.0) & (i0 + 1.0 < na) & (j0 + 1.0 < na)), i0 + (u - i0),
               j0 + (v - j0), tierBox(LinearScale(strict, na), u, v, i0, j0, largest),
               tierBox(LinearScale(spec, na), u, v, i0, j0, largest)};
  return b;
}

// One channel of judgeMipFiltered (mip_judge.cpp): level a's [lo, hi] and exact value, blended
// with level b's by delta where blend, widened by the blend's slack; whether g lies in the box.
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

// One block of trilinear samples (LINEAR within each level and between levels; columns as
// mipLodBlock's) as judgeMipFiltered (mip_judge.cpp) judges them, in the same double
// operations: filteredLevel's d, the level windows, each level's boxes on one inner quad
// (innerQuadBoxes) blended by delta, the channels' bound units and texel error. cls 1, 2, 3:
// Exact, Allowed, QualityWarning; 0 where the footprint of a tier leaves an inner quad, the
// face is not clear, or the sample fails (the full judgement names failures).
ENVMAP_KERNEL
void mipFilteredBlock(const double (*D)[kBlock], const double (*L)[kBlock],
                      const double (*G)[kBlock], int n, const MipSampler& ms,
                      const LodPrecision& strict, const LodPrecision& spec,
                      const LinearPrecision& lStrict, const LinearPrecision& lSpec,
                      double* __restrict classes, double* __restrict units,
                      double* __restrict texels) {
  const MipConstants c(ms, strict, spec);
  const double base = c.base, top = c.top, size = c.size;
  const double sTie = 1.0 - lStrict.faceTie, pTie = 1.0 - lSpec.faceTie;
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
    const double levelT = flag((d >= w.lo) & (d <= w.hi)),
                 levelP = flag((d >= w.pLo) & (d <= w.pHi));
    ok *= flag((d >= base) & (d <= top));  // onChain (NaN and infinities fail)
    const double dd = minOf(maxOf(base, d), top);
    const double hiLevel = std::floor(dd), delta = dd - hiLevel, blend = flag(delta > 0.0);
    const double na = levelSizeOf(size, hiLevel), nb = levelSizeOf(size, hiLevel + 1.0);
    // Each level's footprints inside one inner quad (withinQuad for e = coordError * size).
    const LevelBoxes A = levelBoxesAt(na, face, m, sc, tc, lStrict, lSpec);
    const LevelBoxes B = levelBoxesAt(nb, face, m, sc, tc, lStrict, lSpec);
    ok *= A.ok * A.t.ok * A.p.ok * maxOf(1.0 - blend, B.ok * B.t.ok * B.p.ok);
    const double slack = 0x1p-12 + 0x1p-20 * na;  // blendSlack
    const BlendedChannel tf = blendChannel(blend, delta, slack, face - A.t.slack, face + A.t.slack,
                                           face, face - B.t.slack, face + B.t.slack, face);
    const BlendedChannel pf = blendChannel(blend, delta, slack, face - A.p.slack, face + A.p.slack,
                                           face, face - B.p.slack, face + B.p.slack, face);
    const BlendedChannel ti =
        blendChannel(blend, delta, slack, A.t.loI, A.t.hiI, A.exI, B.t.loI, B.t.hiI, B.exI);
    const BlendedChannel pi =
        blendChannel(blend, delta, slack, A.p.loI, A.p.hiI, A.exI, B.p.loI, B.p.hiI, B.exI);
    const BlendedChannel tj =
        blendChannel(blend, delta, slack, A.t.loJ, A.t.hiJ, A.exJ, B.t.loJ, B.t.hiJ, B.exJ);
    const BlendedChannel pj =
        blendChannel(blend, delta, slack, A.p.loJ, A.p.hiJ, A.exJ, B.p.loJ, B.p.hiJ, B.exJ);
    const double g0 = G[0][s], g1 = G[1][s], g2 = G[2][s];
    auto in = [](double g, const BlendedChannel& b) { return flag((g >= b.lo) & (g <= b.hi)); };
    const double inT = in(g0, tf) * in(g1, ti) * in(g2, tj);
    const double inP = in(g0, pf) * in(g1, pi) * in(g2, pj);
    const double exact = flag(d == double(float(w.exactD))) * flag(g0 == double(float(tf.exact))) *
                         flag(g1 == double(float(ti.exact))) * flag(g2 == double(float(tj.exact)));
    const double okT = levelT * inT, okP = levelP * inP;
    classes[s] = ok * maxOf(exact, maxOf(2.0 * (1.0 - exact) * okT,
                                         3.0 * (1.0 - exact) * (1.0 - okT) * okP));
    // The channels' bound units (off over the spec box's room on that side), the level's.
    auto channelUnits = [](double g, const BlendedChannel& t, const BlendedChannel& p) {
      const double e = t.exact, room = g > e ? p.hi - e : e - p.lo, off = std::fabs(g - e);
      return off == 0.0 ? 0.0 : off / (room > 0.0 ? room : 1.0);
    };
    units[s] = maxOf(
        blendUnits(d, w),
        maxOf(maxOf(channelUnits(g0, tf, pf), channelUnits(g1, ti, pi)), channelUnits(g2, tj, pj)));
    texels[s] = maxOf(std::fabs(g1 - ti.exact), std::fabs(g2 - tj.exact));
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
  double D[9][kBlock], L[kLambdaRows][kBlock], G[4][kBlock], finite[kBlock];
  double P[9][kBlock], R[kLambdaRows][kBlock];  // a quad's other pixel, and its rows
  void fill(const glm::vec4* in, const glm::vec4* got, int m, int w, LevelChoice how,
            const LodPrecision& strict, const LodPrecision& spec) {
    for (int k = 0; k < m; ++k) {
      for (int c = 0; c < 3; ++c) D[c][k] = in[3 * k][c];
      for (int c = 0; c < 4; ++c) G[c][k] = got[k][c];
    }
    if (how == LevelChoice::Lod) {  // textureLod: lambda_base is the lod itself, in every tier
      for (int k = 0; k < m; ++k)
        for (int r = 0; r < kLambdaRows; ++r) L[r][k] = in[3 * k].w;
      return;
    }
    for (int k = 0; k < m; ++k)
      for (int c = 0; c < 6; ++c) D[3 + c][k] = in[3 * k + 1 + c / 3][c % 3];
    lambdas(D, m, w, strict, spec, L);
    if (how != LevelChoice::Implicit) return;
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

}  // namespace

namespace {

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
    c->fill(in + 3 * first, got + first, m, s.levelSize(s.base), how, strict, spec);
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
                         LevelChoice how, const LodPrecision& strict, const LodPrecision& spec,
                         const LinearPrecision& lStrict, const LinearPrecision& lSpec, uint8_t* cls,
                         double* units, double* texels) {
  forEachMipBlock(in, got, n, s, how, strict, spec, cls,
                  [&](const MipColumns& c, size_t first, int m, double* classes) {
                    mipFilteredBlock(c.D, c.L, c.G, m, s, strict, spec, lStrict, lSpec, classes,
                                     units + first, texels + first);
                  });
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
