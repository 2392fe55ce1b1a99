// What the LINEAR kernels (batch_filter.cpp) and the trilinear ones (batch_mip.cpp) share: a
// tier's box on an inner quad in closed form (quickJudgeLinear's), and on any one quad from its
// taps (QuadTable's, as foldQuad folds them), a channel at a time, in the double operations of
// linear.cpp.
#pragma once

#include <cmath>
#include <optional>

#include <glm/vec4.hpp>

#include "envmap/cube.hpp"
#include "envmap/float_bits.hpp"
#include "envmap/linear.hpp"

#include "batch_kernel.hpp"

namespace envmap::batch {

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

// Columns k .. padded(k) of the rows (each kBlock long) copies of column k - 1: a kernel given
// a multiple of kLanes runs no scalar remainder (which took about a third of the quads kernels'
// time). Nothing where k is 0.
template <int R>
void padColumns(double (*rows)[kBlock], int k) {
  for (int p = k; k > 0 && p < padded(k); ++p)
    for (int r = 0; r < R; ++r) rows[r][p] = rows[r][k - 1];
}
template <int C>
void padColumns(QuadTapsOf<C>& q, int k) {
  for (auto& tap : q.t) padColumns<C>(tap, k);
  padColumns<4>(q.missing, k);
}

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
// range where the tier takes a range for it (range 1), widened by its slack. Where no sample
// has a missing tap, or a tier takes none (cornerT, cornerP false), both ends are the taps
// themselves, and one fold gives the same [lo, hi].
struct Taps {
  double t[4], m[4];
};
template <bool cornerT = true, bool cornerP = true>
inline __attribute__((always_inline)) Channel quadChannel(const Taps& x, double alpha, double beta,
                                                          const TierWeights& wt,
                                                          const TierWeights& wp, double rangeT,
                                                          double rangeP, double veT, double veP) {
  double mLo = INFINITY, mHi = -INFINITY;  // the other three's range
  if constexpr (cornerT || cornerP) {
#pragma GCC unroll 4
    for (int k = 0; k < 4; ++k) {
      mLo = minOf(mLo, x.m[k] > 0.0 ? INFINITY : x.t[k]);
      mHi = maxOf(mHi, x.m[k] > 0.0 ? -INFINITY : x.t[k]);
    }
  }
  auto fold = [&]<bool corner>(const TierWeights& w, double range, double ve, double& lo,
                               double& hi) __attribute__((always_inline)) {
    lo = INFINITY, hi = -INFINITY;
    if constexpr (corner) {
      auto end = [&](int k, double e) __attribute__((always_inline)) {
        return x.m[k] * range > 0.0 ? e : x.t[k];
      };
      foldBlends(end(0, mLo), end(1, mLo), end(2, mLo), end(3, mLo), w, lo, hi);
      foldBlends(end(0, mHi), end(1, mHi), end(2, mHi), end(3, mHi), w, lo, hi);
    } else {
      foldBlends(x.t[0], x.t[1], x.t[2], x.t[3], w, lo, hi);
    }
    lo -= w.slack + ve, hi += w.slack + ve;
  };
  Channel c;
  c.ex = lerpOf(lerpOf(x.t[0], x.t[1], alpha), lerpOf(x.t[2], x.t[3], alpha), beta);
  fold.template operator()<cornerT>(wt, rangeT, veT, c.tLo, c.tHi);
  fold.template operator()<cornerP>(wp, rangeP, veP, c.pLo, c.pHi);
  return c;
}

// Sample s's quad from the taps' columns q, a channel each (t), and each tier's weights on
// a face of n1 texels (tierWeights), their slack from foldQuad's largest |texel| of the tier:
// from `largest` up (1 where the w channel, 1 in every texel of the texel-id cube, is not read).
template <int C, bool cornerT = true, bool cornerP = true>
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
      t[ch].t[tap] = q.t[tap][ch][s];
      t[ch].m[tap] = cornerT || cornerP ? q.missing[tap][s] : 0.0;
      // A range's ends are texels of the quad; an average is a value of its own.
      const double v = std::fabs(t[ch].t[tap]);
      largestT = maxOf(largestT, cornerT && t[ch].m[tap] * rangeT > 0.0 ? 0.0 : v);
      largestP = maxOf(largestP, cornerP && t[ch].m[tap] * rangeP > 0.0 ? 0.0 : v);
    }
  wt = tierWeights(strict, n1, c, largestT);
  wp = tierWeights(spec, n1, c, largestP);
}

// Quad (i0, j0) of face f of a level of `size` texels into column k of q: its texels t from the
// level's table, or where t is null (an inner quad of a face too large for one) its texel ids.
template <int C>
void putQuad(const QuadTexels* t, int size, int f, int i0, int j0, QuadTapsOf<C>& q, int k) {
  for (int tap = 0; tap < 4; ++tap) {
    const glm::dvec4 id =
        t ? t->t[size_t(tap)] : texelIdValue({Face(f), i0 + (tap & 1), j0 + (tap >> 1)}, size);
    for (int ch = 0; ch < C; ++ch) q.t[tap][ch][k] = id[ch];
    q.missing[tap][k] = flag(t && tap == t->missing);
  }
}

// The same from the level's table, or for an inner quad of a face too large for one, its texel
// ids; false where neither holds it.
template <int C>
bool putTaps(const std::optional<QuadTable>& table, int size, int f, int i0, int j0,
             QuadTapsOf<C>& q, int k) {
  if (table ? !table->holds(i0, j0) : !innerQuad(size, i0, j0)) return false;
  putQuad(table ? &table->at(Face(f), i0, j0) : nullptr, size, f, i0, j0, q, k);
  return true;
}

}  // namespace envmap::batch
