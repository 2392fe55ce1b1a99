// Each probe kind's judging: one row a kind (ProbeJudge), the functions it is made of, and the
// helpers they share with the case judging in judge.cpp.
#include "probe_judges.hpp"

#include "block_judge.hpp"
#include "compare_judge.hpp"
#include "gather_judge.hpp"
#include "map_judge.hpp"
#include "mip_judge.hpp"
#include "quick_blocks.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <glm/geometric.hpp>

namespace envmap {

// Severity for combining a sample's checks and ranking worst samples: an undefined part never
// hides a judged failure.
int rank(Verdict v) {
  static constexpr int kRank[kVerdictCount] = {0, 1, 3, 4, 2};  // exact allowed qw fail undefined
  return kRank[int(v)];
}

SampleVerdict worse(const SampleVerdict& a, const SampleVerdict& b) {
  const SampleVerdict& w = rank(a.verdict) >= rank(b.verdict) ? a : b;
  return {w.verdict,
          std::max(a.boundUnits, b.boundUnits),
          std::max(a.ulps, b.ulps),
          std::max(a.texels, b.texels),
          a.alternative || b.alternative,
          w.failure,
          w.measure};
}

std::string str(const glm::vec3& v) {
  return fmt::format("({}, {}, {})", v.x, v.y, v.z);
}

glm::vec3 xyz(const glm::vec4& v) {
  return {v.x, v.y, v.z};
}
// Whether the batch kernels and quick verdicts know the setup: not another parameterization's
// lookup, nor a cube in another texel format.
bool hasQuickPath(const ProbeSetup& setup) {
  // Arrays: judge.cpp, but the compare probes', which compare against the case's one layer.
  return !parameterizationOf(setup.method) && (setup.cubeLayers == 0 || compares(setup.kind)) &&
         (setup.format == TexelFormat::Rgba32f || isDepthFormat(setup.format)) &&
         faceWrap(setup) == Wrap::ClampToEdge;  // the quick verdicts clamp to the edge
}

namespace {

bool finite(const glm::vec4& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

bool refracts(ProbeKind k) {
  return k == ProbeKind::Refract || k == ProbeKind::EnvmapRefract;
}

SampleVerdict fromVector(const VectorVerdict& v, const glm::vec3& got) {
  SampleVerdict s{v.verdict, 0.0, v.nan ? INFINITY : v.normUlps, 0.0, v.otherBranch};
  for (int c = 0; c < 3; ++c) s.boundUnits = std::max(s.boundUnits, v.boundUnits[c]);
  if (v.verdict == Verdict::Undefined) s.boundUnits = s.ulps = 0.0;
  if (v.verdict == Verdict::Fail) {
    s.failure = !finite(glm::vec4(got, 0.0f)) ? Failure::NanInf
                : v.otherBranch               ? Failure::WrongTirSide
                                              : Failure::BeyondBound;
    if (s.failure == Failure::BeyondBound) s.measure = s.boundUnits;
  }
  return s;
}

SampleVerdict judgeTexel(ProbeKind kind, int size, const glm::vec3& dir, const glm::vec4& texel,
                         const JudgeOptions& opt) {
  if (!isDefinedDirection(dir)) return {Verdict::Undefined, 0.0, 0.0};
  const std::optional<Texel> t = decodeTexel(kind, texel, size);
  if (!t) {  // not a value the cube map holds
    SampleVerdict s{Verdict::Fail, INFINITY, 0.0};
    s.failure = Failure::NotATexel;
    return s;
  }
  const LookupVerdict v = judgeLookup(dir, size, *t, opt.lookup);
  const bool other = v.verdict != Verdict::Exact;  // exact: the reference texel itself
  SampleVerdict s{v.verdict, v.boundUnits, 0.0, other ? v.texelDistance : 0.0, other};
  if (v.verdict == Verdict::Fail) {  // on the spec tier's set the verdict was decided on
    const LookupAcceptance& spec = v.answer.spec;
    bool faceAllowed = false;
    for (int k = 0; k < spec.rangeCount; ++k) faceAllowed |= spec.ranges[k].face == t->face;
    if (faceAllowed && std::isfinite(v.texelDistance)) {
      s.failure = Failure::WrongTexel;
      s.measure = v.texelDistance;
    } else {
      s.failure = Failure::WrongFace;  // the returned texel's centre, as a direction
      s.measure = degreesBetween(glm::dvec3(dir), texelCentreDirection(*t, size));
    }
  }
  return s;
}

// An sRGB cube's texel ids as the filter sees them: each code decoded (GL 4.6 §8.24: "the
// conversion ... is performed prior to filtering"; Vulkan's "Texel Filtering" filters the
// converted texels), alpha linear.
glm::dvec4 srgbIdValue(const Texel& t, int) {
  return {srgbDecode(int(t.face)), srgbDecode(t.i), srgbDecode(t.j), 1.0};
}

}  // namespace

TexelValue cubeValues(const ProbeSetup& setup) {
  if (setup.kind == ProbeKind::LinearCorners) return cornerIdValue;
  if (isCompressedFormat(setup.format)) return blockValues(setup.format);
  return setup.format == TexelFormat::Srgb8A8 ? srgbIdValue : texelIdValue;
}

namespace {

SampleVerdict judgeFiltered(const ProbeSetup& setup, const glm::vec3& dir, const glm::vec4& got,
                            const JudgeOptions& opt) {
  // The quick verdicts give the full one's verdict, bound units and texel error, where they
  // apply (linear.hpp); else the full acceptance.
  const int size = cubeSize(setup.kind, setup.faceSize);
  const TexelValue value = cubeValues(setup);
  const Wrap wrap = faceWrap(setup);
  const bool quick = opt.quick && wrap == Wrap::ClampToEdge;
  std::optional<LinearVerdict> q;
  if (quick) q = quickJudgeQuad(dir, size, setup.seamless, value, got, opt.linear);
  if (quick && !q && setup.kind == ProbeKind::LinearCorners)  // across quads or faces
    q = quickJudgeUniform(dir, size, setup.seamless, value, got, opt.linear);
  const LinearVerdict v =
      q ? *q : judgeLinear(dir, size, setup.seamless, value, got, opt.linear, wrap);
  SampleVerdict s{v.verdict, v.boundUnits, 0.0, v.texelError};
  if (v.verdict == Verdict::Fail) {
    s.failure = finite(got) ? Failure::BeyondBound : Failure::NanInf;
    if (s.failure == Failure::BeyondBound) s.measure = v.boundUnits;
    // A wrap mode within the face (no seamless filtering) ignored: the edge texels clamped
    // (where both taps clamp to one texel too, which is no unfiltered lookup).
    if (s.failure == Failure::BeyondBound && wrap != Wrap::ClampToEdge &&
        judgeLinear(dir, size, false, value, got, opt.linear).verdict != Verdict::Fail)
      s.failure = Failure::WrapIgnored;
    // A texel id (or a compressed texel's value) where a blend was due: the filter did not run
    // (the corner cube's values are no texel ids).
    else if (s.failure == Failure::BeyondBound && setup.kind == ProbeKind::Linear &&
             (isCompressedFormat(setup.format) ? isBlockTexel(setup, got)
                                               : decodeTexel(setup.kind, got, size).has_value()))
      s.failure = Failure::Unfiltered, s.measure = v.texelError;
    // Seamless filtering due (GL 4.6 §8.13.1, Vulkan's "Cube Map Edge Handling"), but the value
    // is what filtering within the face alone allows.
    else if (s.failure == Failure::BeyondBound && setup.seamless &&
             judgeLinear(dir, size, false, value, got, opt.linear).verdict != Verdict::Fail)
      s.failure = Failure::SeamsOff;
    // A wrap mode on a seamless cube applied within the face, which the cube ignores.
    else if (s.failure == Failure::BeyondBound && setup.seamless &&
             setup.wrap != Wrap::ClampToEdge &&
             judgeLinear(dir, size, false, value, got, opt.linear, setup.wrap).verdict !=
                 Verdict::Fail)
      s.failure = Failure::WrapApplied;
  }
  return s;
}

std::string describeFiltered(const ProbeSetup& setup, const glm::vec3& dir, const glm::vec4& got,
                             const JudgeOptions& opt) {
  const int size = cubeSize(setup.kind, setup.faceSize);
  // Each channel named: texel ids (face, i, j), on the corner cube the signs of x, y, z, on a
  // compressed cube the decoded colour.
  const bool corners = setup.kind == ProbeKind::LinearCorners;
  const bool block = isCompressedFormat(setup.format);
  auto v4 = [corners, block](const glm::dvec4& v) {
    return corners ? fmt::format("(sx {:.7g}, sy {:.7g}, sz {:.7g}, w {:.7g})", v.x, v.y, v.z, v.w)
           : block ? fmt::format("(r {:.7g}, g {:.7g}, b {:.7g}, a {:.7g})", v.x, v.y, v.z, v.w)
                   : fmt::format("(face {:.7g}, i {:.7g}, j {:.7g}, w {:.7g})", v.x, v.y, v.z, v.w);
  };
  const Wrap wrap = faceWrap(setup);
  // The oracle's own answer: the sets a verdict on this lookup is decided on.
  const auto [s, p] = answerLinear(dir, size, setup.seamless, cubeValues(setup), opt.linear, wrap);
  return fmt::format("linear{}{}{} dir={} got={} exact={} strict=[{} .. {}] spec=[{} .. {}]",
                     setup.format == TexelFormat::Srgb8A8 ? " sRGB-decoded"
                     : block ? fmt::format(" {}-decoded", formatName(setup.format))
                             : "",
                     setup.seamless ? " seamless" : " non-seamless",
                     wrap == Wrap::ClampToEdge ? "" : fmt::format(" {}", wrapName(wrap)), str(dir),
                     v4(glm::dvec4(got)), v4(s.exact), v4(s.lo), v4(s.hi), v4(p.lo), v4(p.hi));
}

VectorVerdict judgeVector(ProbeKind kind, const glm::vec4* in, const glm::vec3& got,
                          const JudgeOptions& opt) {
  const glm::vec3 I = xyz(in[0]), N = xyz(in[1]);
  return refracts(kind) ? judgeRefract(I, N, in[0].w, got, opt.arithmetic, opt.quick)
                        : judgeReflect(I, N, got, opt.arithmetic, opt.quick);
}

std::string describeRange(const LookupAcceptance& a) {
  if (!a.defined) return "undefined";
  std::string out;
  for (int k = 0; k < a.rangeCount; ++k) {
    const TexelRange& r = a.ranges[k];
    out += fmt::format("{}{} i {}..{} j {}..{}", k ? " | " : "", faceName(r.face), r.i0, r.i1, r.j0,
                       r.j1);
  }
  return out;
}

std::string describeTexel(ProbeKind kind, int size, const glm::vec3& dir, const glm::vec4& texel,
                          const JudgeOptions& opt) {
  const std::optional<Texel> t = decodeTexel(kind, texel, size);
  const std::string got =
      t ? fmt::format("{}(i {}, j {})", faceName(t->face), t->i, t->j)
        : fmt::format("no texel: raw({}, {}, {}, {})", texel.x, texel.y, texel.z, texel.w);
  // The oracle's own answer: the sets a verdict on this lookup is decided on.
  const LookupAnswer a = answerLookup(dir, size, opt.lookup);
  const Texel& ref = a.strict.reference;
  return fmt::format("lookup dir={} got={} exact={}(i {}, j {}) strict=[{}] spec=[{}]", str(dir),
                     got, faceName(ref.face), ref.i, ref.j, describeRange(a.strict),
                     describeRange(a.spec));
}

std::string describeVector(ProbeKind kind, const glm::vec4* in, const glm::vec3& got,
                           const JudgeOptions& opt) {
  const glm::vec3 I = xyz(in[0]), N = xyz(in[1]);
  if (!refracts(kind)) {
    const BallVec b = reflectBounds(I, N, opt.arithmetic.spec);
    return fmt::format(
        "reflect I={} N={} got={} exact=({:.9g}, {:.9g}, {:.9g}) spec+-({:.3g}, "
        "{:.3g}, {:.3g})",
        str(I), str(N), str(got), b[0].c, b[1].c, b[2].c, b[0].r, b[1].r, b[2].r);
  }
  const RefractBounds b = refractBounds(I, N, in[0].w, opt.arithmetic.spec);
  return fmt::format(
      "refract I={} N={} eta={} got={} exact=({:.9g}, {:.9g}, {:.9g}) "
      "spec+-({:.3g}, {:.3g}, {:.3g}) k={:.9g}+-{:.3g}{}",
      str(I), str(N), in[0].w, str(got), b.t[0].c, b.t[1].c, b.t[2].c, b.t[0].r, b.t[1].r, b.t[2].r,
      b.k.c, b.k.r,
      b.zeroAllowed ? (b.refractedAllowed ? " (zero or refracted)" : " (zero only)") : "");
}

// A verdict that needs no acceptance set, where one is certain: exact texels and vectors,
// undefined lookups, and vectors within the strict floor (vector_acceptance.hpp), whose
// boundUnits is then an upper bound. Nothing otherwise.
std::optional<SampleVerdict> quickTexel(ProbeKind kind, int size, const glm::vec3& dir,
                                        const glm::vec4& texel) {
  if (!isDefinedDirection(dir)) return SampleVerdict{Verdict::Undefined, 0.0, 0.0};
  const std::optional<Texel> t = decodeTexel(kind, texel, size);
  if (!t || !(*t == nearestTexel(dir, size))) return std::nullopt;
  return SampleVerdict{Verdict::Exact, 0.0, 0.0};
}

std::optional<SampleVerdict> quickVector(ProbeKind kind, const glm::vec4* in, const glm::vec3& got,
                                         const JudgeOptions& opt) {
  const glm::vec3 I = xyz(in[0]), N = xyz(in[1]);
  const std::optional<QuickVerdict> q = refracts(kind)
                                            ? quickJudgeRefract(I, N, in[0].w, got, opt.arithmetic)
                                            : quickJudgeReflect(I, N, got, opt.arithmetic);
  if (!q) return std::nullopt;
  return SampleVerdict{q->verdict, q->boundUnitsAtMost, q->ulps};
}

// ---- each probe kind's row: judge, describe, quick verdict, viewer's error -----------------

// A NEAREST lookup's readback under a wrap mode within the face (wrap.hpp): a texel id, or the
// border colour (0, 0, 0, 0); nothing where it is neither.
std::optional<WrappedTexel> readWrapped(const ProbeSetup& setup, const glm::vec4& texel) {
  if (texel == glm::vec4(0.0f)) return WrappedTexel{};
  const std::optional<Texel> t = decodeTexel(setup.kind, texel, setup.faceSize);
  if (!t) return std::nullopt;
  return WrappedTexel{*t};
}

std::string wrappedName(const WrappedTexel& t) {
  return t ? fmt::format("{}(i {}, j {})", faceName(t->face), t->i, t->j) : "border";
}

// judgeTexel's verdict under the setup's wrap mode within the face.
SampleVerdict judgeWrappedTexel(const ProbeSetup& setup, const glm::vec3& dir,
                                const glm::vec4& texel, const JudgeOptions& opt) {
  if (!isDefinedDirection(dir)) return {Verdict::Undefined, 0.0, 0.0};
  const std::optional<WrappedTexel> t = readWrapped(setup, texel);
  if (!t) {
    SampleVerdict s{Verdict::Fail, INFINITY, 0.0};
    s.failure = Failure::NotATexel;
    return s;
  }
  const LookupVerdict v = judgeWrappedLookup(dir, setup.faceSize, setup.wrap, *t, opt.lookup);
  const bool other = v.verdict != Verdict::Exact;
  SampleVerdict s{v.verdict, v.boundUnits, 0.0, other ? v.texelDistance : 0.0, other};
  if (v.verdict == Verdict::Fail) {
    const bool onFace = std::isfinite(v.texelDistance);
    s.failure = onFace ? Failure::WrongTexel : Failure::WrongFace;
    s.measure = onFace || !*t
                    ? v.texelDistance
                    : degreesBetween(glm::dvec3(dir), texelCentreDirection(**t, setup.faceSize));
  }
  return s;
}

std::string describeWrappedTexel(const ProbeSetup& setup, const glm::vec3& dir,
                                 const glm::vec4& texel, const JudgeOptions& opt) {
  const std::optional<WrappedTexel> t = readWrapped(setup, texel);
  const std::string got =
      t ? wrappedName(*t)
        : fmt::format("no texel: raw({}, {}, {}, {})", texel.x, texel.y, texel.z, texel.w);
  const WrappedLookup strict =
      acceptWrappedLookup(dir, setup.faceSize, setup.wrap, opt.lookup.strict);
  const WrappedLookup spec = acceptWrappedLookup(dir, setup.faceSize, setup.wrap, opt.lookup.spec);
  return fmt::format(
      "lookup {} within the face dir={} got={} exact={} strict=[{}] spec=[{}] (indices before "
      "the wrap)",
      wrapName(setup.wrap), str(dir), got, wrappedName(strict.reference), describeRange(strict.raw),
      describeRange(spec.raw));
}

SampleVerdict judgeCubeTexel(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                             const JudgeOptions& opt) {
  if (faceWrap(setup) != Wrap::ClampToEdge)
    return judgeWrappedTexel(setup, xyz(in[0]), out[0], opt);
  return judgeTexel(setup.kind, cubeSize(setup.kind, setup.faceSize), xyz(in[0]), out[0], opt);
}
std::string describeCubeTexel(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                              const JudgeOptions& opt) {
  if (faceWrap(setup) != Wrap::ClampToEdge)
    return describeWrappedTexel(setup, xyz(in[0]), out[0], opt);
  return describeTexel(setup.kind, cubeSize(setup.kind, setup.faceSize), xyz(in[0]), out[0], opt);
}
std::optional<SampleVerdict> quickCubeTexel(const ProbeSetup& setup, const glm::vec4* in,
                                            const glm::vec4* out, const JudgeOptions&) {
  return quickTexel(setup.kind, cubeSize(setup.kind, setup.faceSize), xyz(in[0]), out[0]);
}
double viewerCubeTexel(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                       const JudgeOptions&) {
  const glm::vec3 dir = xyz(in[0]);
  if (!isDefinedDirection(dir)) return NAN;
  const std::optional<Texel> t = decodeTexel(setup.kind, out[0], setup.faceSize);
  if (!t) return 180.0;
  return degreesBetween(glm::dvec3(dir), texelCentreDirection(*t, setup.faceSize));
}

SampleVerdict judgeVectorSample(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                                const JudgeOptions& opt) {
  return fromVector(judgeVector(setup.kind, in, xyz(out[0]), opt), xyz(out[0]));
}
std::string describeVectorSample(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                                 const JudgeOptions& opt) {
  return describeVector(setup.kind, in, xyz(out[0]), opt);
}
std::optional<SampleVerdict> quickVectorSample(const ProbeSetup& setup, const glm::vec4* in,
                                               const glm::vec4* out, const JudgeOptions& opt) {
  return quickVector(setup.kind, in, xyz(out[0]), opt);
}
double viewerVector(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                    const JudgeOptions& opt) {
  const glm::vec3 I = xyz(in[0]), N = xyz(in[1]), got = xyz(out[0]);
  if (!isDefinedVectorInput(I, N, setup.kind == ProbeKind::Refract ? in[0].w : 1.0f)) return NAN;
  glm::dvec3 exact;
  if (setup.kind == ProbeKind::Reflect) {
    const BallVec b = reflectBounds(I, N, opt.arithmetic.spec);
    exact = {b[0].c, b[1].c, b[2].c};
  } else {
    const RefractBounds b = refractBounds(I, N, in[0].w, opt.arithmetic.spec);
    exact = b.k.c < 0.0 ? glm::dvec3(0.0) : glm::dvec3(b.t[0].c, b.t[1].c, b.t[2].c);
  }
  const bool zeroExact = exact == glm::dvec3(0.0), zeroGot = got == glm::vec3(0.0f);
  if (!finite(glm::vec4(got, 0.0f))) return 180.0;
  if (zeroExact || zeroGot) return zeroExact == zeroGot ? 0.0 : 180.0;
  return degreesBetween(exact, glm::dvec3(got));
}

// The vector against the reflect/refract oracle; the texel against the lookup oracle applied
// to the driver's own vector, so the two errors stay separable.
SampleVerdict judgeEnvmap(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                          const JudgeOptions& opt) {
  return worse(
      judgeVectorSample(setup, in, out, opt),
      judgeTexel(setup.kind, cubeSize(setup.kind, setup.faceSize), xyz(out[0]), out[1], opt));
}
std::string describeEnvmap(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                           const JudgeOptions& opt) {
  return describeVector(setup.kind, in, xyz(out[0]), opt) + "; " +
         describeTexel(setup.kind, cubeSize(setup.kind, setup.faceSize), xyz(out[0]), out[1], opt);
}
std::optional<SampleVerdict> quickEnvmap(const ProbeSetup& setup, const glm::vec4* in,
                                         const glm::vec4* out, const JudgeOptions& opt) {
  const auto v = quickVector(setup.kind, in, xyz(out[0]), opt);
  const auto t = quickTexel(setup.kind, cubeSize(setup.kind, setup.faceSize), xyz(out[0]), out[1]);
  if (!v || !t) return std::nullopt;
  return worse(*v, *t);
}

SampleVerdict judgeLinearSample(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                                const JudgeOptions& opt) {
  return judgeFiltered(setup, xyz(in[0]), out[0], opt);
}
std::string describeLinearSample(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                                 const JudgeOptions& opt) {
  return describeFiltered(setup, xyz(in[0]), out[0], opt);
}
double viewerLinear(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                    const JudgeOptions&) {  // the footprint's centre, where it is on one face
  const glm::vec3 dir = xyz(in[0]);
  if (!isDefinedDirection(dir)) return NAN;
  const int n = setup.faceSize;
  const Face f = selectFace(dir);
  const FaceCoord st = faceCoord(dir, f);
  const double u = st.s * n, v = st.t * n;
  if (u < 0.5 || u > n - 0.5 || v < 0.5 || v > n - 0.5) return NAN;  // taps on two faces
  // All four taps hold this face's ids, so the blend is (face, u - 1/2, v - 1/2, 1) as the
  // sampler weighed them; a blend that is not is no texel of the face.
  const glm::vec4& b = out[0];
  if (!(std::fabs(b.x - float(int(f))) < 1e-3f) || !(std::fabs(b.w - 1.0f) < 1e-3f) ||
      !std::isfinite(b.y) || !std::isfinite(b.z))
    return 180.0;
  const glm::dvec3 got =
      directionOnFace(f, 2.0 * (double(b.y) + 0.5) / n - 1.0, 2.0 * (double(b.z) + 0.5) / n - 1.0);
  return degreesBetween(glm::dvec3(dir), got);
}

double notScored(const ProbeSetup&, const glm::vec4*, const glm::vec4*, const JudgeOptions&) {
  return NAN;
}

// In ProbeKind's order. LINEAR's quick verdicts live in judgeFiltered itself.
constexpr ProbeJudge kByKind[kProbeKindCount] = {
    {judgeCubeTexel, describeCubeTexel, quickCubeTexel, viewerCubeTexel, quickLookups},  // lookup
    {judgeCubeTexel, describeCubeTexel, quickCubeTexel, notScored, quickFaces},          // faces
    {judgeVectorSample, describeVectorSample, quickVectorSample, viewerVector,
     quickVectors},  // reflect
    {judgeVectorSample, describeVectorSample, quickVectorSample, viewerVector,
     quickVectors},                                                       // refract
    {judgeEnvmap, describeEnvmap, quickEnvmap, notScored, quickEnvmaps},  // envmap-reflect
    {judgeEnvmap, describeEnvmap, quickEnvmap, notScored, quickEnvmaps},  // envmap-refract
    {judgeLinearSample, describeLinearSample, nullptr, viewerLinear, quickLinears},  // linear
    {judgeLinearSample, describeLinearSample, nullptr, notScored, quickLinears},  // linear-corners
    {judgeMip, describeMip, quickMip, viewerMip, quickMips},                      // mip
    {judgeGather, describeGather, quickGather, notScored, quickGathers},          // gather
    {judgeCompare, describeCompare, quickCompare, notScored, quickCompares},      // compare
    {judgeCompare, describeCompare, quickCompare, notScored, quickCompares},      // compare-linear
    {judgeCubeTexel, describeCubeTexel, quickCubeTexel, viewerCubeTexel, quickEach},  // render
};
constexpr bool everyKindHasARow() {  // a missing trailing row is all null
  for (const ProbeJudge& row : kByKind)
    if (row.judge == nullptr || row.describe == nullptr || row.block == nullptr) return false;
  return true;
}
static_assert(everyKindHasARow(), "a row for every ProbeKind");
// A lookup of another parameterization than the cube (parameterization.hpp).
constexpr ProbeJudge kMap = {judgeMap, describeMap, nullptr, viewerMap, quickEach};

}  // namespace

const ProbeJudge& probeJudge(const ProbeSetup& setup) {
  return parameterizationOf(setup.method) ? kMap : kByKind[int(setup.kind)];
}

std::optional<SampleVerdict> quickSample(const ProbeSetup& setup, const glm::vec4* in,
                                         const glm::vec4* out, const JudgeOptions& opt) {
  if (!hasQuickPath(setup)) return std::nullopt;
  const ProbeJudge& row = probeJudge(setup);
  return row.quick ? row.quick(setup, in, out, opt) : std::nullopt;
}

}  // namespace envmap
