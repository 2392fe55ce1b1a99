#include "envmap/compare.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "envmap/float_bits.hpp"
#include "envmap/gather.hpp"

namespace envmap {

bool comparePasses(CompareOp op, double ref, double depth) {
  switch (op) {
    case CompareOp::Never:
      return false;
    case CompareOp::Less:
      return ref < depth;
    case CompareOp::Equal:
      return ref == depth;
    case CompareOp::LessOrEqual:
      return ref <= depth;
    case CompareOp::Greater:
      return ref > depth;
    case CompareOp::NotEqual:
      return ref != depth;
    case CompareOp::GreaterOrEqual:
      return ref >= depth;
    case CompareOp::Always:
      return true;
  }
  return false;
}

double DepthFormat::reference(float ref) const {
  return fixedBits ? std::clamp(double(ref), 0.0, 1.0) : double(ref);
}

uint8_t compareResults(CompareOp op, float ref, double depth, const DepthFormat& f) {
  const double d = f.reference(ref);
  auto bit = [&](double r) { return uint8_t(comparePasses(op, r, depth) ? 2 : 1); };
  uint8_t bits = bit(d);
  // Below, at or above D_t: any of them, but at the ends, where 0 and 2^bits - 1 stand for 0.0
  // and 1.0 exactly and a clamped reference is exactly either.
  const bool end = d == depth && (depth == 0.0 || depth == 1.0);
  if (f.fixedBits && std::fabs(d - depth) < f.step() && !end)
    bits |= bit(depth - f.step()) | bit(depth) | bit(depth + f.step());
  // A denormal reference may reach the sampler as zero (GLSL 4.60 §4.7.1: denormalized values
  // may be flushed to zero; Vulkan's shaderDenormPreserveFloat32 is optional).
  if (std::fpclassify(ref) == FP_SUBNORMAL) bits |= bit(f.reference(0.0f));
  return bits;
}

uint8_t acceptCompareNearest(const glm::vec3& r, float ref, int size, CompareOp op,
                             const DepthFormat& f, DepthValue depth, const LookupPrecision& p) {
  const LookupAcceptance a = acceptLookup(r, size, p);
  if (!a.defined) return 0;
  uint8_t bits = 0;
  for (int k = 0; k < a.rangeCount && bits != 3; ++k) {
    const TexelRange& t = a.ranges[k];
    for (int j = t.j0; j <= t.j1; ++j)
      for (int i = t.i0; i <= t.i1; ++i)
        bits |= compareResults(op, ref, depth({t.face, i, j}, size), f);
  }
  return bits;
}

namespace {

// compareResults of each real tap of q (0 for the missing corner).
std::array<uint8_t, 4> tapResults(const GatherQuad& q, float ref, int size, CompareOp op,
                                  const DepthFormat& f, DepthValue depth) {
  std::array<uint8_t, 4> bits{};
  for (int k = 0; k < 4; ++k)
    if (k != q.missing) bits[k] = compareResults(op, ref, depth(q.taps[k], size), f);
  return bits;
}

// The lowest and highest comparison tap k of q may give (its compareResults bits); the missing
// corner tap, the average of the three (strict) or anything between them (spec).
std::array<std::array<double, 2>, 4> tapRanges(const GatherQuad& q,
                                               const std::array<uint8_t, 4>& bits, bool strict) {
  std::array<std::array<double, 2>, 4> c{};
  double lo = 1.0, hi = 0.0, sumLo = 0.0, sumHi = 0.0;
  for (int k = 0; k < 4; ++k) {
    if (k == q.missing) continue;
    c[k] = {bits[k] & 1 ? 0.0 : 1.0, bits[k] & 2 ? 1.0 : 0.0};
    lo = std::min(lo, c[k][0]), hi = std::max(hi, c[k][1]);
    sumLo += c[k][0], sumHi += c[k][1];
  }
  if (q.missing >= 0)
    c[q.missing] = strict ? std::array{sumLo / 3.0, sumHi / 3.0} : std::array{lo, hi};
  return c;
}

// The weights of the taps in gather order (i0, j1), (i1, j1), (i1, j0), (i0, j0).
std::array<double, 4> weights(double a, double b) {
  return {(1.0 - a) * b, a * b, a * (1.0 - b), (1.0 - a) * (1.0 - b)};
}

// Quad (i0, j0)'s taps c (tapRanges) folded into acc: the spec tier's range of the taps; the
// strict tier's blend, bilinear in (alpha, beta) and rising with each comparison, so its
// extremes lie at the corners of the weights' box (u, v) +- e, every comparison at its low or
// its high end.
void foldCompareQuad(const std::array<std::array<double, 2>, 4>& c, double u, double v, int i0,
                     int j0, double e, bool strict, CompareInterval& acc) {
  if (!strict) {
    for (const auto& t : c) acc.lo = std::min(acc.lo, t[0]), acc.hi = std::max(acc.hi, t[1]);
    return;
  }
  const double a[2] = {std::clamp(u - e - i0, 0.0, 1.0), std::clamp(u + e - i0, 0.0, 1.0)};
  const double b[2] = {std::clamp(v - e - j0, 0.0, 1.0), std::clamp(v + e - j0, 0.0, 1.0)};
  for (double x : a)
    for (double y : b) {
      const std::array<double, 4> w = weights(x, y);
      double lo = 0.0, hi = 0.0;
      for (int k = 0; k < 4; ++k) lo += w[k] * c[k][0], hi += w[k] * c[k][1];
      acc.lo = std::min(acc.lo, lo), acc.hi = std::max(acc.hi, hi);
    }
}

// The filter's own arithmetic on the folded interval: valueUlps of 1.0, the largest comparison.
void addFilterSlack(CompareInterval& acc, const LinearPrecision& p) {
  const double slack = p.valueUlps * 0x1p-23;
  acc.lo = std::max(0.0, acc.lo - slack), acc.hi = std::min(1.0, acc.hi + slack);
}

// The blend of q's comparisons as exact arithmetic gives them, by the weights of (alpha, beta);
// the missing corner the average of the three.
double exactBlend(const GatherQuad& q, float ref, int size, CompareOp op, const DepthFormat& f,
                  DepthValue depth, double alpha, double beta) {
  const std::array<double, 4> w = weights(alpha, beta);
  double exact = 0.0, sum = 0.0;
  for (int k = 0; k < 4; ++k)
    if (k != q.missing) {
      const double c = comparePasses(op, f.reference(ref), depth(q.taps[k], size)) ? 1.0 : 0.0;
      exact += w[k] * c, sum += c;
    }
  if (q.missing >= 0) exact += w[q.missing] * sum / 3.0;
  return exact;
}

}  // namespace

DepthValue DepthValue::tabulated(int size) const {
  DepthValue d = *this;
  d.table = texelTable(fn, size, layer), d.tableSize = size;
  return d;
}

bool readsCompareGather(const GatherQuad& q, const float got[4], float ref, int size, CompareOp op,
                        const DepthFormat& f, DepthValue depth, bool strict, bool exact) {
  double lo = 1.0, hi = 0.0, sum = 0.0;
  for (int k = 0; k < 4; ++k) {
    if (k == q.missing) continue;
    const double d = depth(q.taps[k], size);
    const bool pass = comparePasses(op, f.reference(ref), d);
    const uint8_t bits = exact ? uint8_t(pass ? 2 : 1) : compareResults(op, ref, d, f);
    if (!((got[k] == 0.0f && (bits & 1)) || (got[k] == 1.0f && (bits & 2)))) return false;
    lo = std::min(lo, double(got[k])), hi = std::max(hi, double(got[k])), sum += got[k];
  }
  if (q.missing < 0) return true;
  // The average in float arithmetic: within 4 ULPs of a third of the sum.
  const double g = got[q.missing], avg = sum / 3.0;
  return strict || exact ? std::fabs(g - avg) <= 4.0 * 0x1p-24 : g >= lo && g <= hi;
}

double exactCompareLinear(const glm::vec3& r, float ref, int size, bool seamless, CompareOp op,
                          const DepthFormat& f, DepthValue depth) {
  const Face face = selectFace(r);
  const FaceCoord st = faceCoord(r, face);
  const double u = st.s * size - 0.5, v = st.t * size - 0.5;
  const int i0 = floorToInt(u), j0 = floorToInt(v);
  return exactBlend(gatherQuad(face, i0, j0, size, seamless), ref, size, op, f, depth, u - i0,
                    v - j0);
}

CompareInterval acceptCompareLinear(const glm::vec3& r, float ref, int size, bool seamless,
                                    CompareOp op, const DepthFormat& f, DepthValue depth,
                                    const LinearPrecision& p, bool strict) {
  CompareInterval acc;
  if (!isDefinedDirection(r)) return acc;
  acc.defined = true;
  acc.lo = INFINITY, acc.hi = -INFINITY;
  const double e = p.coordError * size + p.weightError;
  forEachReachableQuad(r, size, e, p.faceTie, [&](Face face, double u, double v, int i0, int j0) {
    const GatherQuad q = gatherQuad(face, std::clamp(i0, -1, size - 1),
                                    std::clamp(j0, -1, size - 1), size, seamless);
    foldCompareQuad(tapRanges(q, tapResults(q, ref, size, op, f, depth), strict), u, v, i0, j0, e,
                    strict, acc);
  });
  addFilterSlack(acc, p);
  return acc;
}

CompareLinearTiers compareLinearTiers(const glm::vec3& r, float ref, int size, bool seamless,
                                      CompareOp op, const DepthFormat& f, DepthValue depth,
                                      const Tiers<LinearPrecision>& tiers) {
  CompareLinearTiers t;
  if (!isDefinedDirection(r)) return t;
  t.defined = true;
  const double es = tiers.strict.coordError * size + tiers.strict.weightError;
  const double ep = tiers.spec.coordError * size + tiers.spec.weightError;
  const std::optional<OnFace> at = onClearFace(r, size, tiers);
  if (!at || !withinQuad(at->u, at->v, es, at->i0, at->j0) ||
      !withinQuad(at->u, at->v, ep, at->i0, at->j0)) {
    t.exact = exactCompareLinear(r, ref, size, seamless, op, f, depth);
    t.strict = acceptCompareLinear(r, ref, size, seamless, op, f, depth, tiers.strict, true);
    t.spec = acceptCompareLinear(r, ref, size, seamless, op, f, depth, tiers.spec, false);
    return t;
  }
  // The one quad every tier reaches, i0 = floor(u) within [-1, size - 1]: as the three
  // functions compute it there, its taps compared once.
  const auto [face, u, v, i0, j0] = *at;
  const GatherQuad q = gatherQuad(face, i0, j0, size, seamless);
  const std::array<uint8_t, 4> bits = tapResults(q, ref, size, op, f, depth);
  t.exact = exactBlend(q, ref, size, op, f, depth, u - i0, v - j0);
  for (CompareInterval* acc : {&t.strict, &t.spec}) {
    const bool strict = acc == &t.strict;
    acc->defined = true, acc->lo = INFINITY, acc->hi = -INFINITY;
    foldCompareQuad(tapRanges(q, bits, strict), u, v, i0, j0, strict ? es : ep, strict, *acc);
    addFilterSlack(*acc, strict ? tiers.strict : tiers.spec);
  }
  return t;
}

}  // namespace envmap
