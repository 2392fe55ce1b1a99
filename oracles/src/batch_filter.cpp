#include "envmap/batch.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "envmap/cube.hpp"
#include "envmap/float_bits.hpp"
#include "envmap/linear.hpp"

#include "batch_kernel.hpp"
#include "batch_quad.hpp"

namespace envmap {

using namespace batch;

namespace {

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

}  // namespace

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
      padColumns<3>(c->QD, k), padColumns<4>(c->QG, k), padColumns(c->T, k);
      if (k > 0)
        linearQuadsBlock(c->QD, c->QG, c->T, padded(k), size, strict, spec, c->qClasses, c->qUnits,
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
