#include "mip_judge.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "envmap/linear.hpp"
#include "probe_judges.hpp"

namespace envmap {
namespace {

// A blend of two levels' texel ids may be off by the blend's own arithmetic: 2^-12 of a texel
// plus 2^-20 of the face (16 ULPs of the largest id, for faces up to 2^16).
double blendSlack(int size) {
  return 0x1p-12 + 0x1p-20 * size;
}

// The face whose derivatives pick the level: the readback's, where the direction may select
// it, else the reference face.
Face levelFace(const glm::vec4& got, const LookupAcceptance& spec) {
  if (isWholeNumber(got.x) && got.x >= 0.0f && got.x < float(kFaceCount) &&
      spec.faces.has(Face(got.x)))
    return Face(int(got.x));
  return spec.reference.face;
}

const TexelRange* rangeOn(const LookupAcceptance& a, Face f) {
  for (int k = 0; k < a.rangeCount; ++k)
    if (a.ranges[k].face == f) return &a.ranges[k];
  return nullptr;
}

// One tier's look at a readback: whether its level coordinate and its texel (or blend) are
// allowed, and by how far they miss.
struct TierCheck {
  bool levelOk = false, texelOk = false;
  double levelOff = 0.0;  // levels outside the allowed level coordinates
  double texelOff = 0.0;  // texels (of the finer level) outside the allowed blend
  bool faceOk = true;     // the blend's face is one the direction may select
};

// Whether level coordinate d is one the acceptance allows (LINEAR: any d' in the window;
// NEAREST: a whole level of the level set), and how many levels outside it is.
void checkLevel(float d, const MipAcceptance& acc, const MipSampler& s, TierCheck& c) {
  const double lo = s.linear ? acc.dLo : acc.levelLo, hi = s.linear ? acc.dHi : acc.levelHi;
  c.levelOk = std::isfinite(d) && d >= lo && d <= hi && (s.linear || isWholeNumber(d));
  c.levelOff = std::isfinite(d) ? std::max({0.0, lo - d, d - hi}) : INFINITY;
}

// A level coordinate outside the window, named: the base level where lambda selects a smaller
// one (no mipmapping), one level where LINEAR between levels blends two, or another level.
Failure levelFailure(float d, const MipAcceptance& spec, const MipSampler& s) {
  const double lo = s.linear ? spec.dLo : spec.levelLo;
  if (isWholeNumber(d) && int(d) == s.base && lo > s.base) return Failure::BaseLevelOnly;
  return isWholeNumber(d) && s.linear ? Failure::Unblended : Failure::WrongLevel;
}

bool onChain(float d, const MipSampler& s) {
  return std::isfinite(d) && d >= float(s.base) && d <= float(s.top);
}

// singleTexelOk: for one level's texel, whether the tier's set holds it (the caller's, from
// the lookup oracle's verdict at that level).
TierCheck check(const glm::vec3& dir, const glm::vec4& got, const MipAcceptance& acc,
                const MipSampler& s, const LookupPrecision& lp, bool singleTexelOk) {
  TierCheck c;
  const float d = got.w;
  checkLevel(d, acc, s, c);
  if (!onChain(d, s)) return c;
  if (isWholeNumber(d)) {  // one level's texel
    c.texelOk = singleTexelOk;
    return c;
  }
  // Two levels blended by delta = d - d_hi: each channel between the blends of the two levels'
  // allowed texel ranges, the face one the direction may select on both.
  const int hiLevel = int(std::floor(d)), loLevel = hiLevel + 1;
  const double delta = double(d) - hiLevel;
  const LookupAcceptance a = acceptLookup(dir, s.levelSize(hiLevel), lp);
  const LookupAcceptance b = acceptLookup(dir, s.levelSize(loLevel), lp);
  const TexelRange* ra = isWholeNumber(got.x) && got.x >= 0.0f && got.x < float(kFaceCount)
                             ? rangeOn(a, Face(int(got.x)))
                             : nullptr;
  const TexelRange* rb = ra ? rangeOn(b, ra->face) : nullptr;
  if (!ra || !rb) {
    c.faceOk = false;
    c.texelOff = INFINITY;
    return c;
  }
  const double slack = blendSlack(s.levelSize(hiLevel));
  auto off = [&](double v, int a0, int a1, int b0, int b1) {
    const double vlo = (1.0 - delta) * a0 + delta * b0 - slack;
    const double vhi = (1.0 - delta) * a1 + delta * b1 + slack;
    return std::isfinite(v) ? std::max({0.0, vlo - v, v - vhi}) : INFINITY;
  };
  c.texelOff = std::max(off(got.y, ra->i0, ra->i1, rb->i0, rb->i1),
                        off(got.z, ra->j0, ra->j1, rb->j0, rb->j1));
  c.texelOk = c.texelOff == 0.0;
  return c;
}

// The level coordinates the sample may use. texture()'s implicit derivatives: one lambda per
// quad is allowed (Vulkan "Derivative Operations" let a quad share its derivatives, and the LOD
// follows them), so the union of the four pixels' acceptances, each on its own face; the quad's
// other pixels are P0 + a dx + b dy, exact (mip_cases.cpp), with this one's (a, b) in the w's.
MipAcceptance acceptFor(const ProbeSetup& setup, const glm::vec4* in, Face face,
                        const MipSampler& s, const LodPrecision& p) {
  const LodQuery q = lodQuery(setup, in);
  MipAcceptance a = acceptMip(q, face, s, p);
  if (!implicitDerivatives(setup.kind, setup.method) || !a.defined) return a;
  const glm::vec3 p0 = q.dir - in[1].w * q.dPdx - in[2].w * q.dPdy;
  for (int k = 0; k < 4; ++k) {
    LodQuery other = q;
    other.dir = p0 + float(k & 1) * q.dPdx + float(k >> 1) * q.dPdy;
    if (other.dir == q.dir || !isDefinedDirection(other.dir)) continue;
    const MipAcceptance b = acceptMip(other, selectFace(other.dir), s, p);
    if (b.defined) widen(a, b);
  }
  return a;
}

// The level coordinate's bound units: <= 1 inside the spec window, past 1 by how far outside.
double levelUnits(float d, const MipAcceptance& spec, const MipSampler& s, double off) {
  if (!std::isfinite(d)) return INFINITY;
  // How far from the exact d' the sampler went, over the room the spec window leaves on that
  // side: LINEAR to d itself; NEAREST to the d' that round to level d (L - 1/2 .. L + 1/2, open
  // below at the first level and above at the last).
  double from = d, to = d;
  if (!s.linear) {
    from = d <= s.base ? -INFINITY : d - 0.5;
    to = d >= s.top ? INFINITY : d + 0.5;
  }
  const double x = spec.exactD;
  const double gap = x < from ? from - x : x > to ? x - to : 0.0;
  if (gap == 0.0) return 0.0;
  const double room = x < from ? spec.dHi - x : x - spec.dLo;
  const bool inside = off == 0.0;  // the window check's own answer
  const double units = room > 0.0 ? gap / room : INFINITY;
  return inside ? std::min(units, 1.0) : std::max(units, 1.0 + off);
}

// Whether level coordinate d is the exact one: NEAREST's level, or LINEAR's d' in float.
bool exactLevel(float d, const MipAcceptance& strict, const MipSampler& s) {
  return s.linear ? double(d) == double(float(strict.exactD))
                  : isWholeNumber(d) && int(d) == strict.exactLevel;
}

std::string levels(const MipAcceptance& a, bool linear) {
  if (!a.defined) return "undefined";
  return linear ? fmt::format("d' {:.6g} .. {:.6g}", a.dLo, a.dHi)
                : fmt::format("level {} .. {}", a.levelLo, a.levelHi);
}

// LINEAR within a level: every conformant bilinear blend of level d's texel ids (acceptLinear
// at that level's size), or, between two levels, both levels' boxes blended by delta: the same
// coordinate in both, up to each box's own precision. One box per tier.
struct FilteredBox {
  bool defined = false;
  glm::dvec3 lo{0.0}, hi{0.0}, exact{0.0};
  bool contains(const glm::vec4& g) const {
    return defined && g.x >= lo.x && g.x <= hi.x && g.y >= lo.y && g.y <= hi.y && g.z >= lo.z &&
           g.z <= hi.z;
  }
};
struct FilteredBoxes {
  FilteredBox strict, spec;
};

// The level coordinate a bilinear readback names: its alpha, the four taps' level blended by
// weights that sum to 1 only up to the filter's arithmetic, so within 16 ULPs of a whole level
// (LinearPrecision's spec tier: 16 ULPs of the largest value blended) it is that level. A real
// delta that small moves the blend by less than blendSlack.
float filteredLevel(float a) {
  const float k = std::round(a);
  return std::fabs(a - k) <= 16.0 * ulpF32(std::max(1.0f, k)) ? k : a;
}

// The boxes of one level of the texel-id cube: from its one quad where the footprint lies in
// one (linear.hpp's quick boxes, in closed form on an inner quad; the same as acceptLinear's
// there), else acceptLinear's.
FilteredBoxes levelBoxes(const glm::vec3& dir, int size, bool seamless,
                         const Tiers<LinearPrecision>& tiers) {
  std::optional<LinearBoxes> q = innerQuadBoxes(dir, size, tiers);
  if (!q) q = quickAcceptLinear(dir, size, seamless, texelIdValue, tiers);
  if (q) {
    const glm::dvec3 e(q->exact);
    return {{true, glm::dvec3(q->lo[0]), glm::dvec3(q->hi[0]), e},
            {true, glm::dvec3(q->lo[1]), glm::dvec3(q->hi[1]), e}};
  }
  const LinearAcceptance a = acceptLinear(dir, size, seamless, texelIdValue, tiers.strict);
  const LinearAcceptance b = acceptLinear(dir, size, seamless, texelIdValue, tiers.spec);
  return {{a.defined, glm::dvec3(a.lo), glm::dvec3(a.hi), glm::dvec3(a.exact)},
          {b.defined, glm::dvec3(b.lo), glm::dvec3(b.hi), glm::dvec3(b.exact)}};
}

FilteredBoxes filteredBoxes(const glm::vec3& dir, float d, const MipSampler& s, bool seamless,
                            const Tiers<LinearPrecision>& tiers) {
  const int hiLevel = int(std::floor(d));
  const double delta = double(d) - hiLevel;
  FilteredBoxes b = levelBoxes(dir, s.levelSize(hiLevel), seamless, tiers);
  if (delta == 0.0) return b;
  const FilteredBoxes c = levelBoxes(dir, s.levelSize(hiLevel + 1), seamless, tiers);
  const double slack = blendSlack(s.levelSize(hiLevel));
  for (auto [x, y] : {std::pair{&b.strict, &c.strict}, std::pair{&b.spec, &c.spec}}) {
    x->defined = x->defined && y->defined;
    x->lo = (1.0 - delta) * x->lo + delta * y->lo - slack;
    x->hi = (1.0 - delta) * x->hi + delta * y->hi + slack;
    x->exact = (1.0 - delta) * x->exact + delta * y->exact;
  }
  return b;
}

// A bilinear (or trilinear) readback: its level coordinate as for NEAREST within a level, its
// channels in the box; failures named as the linear probe names them (unfiltered, seams off).
SampleVerdict judgeMipFiltered(const ProbeSetup& setup, const MipWindows& w, const glm::vec4* out,
                               const JudgeOptions& opt) {
  const auto& [q, s, spec, strict] = w;
  const glm::vec4& got = out[0];
  const float d = filteredLevel(got.w);
  TierCheck p, t;
  checkLevel(d, spec, s, p);
  checkLevel(d, strict, s, t);
  FilteredBoxes boxes;
  if (onChain(d, s)) boxes = filteredBoxes(q.dir, d, s, setup.seamless, opt.linear);
  const FilteredBox &bp = boxes.spec, &bt = boxes.strict;
  const bool inP = bp.contains(got), inT = bt.contains(got);
  const glm::dvec3 g(got);
  const bool exact = exactLevel(d, strict, s) && bt.defined && got.x == float(bt.exact.x) &&
                     got.y == float(bt.exact.y) && got.z == float(bt.exact.z);
  SampleVerdict v{classify(exact, t.levelOk && inT, p.levelOk && inP), 0.0, 0.0};
  // The channels' bound units: each one's distance from the exact blend over the spec box's
  // room on that side, as the linear judge counts them.
  double texelUnits = bp.defined ? 0.0 : INFINITY;
  for (int k = 0; k < 3 && bp.defined; ++k) {
    const double e = bt.exact[k], room = g[k] > e ? bp.hi[k] - e : e - bp.lo[k];
    const double off = std::fabs(g[k] - e);
    texelUnits = std::max(texelUnits, off == 0.0 ? 0.0 : room > 0.0 ? off / room : INFINITY);
  }
  if (!std::isfinite(g.x + g.y + g.z)) texelUnits = INFINITY;
  v.boundUnits = std::max(levelUnits(d, spec, s, p.levelOff), texelUnits);
  v.texels = bt.defined ? std::max(std::fabs(g.y - bt.exact.y), std::fabs(g.z - bt.exact.z)) : 0.0;
  if (v.verdict != Verdict::Fail) return v;
  if (!std::isfinite(g.x + g.y + g.z) || !std::isfinite(d)) {
    v.failure = Failure::NanInf;
  } else if (!p.levelOk) {
    v.failure = levelFailure(d, spec, s);
    v.measure = p.levelOff;
  } else if (isWholeNumber(d) && decodeMipTexel(got, s.size)) {
    v.failure = Failure::Unfiltered;  // one texel's id where LINEAR blends four
    v.measure = v.texels;
  } else if (setup.seamless && filteredBoxes(q.dir, d, s, false, opt.linear).spec.contains(got)) {
    v.failure = Failure::SeamsOff;
    v.measure = v.boundUnits;
  } else {
    v.failure = Failure::BeyondBound;
    v.measure = v.boundUnits;
  }
  if (!std::isfinite(v.measure)) v.measure = 0.0;
  return v;
}

}  // namespace

bool isWholeNumber(float v) {
  return std::isfinite(v) && v == std::floor(v);
}

std::optional<MipWindows> windowsOn(const ProbeSetup& setup, const glm::vec4* in,
                                    const JudgeOptions& opt) {
  MipWindows w{lodQuery(setup, in), mipSampler(setup), {}, {}};
  if (!isDefinedDirection(w.q.dir)) return std::nullopt;
  const Face face = selectFace(w.q.dir);
  w.spec = acceptFor(setup, in, face, w.s, opt.lod.spec);
  if (!w.spec.defined) return std::nullopt;
  w.strict = acceptFor(setup, in, face, w.s, opt.lod.strict);
  return w;
}

MipSampler mipSampler(const ProbeSetup& setup) {
  const MipChain& m = setup.mip;
  return {setup.faceSize, m.base, m.top(), m.minLod, m.maxLod, m.linear, m.bias};
}

LodQuery lodQuery(const ProbeSetup& setup, const glm::vec4* in) {
  LodQuery q;
  q.dir = xyz(in[0]);
  q.explicitLod = setup.method == Method::Lod;
  q.lod = in[0].w;
  q.bias = setup.method == Method::Bias ? in[0].w : 0.0f;
  q.dPdx = xyz(in[1]);
  q.dPdy = xyz(in[2]);
  return q;
}

SampleVerdict judgeMipOn(const ProbeSetup& setup, const MipWindows& w, const glm::vec4* out,
                         const JudgeOptions& opt) {
  return judgeMipFiltered(setup, w, out, opt);
}

SampleVerdict judgeMip(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                       const JudgeOptions& opt) {
  if (setup.method == Method::QueryLod) return judgeQueryLod(setup, in, out, opt);
  if (setup.mip.bilinear) {
    const std::optional<MipWindows> w = windowsOn(setup, in, opt);
    return w ? judgeMipFiltered(setup, *w, out, opt) : SampleVerdict{Verdict::Undefined, 0.0, 0.0};
  }
  const LodQuery q = lodQuery(setup, in);
  const MipSampler s = mipSampler(setup);
  const glm::vec4& got = out[0];
  if (!isDefinedDirection(q.dir)) return {Verdict::Undefined, 0.0, 0.0};
  const Face face = levelFace(got, acceptLookup(q.dir, s.size, opt.lookup.spec));
  const MipAcceptance spec = acceptFor(setup, in, face, s, opt.lod.spec);
  const MipAcceptance strict = acceptFor(setup, in, face, s, opt.lod.strict);
  if (!spec.defined) return {Verdict::Undefined, 0.0, 0.0};
  const float d = got.w;
  const bool single = isWholeNumber(d);
  const auto texel = single ? decodeMipTexel(got, s.size) : std::nullopt;
  // One level's texel: the lookup oracle's verdict at that level's size, and the texel judged
  // on the sets that verdict was decided on (the reference texel lies in both).
  LookupVerdict lv{Verdict::Exact, 0.0, 0.0};
  if (texel) lv = judgeLookup(q.dir, s.levelSize(texel->level), texel->texel, opt.lookup);
  auto inSet = [&](const LookupAcceptance& set) {
    return texel && (lv.verdict == Verdict::Exact || set.contains(texel->texel));
  };
  const TierCheck p = check(q.dir, got, spec, s, opt.lookup.spec, inSet(lv.answer.spec));
  const TierCheck t = check(q.dir, got, strict, s, opt.lookup.strict, inSet(lv.answer.strict));
  const bool exact = exactLevel(d, strict, s) && texel && lv.verdict == Verdict::Exact;
  SampleVerdict v{classify(exact, t.levelOk && t.texelOk, p.levelOk && p.texelOk), 0.0, 0.0};
  // Bound units: the level coordinate's, and the texel's (the lookup's, or the blend's miss).
  const double texelUnits = texel ? lv.boundUnits : p.texelOk ? 0.0 : 1.0 + p.texelOff;
  v.boundUnits = std::max(levelUnits(d, spec, s, p.levelOff), texelUnits);
  v.texels = texel && lv.verdict != Verdict::Exact ? lv.texelDistance : 0.0;
  v.alternative = single && !exact;  // another level or texel; a blend is no discrete choice
  if (v.verdict != Verdict::Fail) return v;
  if (!std::isfinite(got.x) || !std::isfinite(got.y) || !std::isfinite(got.z) ||
      !std::isfinite(d)) {
    v.failure = Failure::NanInf;
  } else if (!p.levelOk) {
    v.failure = levelFailure(d, spec, s);
    v.measure = p.levelOff;
  } else if (single && !texel) {
    v.failure = Failure::NotATexel;
  } else if (!p.faceOk) {
    // A blend on a face the direction cannot select (or of two faces' ids): degrees to the
    // centre of the face it names, 180 where it names none.
    v.failure = Failure::WrongFace;
    v.measure = isWholeNumber(got.x) && got.x >= 0.0f && got.x < float(kFaceCount)
                    ? degreesBetween(glm::dvec3(q.dir), directionOnFace(Face(int(got.x)), 0.0, 0.0))
                    : 180.0;
  } else if (texel && !std::isfinite(lv.texelDistance)) {
    v.failure = Failure::WrongFace;
    v.measure = degreesBetween(glm::dvec3(q.dir),
                               texelCentreDirection(texel->texel, s.levelSize(texel->level)));
  } else {
    v.failure = Failure::WrongTexel;
    v.measure = texel ? lv.texelDistance : p.texelOff;
  }
  if (!std::isfinite(v.measure)) v.measure = 0.0;
  return v;
}

std::optional<SampleVerdict> quickMip(const ProbeSetup& setup, const glm::vec4* in,
                                      const glm::vec4* out, const JudgeOptions& opt) {
  // textureQueryLod's two numbers, and bilinear levels: the full verdict.
  if (setup.method == Method::QueryLod || setup.mip.bilinear) return std::nullopt;
  const glm::vec3 dir = xyz(in[0]);
  const glm::vec4& got = out[0];
  if (!isDefinedDirection(dir)) return SampleVerdict{Verdict::Undefined, 0.0, 0.0};
  const Face face = selectFace(dir);
  if (got.x != float(int(face))) return std::nullopt;
  const MipSampler s = mipSampler(setup);
  const MipAcceptance strict = acceptFor(setup, in, face, s, opt.lod.strict);
  const float d = got.w;
  if (!strict.defined || !std::isfinite(d)) return std::nullopt;
  auto inWindow = [&](const MipAcceptance& a) {
    return s.linear ? d >= a.dLo && d <= a.dHi
                    : d >= a.levelLo && d <= a.levelHi && isWholeNumber(d);
  };
  // Past the strict window, a blend of two levels inside the spec's is a quality warning (one
  // level there is another level: the full verdict lists it).
  const bool inStrict = inWindow(strict);
  std::optional<MipAcceptance> spec;
  if (!inStrict) {
    if (!s.linear || isWholeNumber(d)) return std::nullopt;
    spec = acceptFor(setup, in, face, s, opt.lod.spec);
    if (!inWindow(*spec)) return std::nullopt;
  }
  const double delta = double(d) - std::floor(double(d));
  const int hiLevel = int(std::floor(d)), loLevel = delta > 0.0 ? hiLevel + 1 : hiLevel;
  if (loLevel > s.top) return std::nullopt;
  // The reference texels of both levels, blended by delta (one level: delta 0). The coarser
  // level's NEAREST index is the finer one's halved: floor(u / 2) = floor(floor(u) / 2), and
  // the clamps to [0, n - 1] and [0, n / 2 - 1] agree.
  const Texel a = nearestTexel(dir, s.levelSize(hiLevel));
  const Texel b{a.face, loLevel > hiLevel ? a.i >> 1 : a.i, loLevel > hiLevel ? a.j >> 1 : a.j};
  const double slack = delta > 0.0 ? blendSlack(s.levelSize(hiLevel)) : 0.0;
  if (!(std::fabs(got.y - ((1.0 - delta) * a.i + delta * b.i)) <= slack) ||
      !(std::fabs(got.z - ((1.0 - delta) * a.j + delta * b.j)) <= slack))
    return std::nullopt;
  const bool exact = delta == 0.0 && exactLevel(d, strict, s);
  if (exact) return SampleVerdict{Verdict::Exact, 0.0, 0.0};
  if (delta == 0.0) return std::nullopt;  // another level: the full verdict lists it
  if (!spec) spec = acceptFor(setup, in, face, s, opt.lod.spec);
  return SampleVerdict{inStrict ? Verdict::Allowed : Verdict::QualityWarning,
                       levelUnits(d, *spec, s, 0.0), 0.0};
}

std::string describeMip(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                        const JudgeOptions& opt) {
  const LodQuery q = lodQuery(setup, in);
  const MipSampler s = mipSampler(setup);
  const glm::vec4& got = out[0];
  const LookupAcceptance top = acceptLookup(q.dir, s.size, opt.lookup.spec);
  const Face face = levelFace(got, top);
  const MipAcceptance strict = acceptFor(setup, in, face, s, opt.lod.strict);
  const MipAcceptance spec = acceptFor(setup, in, face, s, opt.lod.spec);
  std::string by = q.explicitLod ? fmt::format("lod {}", q.lod)
                                 : fmt::format("dPdx ({}, {}, {}) dPdy ({}, {}, {})", q.dPdx.x,
                                               q.dPdx.y, q.dPdx.z, q.dPdy.x, q.dPdy.y, q.dPdy.z);
  if (q.bias != 0.0f || s.bias != 0.0) by += fmt::format(" bias {} + sampler {}", q.bias, s.bias);
  if (setup.method == Method::QueryLod)
    return fmt::format(
        "query-lod {} levels {}..{} of {}x{} dir=({}, {}, {}) {} got=(x {}, y {}) exact=(x "
        "{:.6g}, y {:.6g}) strict=[{}, lambda' {:.6g} .. {:.6g}] spec=[{}, lambda' {:.6g} .. "
        "{:.6g}]",
        s.linear ? "nearest-mipmap-linear" : "nearest-mipmap-nearest", s.base, s.top, s.size,
        s.size, q.dir.x, q.dir.y, q.dir.z, by, got.x, got.y,
        s.linear ? strict.exactD - s.base : double(strict.exactLevel - s.base), strict.exactLambda,
        levels(strict, s.linear), strict.lambdaLo, strict.lambdaHi, levels(spec, s.linear),
        spec.lambdaLo, spec.lambdaHi);
  std::string ref;
  if (strict.defined) {
    const int level = s.linear ? int(std::floor(strict.exactD)) : strict.exactLevel;
    const Texel t = nearestTexel(q.dir, s.levelSize(level));
    ref = fmt::format(" exact d'={:.6g}, level {} texel {}(i {}, j {})", strict.exactD, level,
                      faceName(t.face), t.i, t.j);
  }
  std::string boxes;
  if (setup.mip.bilinear && onChain(filteredLevel(got.w), s)) {
    const FilteredBoxes both =
        filteredBoxes(q.dir, filteredLevel(got.w), s, setup.seamless, opt.linear);
    auto box = [&](const FilteredBox& b) {
      return b.defined ? fmt::format("({:.7g}, {:.7g}, {:.7g}) .. ({:.7g}, {:.7g}, {:.7g})", b.lo.x,
                                     b.lo.y, b.lo.z, b.hi.x, b.hi.y, b.hi.z)
                       : std::string("undefined");
    };
    boxes =
        fmt::format(" {} blend at d: strict {} spec {}",
                    setup.seamless ? "seamless" : "non-seamless", box(both.strict), box(both.spec));
  }
  const char* filters[2][2] = {{"nearest-mipmap-nearest", "nearest-mipmap-linear"},
                               {"linear-mipmap-nearest", "linear-mipmap-linear"}};
  return fmt::format(
      "mip {} levels {}..{} of {}x{} {} dir=({}, {}, {}) {} on {} got=(face {}, i {}, j {}, d "
      "{}){} "
      "strict=[{}] spec=[{}]{}",
      filters[setup.mip.bilinear][s.linear], s.base, s.top, s.size, s.size,
      methodName(setup.method), q.dir.x, q.dir.y, q.dir.z, by, faceName(face), got.x, got.y, got.z,
      got.w, ref, levels(strict, s.linear), levels(spec, s.linear), boxes);
}

double viewerMip(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                 const JudgeOptions&) {
  const glm::vec3 dir = xyz(in[0]);
  if (!isDefinedDirection(dir) || setup.method == Method::QueryLod || setup.mip.bilinear)
    return NAN;                              // no one texel
  if (!isWholeNumber(out[0].w)) return NAN;  // a blend of two levels: no one texel to score
  const auto t = decodeMipTexel(out[0], setup.faceSize);
  if (!t) return 180.0;
  return degreesBetween(glm::dvec3(dir),
                        texelCentreDirection(t->texel, std::max(1, setup.faceSize >> t->level)));
}

}  // namespace envmap
