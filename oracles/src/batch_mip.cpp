// The mip kernels (batch.hpp's classifyMipLevels and classifyMipFiltered): textureLod,
// textureGrad and texture() samples of a mipmapped cube, NEAREST within a level or trilinear.
#include "envmap/batch.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "envmap/cube.hpp"
#include "envmap/float_bits.hpp"
#include "envmap/linear.hpp"
#include "envmap/lod.hpp"

#include "batch_kernel.hpp"
#include "batch_lod.hpp"
#include "batch_quad.hpp"

namespace envmap {

using namespace batch;

namespace {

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
// a face not clear, off the chain, settled, or each level's quad an inner one), whether it
// blends, the face, each level's quad corner.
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
template <bool anyQuad, bool cornerT = true, bool cornerP = true, bool blends = true>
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
    // selectFace, Table 8.19 (named, not bound: the lambdas below take face).
    const OnFaceColumns at = onFace(x, y, z);
    const double face = at.face, m = at.m, sc = at.sc, tc = at.tc, o1 = at.o1, o2 = at.o2;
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
        readQuad<3, cornerT, cornerP>(q, s, nl, cl, lStrict, lSpec, rangeT, rangeP, 1.0, t, wt,
                                      wp);  // w: 1
        okL = wt.ok * wp.ok;
        const double alpha = cl.u - cl.i0, beta = cl.v - cl.j0;
        f = quadChannel<cornerT, cornerP>(t[0], alpha, beta, wt, wp, rangeT, rangeP,
                                          lStrict.valueError[0], lSpec.valueError[0]);
        i = quadChannel<cornerT, cornerP>(t[1], alpha, beta, wt, wp, rangeT, rangeP,
                                          lStrict.valueError[1], lSpec.valueError[1]);
        j = quadChannel<cornerT, cornerP>(t[2], alpha, beta, wt, wp, rangeT, rangeP,
                                          lStrict.valueError[2], lSpec.valueError[2]);
      };
      level(*A, na, ca, okA, a0, a1, a2);
      if constexpr (blends)
        level(*B, nb, cb, okB, b0, b1, b2);
      else  // no sample blends: the next level is never read
        okB = okA, b0 = a0, b1 = a1, b2 = a2;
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
      // Each level's quad an inner one (the next level's where the sample blends): the
      // verdict below stands, settled or not.
      auto inner = [](const LevelCoords& cl, double nl) __attribute__((always_inline)) {
        return flag((cl.i0 >= 0.0) & (cl.j0 >= 0.0) & (cl.i0 + 1.0 < nl) & (cl.j0 + 1.0 < nl));
      };
      Q[kQuadLevel][s] =
          ok * (1.0 - inner(ca, na) * maxOf(1.0 - blend, inner(cb, nb))) > 0.0 ? hiLevel : -1.0;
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
    if constexpr (!anyQuad) Q[kQuadLevel][s] = classes[s] != 0.0 ? -1.0 : Q[kQuadLevel][s];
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
// The quads kernels, for samples where a level's quad has a missing (seamless corner) tap
// (cornerT: the strict tier takes a range for it, cornerP: the spec tier), or neither has;
// blends false where no sample blends two levels (B unread). A function each, for
// target_clones takes no templates.
#define ENVMAP_QUADS_KERNEL(name, cornerT, cornerP, blends)                                      \
  ENVMAP_KERNEL void name(                                                                       \
      const double(*__restrict D)[kBlock], const double(*__restrict L)[kBlock],                  \
      const double(*__restrict G)[kBlock], const QuadTaps& A, const QuadTaps& B, int n,          \
      const MipSampler& ms, const LodPrecision& strict, const LodPrecision& spec,                \
      const LinearPrecision& lStrict, const LinearPrecision& lSpec, double* __restrict classes,  \
      double* __restrict units, double* __restrict texels) {                                     \
    filteredBlock<true, cornerT, cornerP, blends>(D, L, G, &A, &B, n, ms, strict, spec, lStrict, \
                                                  lSpec, classes, units, texels, nullptr);       \
  }
ENVMAP_QUADS_KERNEL(quadsPlain, false, false, false)
ENVMAP_QUADS_KERNEL(quadsPlainBlending, false, false, true)
ENVMAP_QUADS_KERNEL(quadsCorner, false, true, false)
ENVMAP_QUADS_KERNEL(quadsCornerBlending, false, true, true)
ENVMAP_QUADS_KERNEL(quadsCornerRanges, true, true, false)
ENVMAP_QUADS_KERNEL(quadsCornerRangesBlending, true, true, true)
#undef ENVMAP_QUADS_KERNEL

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

// The samples of a block that the inner-quad kernel left where a level's quad is an outer one,
// compacted with both levels' taps (B: A's again where the sample does not blend): the quads
// kernel's columns, and what it makes of them.
struct QuadBlock {
  bool corner;  // a level's quad of each sample has a missing tap
  bool blends;  // its samples blend two levels (else B is not read)
  double D[3][kBlock], L[kMipRows][kBlock], G[4][kBlock];
  QuadTaps A, B;
  double classes[kBlock], units[kBlock], texels[kBlock];
  size_t sample[kBlock];  // the column's sample in classifyMipFiltered's
  int k = 0;              // columns taken
  // Sample i of c (index: in classifyMipFiltered's), each level's quad (putQuad: ta, tb its
  // table's texels, or null for its texel ids).
  void take(const MipColumns& c, int i, size_t index, const QuadTexels* ta, const QuadTexels* tb,
            int f, int i0, int j0, int i1, int j1, int na, int nb) {
    putQuad(ta, na, f, i0, j0, A, k);
    if (blends) putQuad(tb, nb, f, i1, j1, B, k);
    for (int r = 0; r < 3; ++r) D[r][k] = c.D[r][i];
    for (int r = 0; r < kMipRows; ++r) L[r][k] = c.L[r][i];
    for (int r = 0; r < 4; ++r) G[r][k] = c.G[r][i];
    sample[k++] = index;
  }
  void pad() {  // padColumns
    padColumns<3>(D, k), padColumns<kMipRows>(L, k), padColumns<4>(G, k);
    padColumns(A, k);
    if (blends) padColumns(B, k);
  }
};

// The quads kernel's blocks: [corner][blends], corner where a level's quad has a missing tap,
// blends where the sample blends two levels.
struct QuadBlocks {
  double Q[kQuadRows][kBlock];  // the inner-quad kernel's, a column a sample of the block
  QuadBlock blocks[2][2];
  QuadBlocks() {
    for (int c = 0; c < 2; ++c)
      for (int b = 0; b < 2; ++b) blocks[c][b].corner = c, blocks[c][b].blends = b;
  }
  // A level's quads as gather reads them: its table's (null where its faces are too large for
  // one) and its size.
  struct LevelQuads {
    const QuadTexels* quads;
    int size;
  };
  // Sorts the block's samples that the inner kernel left to the quads' into the blocks: first
  // the list of those (without branches: which they are is not predictable), then each with
  // its taps. A block is judged (flush(block)) as it fills, so that the kernel takes whole
  // blocks; the caller flushes the rest at the end.
  template <typename Flush>
  void gather(const MipColumns& c, int m, size_t first, const LevelQuads* levels,
              const Flush& flush) {
    int list[kBlock], n = 0;
    for (int i = 0; i < m; ++i) {
      list[n] = i;
      n += Q[kQuadLevel][i] >= 0.0;
    }
    for (int k = 0; k < n; ++k) {
      const int i = list[k];
      const int a = int(Q[kQuadLevel][i]), f = int(Q[kQuadFace][i]);
      const int b = Q[kQuadBlend][i] > 0.0 ? a + 1 : a;
      const int i0 = int(Q[kQuadI0][i]), j0 = int(Q[kQuadJ0][i]);
      const int i1 = b > a ? int(Q[kQuadI1][i]) : i0, j1 = b > a ? int(Q[kQuadJ1][i]) : j0;
      // Each level's quad from its table, or for an inner quad of a face too large for one, its
      // texel ids (null); neither: left to the full judgement.
      auto quad = [&](const LevelQuads& l, int qi, int qj, const QuadTexels*& t) {
        t = nullptr;
        if (!l.quads) return innerQuad(l.size, qi, qj);
        if (!QuadTable::holds(l.size, qi, qj)) return false;
        return t = l.quads + QuadTable::index(l.size, Face(f), qi, qj), true;
      };
      const QuadTexels *ta, *tb;
      if (!quad(levels[a], i0, j0, ta) || !quad(levels[b], i1, j1, tb)) continue;
      // (Selects, not branches: which quads have a missing tap is not predictable.)
      const int missA = ta ? ta->missing : -1, missB = tb ? tb->missing : -1;
      const bool corners = (missA >= 0) | (missB >= 0);
      QuadBlock& block = blocks[corners][b > a];
      block.take(c, i, first + size_t(i), ta, tb, f, i0, j0, i1, j1, levels[a].size,
                 levels[b].size);
      if (block.k == kBlock) flush(block);
    }
  }
};

// The mip kernels' blocks: the columns of each block of samples filled, then kernel(columns,
// its first sample, its count), its classes written to cls, then then(columns, first, count).
template <typename Kernel, typename Then = decltype([](const MipColumns&, size_t, int) {})>
void forEachMipBlock(const glm::vec4* in, const glm::vec4* got, size_t n, const MipSampler& s,
                     LevelChoice how, const LodPrecision& strict, const LodPrecision& spec,
                     uint8_t* cls, Kernel kernel, Then then = {}) {
  const auto c = std::make_unique_for_overwrite<MipColumns>();
  double classes[kBlock];
  for (size_t first = 0; first < n; first += kBlock) {
    const int m = int(std::min<size_t>(kBlock, n - first));
    c->fill(in + 3 * first, got + first, m, s.levelSize(s.base), s.bias, how, strict, spec);
    kernel(*c, first, m, classes);
    for (int k = 0; k < m; ++k) cls[first + k] = uint8_t(classes[k]);
    then(*c, first, m);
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
  std::vector<std::optional<QuadTable>> tables(size_t(std::max(s.top, 0)) + 1);  // levels' quads
  std::vector<QuadBlocks::LevelQuads> levels(tables.size());
  for (int l = std::max(s.base, 0); l <= s.top; ++l) {
    tables[size_t(l)] = quadTable(s.levelSize(l), seamless, texelIdValue);
    levels[size_t(l)] = {tables[size_t(l)] ? tables[size_t(l)]->quads() : nullptr, s.levelSize(l)};
  }
  const auto q = std::make_unique<QuadBlocks>();
  // The quads kernel for each block (the strict tier's missing tap its average, the spec
  // tier's a range: the tiers' usual choice; else both generic), its settled samples written.
  using Kernel = decltype(&quadsPlain);
  const bool usual = lStrict.cornerAverage && !lSpec.cornerAverage;
  const Kernel kernels[2][2] = {{quadsPlain, quadsPlainBlending},
                                {usual ? quadsCorner : quadsCornerRanges,
                                 usual ? quadsCornerBlending : quadsCornerRangesBlending}};
  auto flush = [&](QuadBlock& b) {
    b.pad();
    kernels[b.corner][b.blends](b.D, b.L, b.G, b.A, b.B, padded(b.k), s, strict, spec, lStrict,
                                lSpec, b.classes, b.units, b.texels);
    for (int i = 0; i < b.k; ++i) {
      if (b.classes[i] == 0.0) continue;
      const size_t t = b.sample[i];
      cls[t] = uint8_t(b.classes[i]), units[t] = b.units[i], texels[t] = b.texels[i];
    }
    b.k = 0;
  };
  forEachMipBlock(
      in, got, n, s, how, strict, spec, cls,
      [&](const MipColumns& c, size_t first, int m, double* classes) {
        mipFilteredBlock(c.D, c.L, c.G, m, s, strict, spec, lStrict, lSpec, classes, units + first,
                         texels + first, q->Q);
      },
      [&](const MipColumns& c, size_t first, int m) {
        q->gather(c, m, first, levels.data(), flush);
      });
  for (auto& row : q->blocks)
    for (QuadBlock& b : row)
      if (b.k > 0) flush(b);
}

}  // namespace envmap
