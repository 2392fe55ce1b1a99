#include "envmap/linear.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include <glm/common.hpp>

#include "envmap/float_bits.hpp"

namespace envmap {
namespace {

glm::dvec4 lerp(const glm::dvec4& a, const glm::dvec4& b, double t) {
  return a + (b - a) * t;
}

using Quad = QuadTexels;

// Without seamless filtering each tap's indices go through the wrap mode (wrap.hpp); a tap of
// the border reads the border colour (0, 0, 0, 0).
Quad fetchQuad(Face f, int i0, int j0, int size, bool seamless, TexelValue value, Wrap wrap) {
  Quad q;
  for (int k = 0; k < 4; ++k) {
    int i = i0 + (k & 1), j = j0 + (k >> 1);
    const bool outI = i < 0 || i >= size, outJ = j < 0 || j >= size;
    if (!seamless || (!outI && !outJ)) {
      i = wrapIndex(i, size, wrap);
      j = wrapIndex(j, size, wrap);
      q.t[k] = i == kBorderTexel || j == kBorderTexel ? glm::dvec4(0.0) : value({f, i, j}, size);
    } else if (outI && outJ) {
      q.missing = k;
    } else {
      q.t[k] = value(*adjacentTexel(f, i, j, size), size);
    }
  }
  if (q.missing >= 0) {
    glm::dvec4 sum(0.0);
    for (int k = 0; k < 4; ++k)
      if (k != q.missing) sum += q.t[k];
    q.t[q.missing] = sum / 3.0;
  }
  // A missing corner counts as its average: equal to the others only where they are equal (and
  // then their range, which the spec tier takes for it, is that value too).
  q.uniform = q.t[1] == q.t[0] && q.t[2] == q.t[0] && q.t[3] == q.t[0];
  return q;
}

// fetchQuad for every quad of a cube's faces, [face][j0 + 1][i0 + 1]: the seamless neighbours
// and the texel values are the same for every sample of a cube. Built once a process for the
// last few cubes asked for (the judging threads are new for every chunk of samples), and
// remembered per thread, so that a lookup takes no lock. A mip chain's judge asks for every
// level of its chain, seamless and not (7 levels of 64 .. 1, twice: 14 cubes, 5 MiB), so as
// many are kept. Null for faces larger than QuadTable::kMaxSize.
constexpr int kCachedCubes = 16;
using Quads = std::shared_ptr<const std::vector<Quad>>;
struct CachedCube {
  int size = 0;
  bool seamless = false;
  Wrap wrap = Wrap::ClampToEdge;
  TexelValue value = nullptr;
  Quads quads;
  bool is(int n, bool s, TexelValue v, Wrap w) const {
    return quads && size == n && seamless == s && wrap == w && value == v;
  }
};
struct CubeCache {
  std::array<CachedCube, kCachedCubes> cubes;
  int next = 0;  // the one replaced next
  const CachedCube* find(int size, bool seamless, TexelValue value, Wrap wrap) const {
    for (const CachedCube& c : cubes)
      if (c.is(size, seamless, value, wrap)) return &c;
    return nullptr;
  }
  const CachedCube& put(CachedCube c) {
    CachedCube& slot = cubes[size_t(next)];
    next = (next + 1) % kCachedCubes;
    return slot = std::move(c);
  }
};
const Quads& cachedQuads(int size, bool seamless, TexelValue value, Wrap wrap) {
  static const Quads none;
  if (size > QuadTable::kMaxSize) return none;
  if (seamless) wrap = Wrap::ClampToEdge;  // ignored (wrap.hpp)
  thread_local CubeCache mine;
  if (const CachedCube* c = mine.find(size, seamless, value, wrap)) return c->quads;
  static std::mutex lock;
  static CubeCache shared;
  const std::lock_guard<std::mutex> hold(lock);
  if (const CachedCube* c = shared.find(size, seamless, value, wrap)) return mine.put(*c).quads;
  auto quads = std::make_shared<std::vector<Quad>>();
  quads->reserve(size_t(kFaceCount) * size_t(size + 1) * size_t(size + 1));
  for (int face = 0; face < kFaceCount; ++face)
    for (int j = -1; j < size; ++j)
      for (int i = -1; i < size; ++i)
        quads->push_back(fetchQuad(Face(face), i, j, size, seamless, value, wrap));
  return mine.put(shared.put({size, seamless, wrap, value, std::move(quads)})).quads;
}

Quad quadAt(Face f, int i0, int j0, int size, bool seamless, TexelValue value,
            Wrap wrap = Wrap::ClampToEdge) {
  const Quads& quads = cachedQuads(size, seamless, value, wrap);
  if (!quads || !QuadTable::holds(size, i0, j0))
    return fetchQuad(f, i0, j0, size, seamless, value, wrap);
  return (*quads)[QuadTable::index(size, f, i0, j0)];
}

glm::dvec4 blend(const Quad& q, double a, double b) {
  return lerp(lerp(q.t[0], q.t[1], a), lerp(q.t[2], q.t[3], a), b);
}

// The weights quad (i0, j0) can take for the coordinate (u, v) within e of it: the interval
// within the quad, widened by the weights' snapping.
struct WeightBox {
  double as[2], bs[2];
};
WeightBox weightBox(double u, double v, int i0, int j0, double e, const LinearPrecision& p) {
  const double a0 = std::clamp(u - e - i0, 0.0, 1.0), a1 = std::clamp(u + e - i0, 0.0, 1.0);
  const double b0 = std::clamp(v - e - j0, 0.0, 1.0), b1 = std::clamp(v + e - j0, 0.0, 1.0);
  return {{std::max(0.0, a0 - p.weightError), std::min(1.0, a1 + p.weightError)},
          {std::max(0.0, b0 - p.weightError), std::min(1.0, b1 + p.weightError)}};
}

// Folds the blends quad q can give over the weights w into [lo, hi], and its largest |texel|
// into `largest`. The blend is bilinear in (alpha, beta) and linear in the missing texel: its
// extremes lie at the corners of the weight box, with the missing texel at an end of its range.
void foldQuad(Quad q, const WeightBox& w, bool cornerAverage, glm::dvec4& lo, glm::dvec4& hi,
              double& largest) {
  std::array<glm::dvec4, 2> missing = {q.t[std::max(q.missing, 0)], q.t[std::max(q.missing, 0)]};
  if (q.missing >= 0 && !cornerAverage) {
    missing = {glm::dvec4(INFINITY), glm::dvec4(-INFINITY)};
    for (int k = 0; k < 4; ++k)
      if (k != q.missing) missing = {glm::min(missing[0], q.t[k]), glm::max(missing[1], q.t[k])};
  }
  for (const glm::dvec4& m : missing) {
    if (q.missing >= 0) q.t[q.missing] = m;
    for (const glm::dvec4& t : q.t)
      for (int c = 0; c < 4; ++c) largest = std::max(largest, std::fabs(t[c]));
    for (double a : w.as) {  // blend(q, a, b), its inner lerps shared by both b
      const glm::dvec4 top = lerp(q.t[0], q.t[1], a), bottom = lerp(q.t[2], q.t[3], a);
      for (double b : w.bs) {
        const glm::dvec4 x = lerp(top, bottom, b);
        lo = glm::min(lo, x);
        hi = glm::max(hi, x);
      }
    }
  }
}

// The verdict on `got` from the exact blend and each tier's box (the exact blend does not
// depend on the tier).
LinearVerdict verdictFrom(const glm::dvec4& exactBlend, const glm::dvec4& strictLo,
                          const glm::dvec4& strictHi, const glm::dvec4& specLo,
                          const glm::dvec4& specHi, const glm::vec4& got) {
  bool exact = true, inStrict = true, inSpec = true;
  double units = 0.0;
  for (int c = 0; c < 4; ++c) {
    const double g = got[c];
    exact = exact && float(exactBlend[c]) == got[c];
    inStrict = inStrict && g >= strictLo[c] && g <= strictHi[c];
    inSpec = inSpec && g >= specLo[c] && g <= specHi[c];
    const double err = std::fabs(g - exactBlend[c]);
    const double half = std::max(specHi[c] - exactBlend[c], exactBlend[c] - specLo[c]);
    units = std::max(units, err == 0.0 ? 0.0 : (std::isnan(g) ? INFINITY : err / half));
  }
  const double texels = std::max(std::fabs(got.y - exactBlend.y), std::fabs(got.z - exactBlend.z));
  return {classify(exact, inStrict, inSpec), units, texels};
}

}  // namespace

std::optional<QuadTable> quadTable(int size, bool seamless, TexelValue value, Wrap wrap) {
  const Quads& quads = cachedQuads(size, seamless, value, wrap);
  if (!quads) return std::nullopt;
  return QuadTable(size, quads);
}

glm::dvec4 texelIdValue(const Texel& t, int) {
  return {double(t.face), double(t.i), double(t.j), 1.0};
}

glm::dvec4 cornerIdValue(const Texel& t, int size) {
  // The texel centre on its face, as a direction; the corner is the sign of each component.
  const double sc = 2.0 * (t.i + 0.5) / size - 1.0, tc = 2.0 * (t.j + 0.5) / size - 1.0;
  const glm::dvec3 d = directionOnFace(t.face, sc, tc);
  return {d.x < 0 ? -1.0 : 1.0, d.y < 0 ? -1.0 : 1.0, d.z < 0 ? -1.0 : 1.0, 1.0};
}

std::optional<Texel> adjacentTexel(Face f, int i, int j, int size) {
  const bool outI = i < 0 || i >= size, outJ = j < 0 || j >= size;
  if (outI == outJ) return std::nullopt;  // inside, or a corner
  const double sc = 2.0 * (i + 0.5) / size - 1.0, tc = 2.0 * (j + 0.5) / size - 1.0;
  const glm::dvec3 d = directionOnFace(f, sc, tc);
  const glm::vec3 r(d);  // exact: sc, tc are multiples of 1/size
  return nearestTexel(r, size);
}

LinearPrecision LinearPrecision::strict(int bits) {
  return {0x1p-22, 0.5 * std::ldexp(1.0, -bits), 0.0, 4.0, true};
}
LinearPrecision LinearPrecision::spec(int bits) {
  return {0x1p-20, std::ldexp(1.0, -bits), 0x1p-20, 16.0, false};
}

LinearAcceptance acceptLinear(const glm::vec3& r, int size, bool seamless, TexelValue value,
                              const LinearPrecision& p, Wrap wrap) {
  LinearAcceptance acc;
  if (!isDefinedDirection(r)) return acc;
  acc.defined = true;
  {
    const Face f = selectFace(r);
    const FaceCoord st = faceCoord(r, f);
    const double u = st.s * size - 0.5, v = st.t * size - 0.5;
    const int i0 = floorToInt(u), j0 = floorToInt(v);
    acc.exact = blend(quadAt(f, i0, j0, size, seamless, value, wrap), u - i0, v - j0);
  }
  acc.lo = glm::dvec4(INFINITY);
  acc.hi = glm::dvec4(-INFINITY);
  double largest = 0.0;
  const double e = p.coordError * size;
  forEachReachableQuad(r, size, e, p.faceTie, [&](Face f, double u, double v, int i0, int j0) {
    foldQuad(quadAt(f, i0, j0, size, seamless, value, wrap), weightBox(u, v, i0, j0, e, p),
             p.cornerAverage, acc.lo, acc.hi, largest);
  });
  const double slack = p.valueUlps * ulpF32(largest);  // the blend's own float arithmetic
  acc.lo -= slack + p.valueError;
  acc.hi += slack + p.valueError;
  return acc;
}

LinearAnswer answerLinear(const glm::vec3& r, int size, bool seamless, TexelValue value,
                          const Tiers<LinearPrecision>& tiers, Wrap wrap) {
  LinearAnswer a{acceptLinear(r, size, seamless, value, tiers.strict, wrap), {}};
  if (a.strict.defined) a.spec = acceptLinear(r, size, seamless, value, tiers.spec, wrap);
  return a;
}

LinearVerdict judgeLinear(const glm::vec3& r, int size, bool seamless, TexelValue value,
                          const glm::vec4& got, const Tiers<LinearPrecision>& tiers, Wrap wrap) {
  const auto [strict, spec] = answerLinear(r, size, seamless, value, tiers, wrap);
  if (!strict.defined) return {Verdict::Undefined, 0.0, 0.0};
  return verdictFrom(strict.exact, strict.lo, strict.hi, spec.lo, spec.hi, got);
}

std::optional<OnFace> onClearFace(const glm::vec3& r, int size,
                                  const Tiers<LinearPrecision>& tiers) {
  if (!isDefinedDirection(r)) return std::nullopt;
  const Face f = selectFace(r);
  const double ma = majorMagnitude(r);
  for (int axis = 0; axis < 3; ++axis)
    if (axis != axisOf(f) && (!(std::fabs(double(r[axis])) < ma * (1.0 - tiers.spec.faceTie)) ||
                              !(std::fabs(double(r[axis])) < ma * (1.0 - tiers.strict.faceTie))))
      return std::nullopt;
  const FaceCoord st = faceCoord(r, f);
  const double u = st.s * size - 0.5, v = st.t * size - 0.5;
  return OnFace{f, u, v, floorToInt(u), floorToInt(v)};
}

bool withinQuad(double u, double v, double e, int i0, int j0) {
  return floorToInt(u - e) == i0 && floorToInt(u + e) == i0 && floorToInt(v - e) == j0 &&
         floorToInt(v + e) == j0;
}

std::optional<LinearVerdict> quickJudgeUniform(const glm::vec3& r, int size, bool seamless,
                                               TexelValue value, const glm::vec4& got,
                                               const Tiers<LinearPrecision>& tiers) {
  if (!isDefinedDirection(r)) return std::nullopt;
  // The quads acceptLinear visits for the spec tier, which hold the strict tier's (its faces
  // tie within 2^-20, its footprint is the wider), all holding the one value t.
  const LinearPrecision& p = tiers.spec;
  const double ma = majorMagnitude(r);
  const double e = p.coordError * size;
  std::optional<glm::dvec4> t;
  for (int axis = 0; axis < 3; ++axis) {
    const float c = r[axis];
    if (std::fabs(double(c)) < ma * (1.0 - p.faceTie)) continue;
    const Face f = faceOn(axis, std::signbit(c));
    const FaceCoord st = faceCoord(r, f);
    const double u = st.s * size - 0.5, v = st.t * size - 0.5;
    for (int i0 = floorToInt(u - e); i0 <= floorToInt(u + e); ++i0)
      for (int j0 = floorToInt(v - e); j0 <= floorToInt(v + e); ++j0) {
        const Quad q = quadAt(f, i0, j0, size, seamless, value);
        if (!q.uniform || (t && *t != q.t[0])) return std::nullopt;
        t = q.t[0];
      }
  }
  if (!t || tiers.strict.coordError > p.coordError || tiers.strict.faceTie > p.faceTie)
    return std::nullopt;
  // Every blend of four equal values is that value (lerp: t + (t - t) a), so each tier's box
  // is t widened by its slack, as acceptLinear widens it.
  const double largest =
      std::max({std::fabs(t->x), std::fabs(t->y), std::fabs(t->z), std::fabs(t->w)});
  const double strict = tiers.strict.valueUlps * ulpF32(largest),
               spec = p.valueUlps * ulpF32(largest);
  return verdictFrom(*t, *t - strict - tiers.strict.valueError,
                     *t + strict + tiers.strict.valueError, *t - spec - p.valueError,
                     *t + spec + p.valueError, got);
}

std::optional<LinearBoxes> quickAcceptLinear(const glm::vec3& r, int size, bool seamless,
                                             TexelValue value,
                                             const Tiers<LinearPrecision>& tiers) {
  const std::optional<OnFace> at = onClearFace(r, size, tiers);
  if (!at) return std::nullopt;
  const auto [f, u, v, i0, j0] = *at;
  const Quad q = quadAt(f, i0, j0, size, seamless, value);
  LinearBoxes b;  // as acceptLinear builds them from this one quad
  for (int k = 0; k < 2; ++k) {
    const LinearPrecision& p = k == 0 ? tiers.strict : tiers.spec;
    const double e = p.coordError * size;
    if (!withinQuad(u, v, e, i0, j0)) return std::nullopt;
    b.lo[k] = glm::dvec4(INFINITY), b.hi[k] = glm::dvec4(-INFINITY);
    double largest = 0.0;
    foldQuad(q, weightBox(u, v, i0, j0, e, p), p.cornerAverage, b.lo[k], b.hi[k], largest);
    const double slack = p.valueUlps * ulpF32(largest);
    b.lo[k] -= slack + p.valueError;
    b.hi[k] += slack + p.valueError;
  }
  b.exact = blend(q, u - i0, v - j0);
  return b;
}

std::optional<LinearVerdict> quickJudgeQuad(const glm::vec3& r, int size, bool seamless,
                                            TexelValue value, const glm::vec4& got,
                                            const Tiers<LinearPrecision>& tiers) {
  const std::optional<LinearBoxes> b = quickAcceptLinear(r, size, seamless, value, tiers);
  if (!b) return std::nullopt;
  return verdictFrom(b->exact, b->lo[0], b->hi[0], b->lo[1], b->hi[1], got);
}

std::optional<LinearBoxes> innerQuadBoxes(const glm::vec3& r, int size,
                                          const Tiers<LinearPrecision>& tiers) {
  const std::optional<OnFace> at = onClearFace(r, size, tiers);
  if (!at) return std::nullopt;
  const auto [f, u, v, i0, j0] = *at;
  if (!innerQuad(size, i0, j0)) return std::nullopt;
  // On an inner quad of texel ids, blend() is (f, i0 + alpha, j0 + beta, 1), each sum rounded
  // once (lerp: a + (b - a) t), so every box acceptLinear would build is computed here as it
  // computes it.
  const double largest = std::max({double(int(f)), double(i0 + 1), double(j0 + 1), 1.0});
  LinearBoxes b;
  b.exact = glm::dvec4(double(int(f)), i0 + (u - i0), j0 + (v - j0), 1.0);
  for (int k = 0; k < 2; ++k) {
    const LinearPrecision& p = k == 0 ? tiers.strict : tiers.spec;
    const double e = p.coordError * size;
    if (!withinQuad(u, v, e, i0, j0)) return std::nullopt;
    const double a0 = std::clamp(u - e - i0, 0.0, 1.0), a1 = std::clamp(u + e - i0, 0.0, 1.0);
    const double b0 = std::clamp(v - e - j0, 0.0, 1.0), b1 = std::clamp(v + e - j0, 0.0, 1.0);
    const double slack = p.valueUlps * ulpF32(largest);
    b.lo[k] = glm::dvec4(b.exact.x, i0 + std::max(0.0, a0 - p.weightError),
                         j0 + std::max(0.0, b0 - p.weightError), 1.0) -
              slack - p.valueError;
    b.hi[k] = glm::dvec4(b.exact.x, i0 + std::min(1.0, a1 + p.weightError),
                         j0 + std::min(1.0, b1 + p.weightError), 1.0) +
              slack + p.valueError;
  }
  return b;
}

std::optional<LinearVerdict> quickJudgeLinear(const glm::vec3& r, int size, const glm::vec4& got,
                                              const Tiers<LinearPrecision>& tiers) {
  const std::optional<LinearBoxes> b = innerQuadBoxes(r, size, tiers);
  if (!b) return std::nullopt;
  return verdictFrom(b->exact, b->lo[0], b->hi[0], b->lo[1], b->hi[1], got);
}

}  // namespace envmap
