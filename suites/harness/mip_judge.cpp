#include "mip_judge.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "probe_judges.hpp"

namespace envmap {
namespace {

bool whole(float v) {
  return std::isfinite(v) && v == std::floor(v);
}

// A blend of two levels' texel ids may be off by the blend's own arithmetic: 2^-12 of a texel
// plus 2^-20 of the face (16 ULPs of the largest id, for faces up to 2^16).
double blendSlack(int size) {
  return 0x1p-12 + 0x1p-20 * size;
}

// The face whose derivatives pick the level: the readback's, where the direction may select
// it, else the reference face.
Face levelFace(const glm::vec3& dir, const glm::vec4& got, const LookupAcceptance& spec) {
  if (whole(got.x) && got.x >= 0.0f && got.x < float(kFaceCount) && spec.faces.has(Face(got.x)))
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

TierCheck check(const glm::vec3& dir, const glm::vec4& got, const MipAcceptance& acc,
                const MipSampler& s, const LookupPrecision& lp) {
  TierCheck c;
  const float d = got.w;
  const double lo = s.linear ? acc.dLo : acc.levelLo, hi = s.linear ? acc.dHi : acc.levelHi;
  c.levelOk = std::isfinite(d) && d >= lo && d <= hi && (s.linear || whole(d));
  c.levelOff = std::isfinite(d) ? std::max({0.0, lo - d, d - hi}) : INFINITY;
  if (!std::isfinite(d) || d < float(s.base) || d > float(s.top)) return c;
  if (whole(d)) {  // one level's texel
    const auto t = decodeMipTexel(got, s.size);
    c.texelOk = t && acceptLookup(dir, s.levelSize(t->level), lp).contains(t->texel);
    return c;
  }
  // Two levels blended by delta = d - d_hi: each channel between the blends of the two levels'
  // allowed texel ranges, the face one the direction may select on both.
  const int hiLevel = int(std::floor(d)), loLevel = hiLevel + 1;
  const double delta = double(d) - hiLevel;
  const LookupAcceptance a = acceptLookup(dir, s.levelSize(hiLevel), lp);
  const LookupAcceptance b = acceptLookup(dir, s.levelSize(loLevel), lp);
  const TexelRange* ra = whole(got.x) && got.x >= 0.0f && got.x < float(kFaceCount)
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
    if (!b.defined) continue;
    a.dLo = std::min(a.dLo, b.dLo), a.dHi = std::max(a.dHi, b.dHi);
    a.levelLo = std::min(a.levelLo, b.levelLo), a.levelHi = std::max(a.levelHi, b.levelHi);
    a.lambdaLo = std::min(a.lambdaLo, b.lambdaLo), a.lambdaHi = std::max(a.lambdaHi, b.lambdaHi);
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
                  : whole(d) && int(d) == strict.exactLevel;
}

std::string levels(const MipAcceptance& a, bool linear) {
  if (!a.defined) return "undefined";
  return linear ? fmt::format("d' {:.6g} .. {:.6g}", a.dLo, a.dHi)
                : fmt::format("level {} .. {}", a.levelLo, a.levelHi);
}

// How far v is from the exact value over the room the window [lo, hi] leaves on that side: <= 1
// inside, past 1 by how far outside (off).
double windowUnits(double v, double exact, double lo, double hi, double off) {
  if (!std::isfinite(v)) return INFINITY;
  if (v == exact) return 0.0;
  const double room = v > exact ? hi - exact : exact - lo;
  const double units = room > 0.0 ? std::fabs(v - exact) / room : INFINITY;
  return off == 0.0 ? std::min(units, 1.0) : std::max(units, 1.0 + off);
}

// textureQueryLod's (x, y): x the level accessed relative to the base (lod.hpp's "query"), y
// lambda' relative to the base, each in its tier's window.
struct QueryCheck {
  double xOff = 0.0, yOff = 0.0;
  bool ok() const { return xOff == 0.0 && yOff == 0.0; }
};
QueryCheck checkQuery(const glm::vec4& got, const MipAcceptance& a, const MipSampler& s) {
  auto off = [](double v, double lo, double hi) {
    return std::isfinite(v) ? std::max({0.0, lo - v, v - hi}) : INFINITY;
  };
  QueryCheck c;
  const double x = double(got.x) + s.base;
  c.xOff = s.linear ? off(x, a.dLo, a.dHi) : off(x, a.levelLo, a.levelHi);
  if (!s.linear && c.xOff == 0.0 && !whole(got.x)) c.xOff = std::fabs(x - std::round(x));
  c.yOff = off(got.y, a.lambdaLo, a.lambdaHi);
  return c;
}

SampleVerdict judgeQueryLod(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                            const JudgeOptions& opt) {
  const LodQuery q = lodQuery(setup, in);
  const MipSampler s = mipSampler(setup);
  const glm::vec4& got = out[0];
  if (!isDefinedDirection(q.dir)) return {Verdict::Undefined, 0.0, 0.0};
  const Face face = selectFace(q.dir);
  const MipAcceptance spec = acceptFor(setup, in, face, s, opt.lod.spec);
  const MipAcceptance strict = acceptFor(setup, in, face, s, opt.lod.strict);
  if (!spec.defined) return {Verdict::Undefined, 0.0, 0.0};
  const QueryCheck p = checkQuery(got, spec, s), t = checkQuery(got, strict, s);
  const double exactX =
      s.linear ? double(float(strict.exactD - s.base)) : double(strict.exactLevel - s.base);
  const bool exact = double(got.x) == exactX && double(got.y) == double(float(strict.exactLambda));
  SampleVerdict v{classify(exact, t.ok(), p.ok()), 0.0, 0.0};
  // x's units: LINEAR as a level coordinate's; NEAREST 0 at the exact level, 1 at another
  // allowed one, past 1 by the levels outside.
  const double xUnits =
      s.linear       ? windowUnits(got.x, exactX, spec.dLo - s.base, spec.dHi - s.base, p.xOff)
      : p.xOff > 0.0 ? 1.0 + p.xOff
                     : double(got.x != exactX);
  v.boundUnits = std::max(
      xUnits, windowUnits(got.y, strict.exactLambda, spec.lambdaLo, spec.lambdaHi, p.yOff));
  if (v.verdict != Verdict::Fail) return v;
  if (!std::isfinite(got.x) || !std::isfinite(got.y)) {
    v.failure = Failure::NanInf;
  } else if (p.xOff > 0.0) {
    v.failure = Failure::WrongLevel;
    v.measure = p.xOff;
  } else {
    v.failure = Failure::WrongLod;
    v.measure = p.yOff;
  }
  return v;
}

}  // namespace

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

SampleVerdict judgeMip(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                       const JudgeOptions& opt) {
  if (setup.method == Method::QueryLod) return judgeQueryLod(setup, in, out, opt);
  const LodQuery q = lodQuery(setup, in);
  const MipSampler s = mipSampler(setup);
  const glm::vec4& got = out[0];
  if (!isDefinedDirection(q.dir)) return {Verdict::Undefined, 0.0, 0.0};
  const Face face = levelFace(q.dir, got, acceptLookup(q.dir, s.size, opt.lookup.spec));
  const MipAcceptance spec = acceptFor(setup, in, face, s, opt.lod.spec);
  const MipAcceptance strict = acceptFor(setup, in, face, s, opt.lod.strict);
  if (!spec.defined) return {Verdict::Undefined, 0.0, 0.0};
  const TierCheck p = check(q.dir, got, spec, s, opt.lookup.spec);
  const TierCheck t = check(q.dir, got, strict, s, opt.lookup.strict);
  const float d = got.w;
  const bool single = whole(d);
  const auto texel = single ? decodeMipTexel(got, s.size) : std::nullopt;
  // One level's texel: the lookup oracle's verdict at that level's size.
  LookupVerdict lv{Verdict::Exact, 0.0, 0.0};
  if (texel) lv = judgeLookup(q.dir, s.levelSize(texel->level), texel->texel, opt.lookup);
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
    const double lo = s.linear ? spec.dLo : spec.levelLo;
    v.measure = p.levelOff;
    v.failure = single && int(d) == s.base && lo > s.base ? Failure::BaseLevelOnly
                : single && s.linear                      ? Failure::Unblended
                                                          : Failure::WrongLevel;
  } else if (single && !texel) {
    v.failure = Failure::NotATexel;
  } else if (!p.faceOk) {
    // A blend on a face the direction cannot select (or of two faces' ids): degrees to the
    // centre of the face it names, 180 where it names none.
    v.failure = Failure::WrongFace;
    v.measure = whole(got.x) && got.x >= 0.0f && got.x < float(kFaceCount)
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
  if (setup.method == Method::QueryLod) return std::nullopt;  // two numbers: the full verdict
  const glm::vec3 dir = xyz(in[0]);
  const glm::vec4& got = out[0];
  if (!isDefinedDirection(dir)) return SampleVerdict{Verdict::Undefined, 0.0, 0.0};
  const Face face = selectFace(dir);
  if (got.x != float(int(face))) return std::nullopt;
  const MipSampler s = mipSampler(setup);
  const MipAcceptance strict = acceptFor(setup, in, face, s, opt.lod.strict);
  const float d = got.w;
  if (!strict.defined || !std::isfinite(d)) return std::nullopt;
  const double lo = s.linear ? strict.dLo : strict.levelLo;
  const double hi = s.linear ? strict.dHi : strict.levelHi;
  if (!(d >= lo && d <= hi) || (!s.linear && !whole(d))) return std::nullopt;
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
  const MipAcceptance spec = acceptFor(setup, in, face, s, opt.lod.spec);
  return SampleVerdict{Verdict::Allowed, levelUnits(d, spec, s, 0.0), 0.0};
}

std::string describeMip(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                        const JudgeOptions& opt) {
  const LodQuery q = lodQuery(setup, in);
  const MipSampler s = mipSampler(setup);
  const glm::vec4& got = out[0];
  const LookupAcceptance top = acceptLookup(q.dir, s.size, opt.lookup.spec);
  const Face face = levelFace(q.dir, got, top);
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
  return fmt::format(
      "mip {} levels {}..{} of {}x{} {} dir=({}, {}, {}) {} on {} got=(face {}, i {}, j {}, d "
      "{}){} "
      "strict=[{}] spec=[{}]",
      s.linear ? "nearest-mipmap-linear" : "nearest-mipmap-nearest", s.base, s.top, s.size, s.size,
      methodName(setup.method), q.dir.x, q.dir.y, q.dir.z, by, faceName(face), got.x, got.y, got.z,
      got.w, ref, levels(strict, s.linear), levels(spec, s.linear));
}

double viewerMip(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                 const JudgeOptions&) {
  const glm::vec3 dir = xyz(in[0]);
  if (!isDefinedDirection(dir) || setup.method == Method::QueryLod) return NAN;  // no texel
  if (!whole(out[0].w)) return NAN;  // a blend of two levels: no one texel to score
  const auto t = decodeMipTexel(out[0], setup.faceSize);
  if (!t) return 180.0;
  return degreesBetween(glm::dvec3(dir),
                        texelCentreDirection(t->texel, std::max(1, setup.faceSize >> t->level)));
}

}  // namespace envmap
