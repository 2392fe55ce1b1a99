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
  // For numbers (not NaN: the kernels' NaN references are unsettled anyway), as two selects.
  double passes(double ref, double depth) const {
    return ref < depth ? lt : ref == depth ? eq : gt;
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

// (fixed, whether the format is fixed-point, is a template parameter: a float format's taps
// have no step to be within.)
template <bool fixed>
inline __attribute__((always_inline)) void compareLinearVerdicts(
    const double* G, int n, PassMask pass, double step, CompareScale strict, CompareScale spec,
    const CompareColumns& c, double* __restrict cls, double* __restrict units) {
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
      if constexpr (fixed) {
        const double end = flag((dRef == d) & ((d == 0.0) | (d == 1.0)));
        ok *= 1.0 - in * flag(std::fabs(dRef - d) < step) * (1.0 - end);
      }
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

ENVMAP_KERNEL
void compareLinearVerdictsFixed(const double* G, int n, PassMask pass, double step,
                                CompareScale strict, CompareScale spec, const CompareColumns& c,
                                double* cls, double* units) {
  compareLinearVerdicts<true>(G, n, pass, step, strict, spec, c, cls, units);
}
ENVMAP_KERNEL
void compareLinearVerdictsFloat(const double* G, int n, PassMask pass, double step,
                                CompareScale strict, CompareScale spec, const CompareColumns& c,
                                double* cls, double* units) {
  compareLinearVerdicts<false>(G, n, pass, step, strict, spec, c, cls, units);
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
  (f.fixedBits != 0 ? compareLinearVerdictsFixed : compareLinearVerdictsFloat)(
      G, n, pass, f.step(), strict, spec, c, cls, units);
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
  // Not zeroed: each block writes every column it reads.
  const auto columns = std::make_unique_for_overwrite<CompareColumns>();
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

}  // namespace envmap
