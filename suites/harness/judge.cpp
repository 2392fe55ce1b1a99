#include "judge.hpp"

#include "envmap/batch.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include <fmt/format.h>
#include <glm/geometric.hpp>

namespace envmap {
namespace {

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

bool finite(const glm::vec4& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

glm::vec3 xyz(const glm::vec4& v) {
  return {v.x, v.y, v.z};
}
std::string str(const glm::vec3& v) {
  return fmt::format("({}, {}, {})", v.x, v.y, v.z);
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
  if (v.verdict == Verdict::Fail) {
    const LookupAcceptance spec = acceptLookup(dir, size, opt.lookup.spec);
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

// A parameterization's NEAREST lookup (parameterization.hpp), judged as judgeTexel judges
// the cube's; a texel of a layer the direction cannot reach counts as a wrong face.
SampleVerdict judgeMapTexel(Parameterization p, int faceSize, const glm::vec3& dir,
                            const glm::vec4& texel, const JudgeOptions& opt) {
  if (!isDefinedDirection(dir)) return {Verdict::Undefined, 0.0, 0.0};
  const MapLayout m = mapLayout(p, faceSize);
  const std::optional<MapTexel> t = decodeMapTexel(texel, m);
  if (!t) {
    SampleVerdict s{Verdict::Fail, INFINITY, 0.0};
    s.failure = Failure::NotATexel;
    return s;
  }
  const LookupVerdict v = judgeMapLookup(p, m, dir, *t, opt.map);
  const bool other = v.verdict != Verdict::Exact;
  SampleVerdict s{v.verdict, v.boundUnits, 0.0, other ? v.texelDistance : 0.0, other};
  if (v.verdict == Verdict::Fail) {
    s.failure = std::isfinite(v.texelDistance) ? Failure::WrongTexel : Failure::WrongFace;
    s.measure = std::isfinite(v.texelDistance)
                    ? v.texelDistance
                    : degreesBetween(glm::dvec3(dir), texelDirection(p, m, *t));
  }
  return s;
}

std::string describeMapTexel(Parameterization p, int faceSize, const glm::vec3& dir,
                             const glm::vec4& texel, const JudgeOptions& opt) {
  const MapLayout m = mapLayout(p, faceSize);
  const std::optional<MapTexel> t = decodeMapTexel(texel, m);
  const std::string got =
      t ? fmt::format("layer {}(i {}, j {})", t->layer, t->i, t->j)
        : fmt::format("no texel: raw({}, {}, {}, {})", texel.x, texel.y, texel.z, texel.w);
  auto ranges = [&](const MapPrecision& precision) {
    const MapAcceptance a = acceptMapLookup(p, m, dir, precision);
    std::string out = a.defined ? "" : "undefined";
    for (int k = 0; k < a.count; ++k) {
      const MapRange& r = a.ranges[k];
      out += fmt::format("{}{} i {}..{} j {}..{}", k ? " | " : "", r.layer, r.i0, r.i1, r.j0, r.j1);
    }
    return out;
  };
  const MapTexel ref = nearestMapTexel(p, m, dir);
  return fmt::format("{} {}x{}x{} dir={} got={} exact=layer {}(i {}, j {}) strict=[{}] spec=[{}]",
                     parameterizationName(p), m.width, m.height, m.layers, str(dir), got, ref.layer,
                     ref.i, ref.j, ranges(opt.map.strict), ranges(opt.map.spec));
}

// A lookup of a cube in a texel format other than RGBA32F as the RGBA32F lookup of the ids it
// returned (canonicalTexel): fn(setup, outputs) on the setup and outputs to judge.
template <typename Fn>
auto asRgba32f(const ProbeSetup& setup, const glm::vec4* out, Fn&& fn) {
  const glm::vec4 id = canonicalTexel(out[0], setup.format);
  ProbeSetup plain = setup;
  plain.format = TexelFormat::Rgba32f;
  return fn(plain, &id);
}

// Whether the batch kernels and quick verdicts know the setup: not another parameterization's
// lookup, nor a cube in another texel format.
bool hasQuickPath(const ProbeSetup& setup) {
  return !parameterizationOf(setup.method) && setup.format == TexelFormat::Rgba32f;
}

TexelValue cubeValues(ProbeKind kind) {
  return kind == ProbeKind::LinearCorners ? cornerIdValue : texelIdValue;
}

SampleVerdict judgeFiltered(const ProbeSetup& setup, const glm::vec3& dir, const glm::vec4& got,
                            const JudgeOptions& opt) {
  // The quick verdicts give the full one's verdict, bound units and texel error, where they
  // apply (linear.hpp); else the full acceptance.
  const int size = cubeSize(setup.kind, setup.faceSize);
  const TexelValue value = cubeValues(setup.kind);
  std::optional<LinearVerdict> q;
  if (opt.quick) q = quickJudgeQuad(dir, size, setup.seamless, value, got, opt.linear);
  if (opt.quick && !q && setup.kind == ProbeKind::LinearCorners)  // across quads or faces
    q = quickJudgeUniform(dir, size, setup.seamless, value, got, opt.linear);
  const LinearVerdict v = q ? *q : judgeLinear(dir, size, setup.seamless, value, got, opt.linear);
  SampleVerdict s{v.verdict, v.boundUnits, 0.0, v.texelError};
  if (v.verdict == Verdict::Fail) {
    s.failure = finite(got) ? Failure::BeyondBound : Failure::NanInf;
    if (s.failure == Failure::BeyondBound) s.measure = v.boundUnits;
    // A texel id where a blend was due: the filter did not run (texel ids only; the corner
    // cube's values are no texel ids).
    if (s.failure == Failure::BeyondBound && setup.kind == ProbeKind::Linear &&
        decodeTexel(setup.kind, got, size))
      s.failure = Failure::Unfiltered, s.measure = v.texelError;
    // Seamless filtering due (GL 4.6 §8.13.1, Vulkan's "Cube Map Edge Handling"), but the value
    // is what filtering within the face alone allows.
    else if (s.failure == Failure::BeyondBound && setup.seamless &&
             judgeLinear(dir, size, false, value, got, opt.linear).verdict != Verdict::Fail)
      s.failure = Failure::SeamsOff;
  }
  return s;
}

std::string describeFiltered(const ProbeSetup& setup, const glm::vec3& dir, const glm::vec4& got,
                             const JudgeOptions& opt) {
  const int size = cubeSize(setup.kind, setup.faceSize);
  // Each channel named: texel ids (face, i, j) or, on the corner cube, the signs of x, y, z.
  const bool corners = setup.kind == ProbeKind::LinearCorners;
  auto v4 = [corners](const glm::dvec4& v) {
    return corners ? fmt::format("(sx {:.7g}, sy {:.7g}, sz {:.7g}, w {:.7g})", v.x, v.y, v.z, v.w)
                   : fmt::format("(face {:.7g}, i {:.7g}, j {:.7g}, w {:.7g})", v.x, v.y, v.z, v.w);
  };
  const LinearAcceptance s =
      acceptLinear(dir, size, setup.seamless, cubeValues(setup.kind), opt.linear.strict);
  const LinearAcceptance p =
      acceptLinear(dir, size, setup.seamless, cubeValues(setup.kind), opt.linear.spec);
  return fmt::format("linear{} dir={} got={} exact={} strict=[{} .. {}] spec=[{} .. {}]",
                     setup.seamless ? " seamless" : " non-seamless", str(dir), v4(glm::dvec4(got)),
                     v4(s.exact), v4(s.lo), v4(s.hi), v4(p.lo), v4(p.hi));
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
  const LookupAcceptance strict = acceptLookup(dir, size, opt.lookup.strict);
  const Texel& ref = strict.reference;
  return fmt::format("lookup dir={} got={} exact={}(i {}, j {}) strict=[{}] spec=[{}]", str(dir),
                     got, faceName(ref.face), ref.i, ref.j, describeRange(strict),
                     describeRange(acceptLookup(dir, size, opt.lookup.spec)));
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

std::optional<SampleVerdict> quickSample(const ProbeSetup& setup, const glm::vec4* in,
                                         const glm::vec4* out, const JudgeOptions& opt) {
  const int size = cubeSize(setup.kind, setup.faceSize);
  if (!hasQuickPath(setup)) return std::nullopt;
  if (!samplesCube(setup.kind)) return quickVector(setup.kind, in, xyz(out[0]), opt);
  if (filtersLinear(setup.kind)) return std::nullopt;  // judgeFiltered looks quickly itself
  if (inputVec4s(setup.kind) == 1) return quickTexel(setup.kind, size, xyz(in[0]), out[0]);
  const auto v = quickVector(setup.kind, in, xyz(out[0]), opt);
  const auto t = quickTexel(setup.kind, size, xyz(out[0]), out[1]);
  if (!v || !t) return std::nullopt;
  return worse(*v, *t);
}

// What the quick look settled for samples [b, b + m): a verdict, or kUnsettled; for Allowed,
// an upper bound of the bound units; the ULPs. From the batch kernels where the probe has them
// (batch.hpp), else sample by sample.
constexpr int kQuickBlock = 1024;
constexpr uint8_t kUnsettled = 0xff;
struct QuickBlock {
  uint8_t verdict[kQuickBlock];
  uint8_t texel[kQuickBlock];  // the batch texel check
  double units[kQuickBlock], ulps[kQuickBlock], texels[kQuickBlock];

  void settle(int k, const std::optional<SampleVerdict>& v) {
    verdict[k] = v ? uint8_t(v->verdict) : kUnsettled;
    if (v) units[k] = v->boundUnits, ulps[k] = v->ulps, texels[k] = v->texels;
  }

  void fill(const ProbeSetup& setup, std::span<const glm::vec4> inputs,
            std::span<const glm::vec4> outputs, const JudgeOptions& opt, size_t b, int m) {
    const size_t in = inputVec4s(setup.kind), out = outputVec4s(setup.kind);
    const int size = cubeSize(setup.kind, setup.faceSize);
    const ProbeKind kind = setup.kind;
    std::fill(texels, texels + m, 0.0);  // only LINEAR's quick verdicts measure texels
    const bool reflects = kind == ProbeKind::Reflect || kind == ProbeKind::EnvmapReflect;
    // Refract's kernel holds for float32 tiers (quickJudgeRefract settles nothing else).
    const bool refractKernel = (kind == ProbeKind::Refract || kind == ProbeKind::EnvmapRefract) &&
                               opt.arithmetic.strict.ulpScale == 1.0 &&
                               opt.arithmetic.spec.ulpScale == 1.0;
    if (reflects)
      classifyReflects(&inputs[b * in], &outputs[b * out], out, size_t(m),
                       opt.arithmetic.strict.roundUlps, opt.arithmetic.spec.roundUlps, verdict,
                       units, ulps);
    if (refractKernel)
      classifyRefracts(&inputs[b * in], &outputs[b * out], out, size_t(m), opt.arithmetic.strict,
                       opt.arithmetic.spec, verdict, units, ulps);
    const bool linearKernel = kind == ProbeKind::Linear && hasQuickPath(setup);
    if (linearKernel) {
      classifyLinears(&inputs[b], &outputs[b], size_t(m), size, opt.linear.strict, opt.linear.spec,
                      verdict, units, texels);
      std::fill(ulps, ulps + m, 0.0);
    }
    const bool kernel = reflects || refractKernel || linearKernel;
    if (kernel)
      for (int k = 0; k < m; ++k)  // kernel classes 0, 1, 2: unsettled, exact, allowed
        verdict[k] = verdict[k] == 1   ? uint8_t(Verdict::Exact)
                     : verdict[k] == 2 ? uint8_t(Verdict::Allowed)
                                       : kUnsettled;
    if (kind == ProbeKind::Lookup && hasQuickPath(setup))
      markExactTexels(&inputs[b], 1, &outputs[b], 1, size_t(m), size, texel);
    if (kind == ProbeKind::Faces) {  // the seed colours as texel ids of the 1x1 faces
      glm::vec4 ids[kQuickBlock];
      for (int k = 0; k < m; ++k) {
        const std::optional<Texel> t = decodeFaceColour(outputs[b + k]);
        ids[k] = t ? glm::vec4(float(t->face), 0.0f, 0.0f, 1.0f) : glm::vec4(-1.0f);
      }
      markExactTexels(&inputs[b], 1, ids, 1, size_t(m), 1, texel);
    }
    const bool envmap = kind == ProbeKind::EnvmapReflect || kind == ProbeKind::EnvmapRefract;
    if (envmap)  // the texel looked up with the driver's vector
      markExactTexels(&outputs[b * 2], 2, &outputs[b * 2 + 1], 2, size_t(m), size, texel);
    for (int k = 0; k < m; ++k) {
      const size_t s = b + k;
      if (kernel && !envmap) continue;  // the kernels settle all the scalar look would
      if ((kind == ProbeKind::Lookup || kind == ProbeKind::Faces) && texel[k]) {
        verdict[k] = uint8_t(Verdict::Exact), units[k] = ulps[k] = 0.0;
        continue;
      }
      if (envmap && texel[k] && kernel) continue;  // an exact texel: the vector's verdict stands
      if (envmap) verdict[k] = kUnsettled;
      settle(k, quickSample(setup, &inputs[s * in], &outputs[s * out], opt));
    }
  }
};

// Worst first: the higher verdict rank, then the more bound units.
bool worseThan(const SampleVerdict& a, const SampleVerdict& b) {
  return std::make_pair(rank(a.verdict), a.boundUnits) >
         std::make_pair(rank(b.verdict), b.boundUnits);
}
auto lessBad = [](const WorstSample& a, const WorstSample& b) {
  return worseThan(a.verdict, b.verdict);
};

// One thread's slice: samples [begin, end).
CaseResult judgeSlice(const ProbeSetup& setup, std::span<const glm::vec4> inputs,
                      std::span<const glm::vec4> outputs, const JudgeOptions& opt, size_t begin,
                      size_t end, size_t firstIndex) {
  const size_t in = inputVec4s(setup.kind), out = outputVec4s(setup.kind);
  CaseResult r;
  r.setup = setup;
  r.samples = end - begin;
  // The worst samples, kept as a heap whose front is the least bad of them.
  auto couldEnterWorst = [&](const SampleVerdict& v) {
    return r.worst.size() < opt.worstCount || worseThan(v, r.worst.front().verdict);
  };
  auto quick = std::make_unique<QuickBlock>();
  std::fill(std::begin(quick->verdict), std::end(quick->verdict), kUnsettled);
  // Exact and undefined samples the quick look settled: certain, and unable to move the maxima
  // or the worst list, so only counted (added to r at the end).
  uint64_t exact = 0, undefined = 0;
  for (size_t s = begin; s < end; ++s) {
    const glm::vec4* i = &inputs[s * in];
    const glm::vec4* o = &outputs[s * out];
    const int k = int((s - begin) % kQuickBlock);
    if (opt.quick && k == 0)
      quick->fill(setup, inputs, outputs, opt, s, int(std::min<size_t>(kQuickBlock, end - s)));
    if (const uint8_t q = quick->verdict[k]; q != kUnsettled) {
      exact += q == uint8_t(Verdict::Exact);
      undefined += q == uint8_t(Verdict::Undefined);
      if (q == uint8_t(Verdict::Exact) || q == uint8_t(Verdict::Undefined)) continue;
      const SampleVerdict v{Verdict(q), quick->units[k], quick->ulps[k], quick->texels[k]};
      if (v.boundUnits <= r.maxBoundUnits && !couldEnterWorst(v)) {
        ++r.counts[q];
        r.maxUlps = std::max(r.maxUlps, v.ulps);
        r.maxTexels = std::max(r.maxTexels, v.texels);  // Allowed: a verdict that passed
        ++r.ulpHistogram[ulpBin(v.ulps)];
        ++r.unitHistogram[unitBin(v.boundUnits)];  // an upper bound
        continue;
      }
    }
    SampleVerdict v;
    v = judgeSample(setup, i, o, opt);
    ++r.counts[int(v.verdict)];
    if (v.verdict != Verdict::Undefined) {
      ++r.ulpHistogram[ulpBin(v.ulps)];
      ++r.unitHistogram[unitBin(v.boundUnits)];
    }
    if (v.verdict == Verdict::Exact || v.verdict == Verdict::Undefined) continue;
    if (v.alternative && v.verdict != Verdict::Fail) r.alternatives.push_back(firstIndex + s);
    if (v.verdict != Verdict::Allowed || (samplesCube(setup.kind) && v.alternative)) {
      const int cls = v.verdict == Verdict::Allowed          ? 0
                      : v.verdict == Verdict::QualityWarning ? 1
                                                             : 2;
      r.heat.add(cls, inputVec4s(setup.kind) == 1 ? xyz(i[0]) : xyz(o[0]));
    }
    r.maxBoundUnits = std::max(r.maxBoundUnits, v.boundUnits);
    r.maxUlps = std::max(r.maxUlps, v.ulps);
    if (v.verdict != Verdict::Fail) r.maxTexels = std::max(r.maxTexels, v.texels);
    if (v.verdict == Verdict::Fail) {
      ++r.failures[int(v.failure)];
      r.failureWorst[int(v.failure)] = std::max(r.failureWorst[int(v.failure)], v.measure);
    }
    if (opt.worstCount == 0 || !couldEnterWorst(v)) continue;
    r.worst.push_back({firstIndex + s, v, {}});
    std::push_heap(r.worst.begin(), r.worst.end(), lessBad);
    if (r.worst.size() > opt.worstCount) {
      std::pop_heap(r.worst.begin(), r.worst.end(), lessBad);
      r.worst.pop_back();
    }
  }
  r.counts[int(Verdict::Exact)] += exact, r.counts[int(Verdict::Undefined)] += undefined;
  r.ulpHistogram[0] += exact, r.unitHistogram[0] += exact;
  std::sort_heap(r.worst.begin(), r.worst.end(), lessBad);
  for (WorstSample& w : r.worst) {
    const size_t s = w.index - firstIndex;
    w.detail = describeSample(setup, &inputs[s * in], &outputs[s * out], opt);
  }
  return r;
}

}  // namespace

int ulpBin(double ulps) {
  if (!(ulps < 0x1p40)) return kUlpBins - 1;
  if (ulps < 8.0) return int(ulps * 8.0);
  return std::min(kUlpBins - 1, 64 + int(std::floor(std::log2(ulps))) - 3);
}
int unitBin(double units) {
  if (!(units < 0x1p19)) return kUnitBins - 1;
  if (units < 1.0) return int(units * 128.0);
  return std::min(kUnitBins - 1, 128 + int(std::floor(std::log2(units))));
}
double ulpBinTop(int bin) {
  return bin < 64 ? (bin + 1) / 8.0 : std::ldexp(1.0, bin - 64 + 4);
}
double unitBinTop(int bin) {
  return bin < 128 ? (bin + 1) / 128.0 : std::ldexp(1.0, bin - 127);
}

void FaceHeat::add(int cls, const glm::vec3& dir) {
  if (!isDefinedDirection(dir)) return;
  if (cells.empty()) cells.assign(size_t(3) * kFaceCount * kHeatBins * kHeatBins, 0);
  const Face f = selectFace(dir);
  const FaceCoord st = faceCoord(dir, f);
  const int sb = std::clamp(int(st.s * kHeatBins), 0, kHeatBins - 1);
  const int tb = std::clamp(int(st.t * kHeatBins), 0, kHeatBins - 1);
  ++cells[((cls * kFaceCount + int(f)) * kHeatBins + tb) * kHeatBins + sb];
}

void FaceHeat::merge(const FaceHeat& other) {
  if (other.cells.empty()) return;
  if (cells.empty()) {
    cells = other.cells;
    return;
  }
  for (size_t k = 0; k < cells.size(); ++k) cells[k] += other.cells[k];
}

JudgeOptions JudgeOptions::forSetup(const ProbeSetup& setup) const {
  JudgeOptions o = *this;
  if (setup.method == Method::Mediump || setup.method == Method::Float16)
    o.arithmetic = {ArithmeticPrecision::relaxed(), ArithmeticPrecision::relaxed()};
  return o;
}

double viewerDegrees(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                     const JudgeOptions& opt) {
  const glm::vec3 dir = xyz(in[0]);
  if (setup.format != TexelFormat::Rgba32f)
    return asRgba32f(setup, out, [&](const ProbeSetup& p, const glm::vec4* o) {
      return viewerDegrees(p, in, o, opt);
    });
  if (setup.kind == ProbeKind::Lookup) {
    if (!isDefinedDirection(dir)) return NAN;
    glm::dvec3 got;
    if (const auto map = parameterizationOf(setup.method)) {
      const MapLayout m = mapLayout(*map, setup.faceSize);
      const std::optional<MapTexel> t = decodeMapTexel(out[0], m);
      if (!t) return 180.0;
      got = texelDirection(*map, m, *t);
    } else {
      const std::optional<Texel> t = decodeTexelId(out[0], setup.faceSize);
      if (!t) return 180.0;
      got = texelCentreDirection(*t, setup.faceSize);
    }
    return degreesBetween(glm::dvec3(dir), got);
  }
  if (setup.kind == ProbeKind::Linear) {  // the footprint's centre, where it is on one face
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
    const glm::dvec3 got = directionOnFace(f, 2.0 * (double(b.y) + 0.5) / n - 1.0,
                                           2.0 * (double(b.z) + 0.5) / n - 1.0);
    return degreesBetween(glm::dvec3(dir), got);
  }
  if (setup.kind != ProbeKind::Reflect && setup.kind != ProbeKind::Refract) return NAN;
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

double setupTexelDegrees(const ProbeSetup& setup) {
  if (!samplesCube(setup.kind)) return 0.0;
  if (const auto map = parameterizationOf(setup.method))
    return texelDegrees(mapLayout(*map, setup.faceSize).texels());
  const int n = cubeSize(setup.kind, setup.faceSize);
  return texelDegrees(int64_t(kFaceCount) * n * n);
}

JudgeOptions JudgeOptions::forDriver(const DriverIdentity& id) {
  JudgeOptions opt;
  if (id.subTexelPrecisionBits > 0) {
    opt.lookup.spec = LookupPrecision::spec(id.subTexelPrecisionBits);
    opt.map.spec.sampler = LookupPrecision::spec(id.subTexelPrecisionBits);
    opt.linear = {LinearPrecision::strict(id.subTexelPrecisionBits),
                  LinearPrecision::spec(id.subTexelPrecisionBits)};
  }
  return opt;
}

SampleVerdict judgeSample(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                          const JudgeOptions& opt) {
  if (setup.format != TexelFormat::Rgba32f)
    return asRgba32f(setup, out, [&](const ProbeSetup& p, const glm::vec4* o) {
      return judgeSample(p, in, o, opt);
    });
  const int size = cubeSize(setup.kind, setup.faceSize);
  if (const auto map = parameterizationOf(setup.method))
    return judgeMapTexel(*map, setup.faceSize, xyz(in[0]), out[0], opt);
  switch (setup.kind) {
    case ProbeKind::Lookup:
    case ProbeKind::Faces:
      return judgeTexel(setup.kind, size, xyz(in[0]), out[0], opt);
    case ProbeKind::Reflect:
    case ProbeKind::Refract:
      return fromVector(judgeVector(setup.kind, in, xyz(out[0]), opt), xyz(out[0]));
    case ProbeKind::EnvmapReflect:
    case ProbeKind::EnvmapRefract:
      // The vector against the reflect/refract oracle; the texel against the lookup oracle
      // applied to the driver's own vector, so the two errors stay separable.
      return worse(fromVector(judgeVector(setup.kind, in, xyz(out[0]), opt), xyz(out[0])),
                   judgeTexel(setup.kind, size, xyz(out[0]), out[1], opt));
    case ProbeKind::Linear:
    case ProbeKind::LinearCorners:
      return judgeFiltered(setup, xyz(in[0]), out[0], opt);
  }
  return {Verdict::Fail, INFINITY, 0.0};
}

std::string describeSample(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                           const JudgeOptions& opt) {
  if (setup.format != TexelFormat::Rgba32f)
    return asRgba32f(setup, out, [&](const ProbeSetup& p, const glm::vec4* o) {
      return fmt::format("{} ({}, {}, {}, {}) as ", formatName(setup.format), out[0].x, out[0].y,
                         out[0].z, out[0].w) +
             describeSample(p, in, o, opt);
    });
  const int size = cubeSize(setup.kind, setup.faceSize);
  if (const auto map = parameterizationOf(setup.method))
    return describeMapTexel(*map, setup.faceSize, xyz(in[0]), out[0], opt);
  if (!samplesCube(setup.kind)) return describeVector(setup.kind, in, xyz(out[0]), opt);
  if (filtersLinear(setup.kind)) return describeFiltered(setup, xyz(in[0]), out[0], opt);
  if (inputVec4s(setup.kind) == 1) return describeTexel(setup.kind, size, xyz(in[0]), out[0], opt);
  return describeVector(setup.kind, in, xyz(out[0]), opt) + "; " +
         describeTexel(setup.kind, size, xyz(out[0]), out[1], opt);
}

CaseResult judgeCase(const ProbeSetup& setup, std::span<const glm::vec4> inputs,
                     std::span<const glm::vec4> outputs, const JudgeOptions& opt, size_t firstIndex,
                     unsigned threads) {
  const auto start = std::chrono::steady_clock::now();
  const size_t samples = inputs.size() / inputVec4s(setup.kind);
  threads = std::max(1u, std::min<unsigned>(threads, unsigned(samples / 4096 + 1)));
  std::vector<CaseResult> parts(threads);
  std::vector<std::thread> workers;
  auto slice = [&](unsigned t) {
    parts[t] = judgeSlice(setup, inputs, outputs, opt, samples * t / threads,
                          samples * (t + 1) / threads, firstIndex);
  };
  for (unsigned t = 1; t < threads; ++t) workers.emplace_back(slice, t);
  slice(0);
  for (std::thread& w : workers) w.join();
  CaseResult r = std::move(parts[0]);
  for (unsigned t = 1; t < threads; ++t) r.merge(std::move(parts[t]), opt.worstCount);
  r.oracleSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

void CaseResult::merge(CaseResult&& part, size_t worstCount) {
  samples += part.samples;
  for (int v = 0; v < kVerdictCount; ++v) counts[v] += part.counts[v];
  maxBoundUnits = std::max(maxBoundUnits, part.maxBoundUnits);
  maxUlps = std::max(maxUlps, part.maxUlps);
  maxTexels = std::max(maxTexels, part.maxTexels);
  for (int f = 0; f < kFailureCount; ++f) {
    failures[f] += part.failures[f];
    failureWorst[f] = std::max(failureWorst[f], part.failureWorst[f]);
  }
  nondeterministic += part.nondeterministic;
  positionDependent += part.positionDependent;
  for (int b = 0; b < kUlpBins; ++b) ulpHistogram[b] += part.ulpHistogram[b];
  for (int b = 0; b < kUnitBins; ++b) unitHistogram[b] += part.unitHistogram[b];
  heat.merge(part.heat);
  // Parts arrive in sample order (slices, chunks, steps), so the list stays ascending.
  alternatives.insert(alternatives.end(), part.alternatives.begin(), part.alternatives.end());
  for (WorstSample& w : part.worst) worst.push_back(std::move(w));
  std::stable_sort(worst.begin(), worst.end(), lessBad);
  if (worst.size() > worstCount) worst.resize(worstCount);
  driver.add(part.driver);
  oracleSeconds += part.oracleSeconds;
  harnessSeconds += part.harnessSeconds;
  wallSeconds += part.wallSeconds;
}

std::string CaseResult::summary() const {
  std::string counted;
  for (int v = 0; v < kVerdictCount; ++v)
    counted += fmt::format("{}{} {}", v ? ", " : "", verdictName(Verdict(v)), counts[v]);
  return fmt::format(
      "{}/{}/{}: {} samples: {}; worst {:.3g} bound units, {:.3g} ULP; driver {:.1f} ms "
      "(upload {:.1f}, execute {:.1f}, readback {:.1f}; set-up {:.1f}), oracle {:.1f} ms",
      probeName(setup.kind), stageName(setup.stage), cubeSize(setup.kind, setup.faceSize), samples,
      counted, maxBoundUnits, maxUlps, driver.total() * 1e3, driver.upload * 1e3,
      driver.execute * 1e3, driver.readback * 1e3, driver.setup * 1e3, oracleSeconds * 1e3);
}

std::string_view failureName(Failure f) {
  static constexpr std::string_view kNames[kFailureCount] = {
      "none",           "wrong-face",   "wrong-texel", "not-a-texel", "nan-or-inf",
      "wrong-tir-side", "beyond-bound", "unfiltered",  "seams-off"};
  return kNames[int(f)];
}

std::string CaseResult::headline() const {
  const uint64_t fails = count(Verdict::Fail);
  if (fails == 0) return fmt::format("worst {:.3g} bound units", maxBoundUnits);
  std::vector<std::string> parts;
  auto part = [&](Failure f, const char* text) {
    if (const uint64_t n = failures[int(f)])
      parts.push_back(fmt::format(fmt::runtime(text), n, failureWorst[int(f)]));
  };
  part(Failure::WrongFace, "{} wrong face (up to {:.3g} degrees from the direction)");
  part(Failure::WrongTexel, "{} wrong texel (up to {:.3g} texels from the exact coordinate)");
  part(Failure::NotATexel, "{} not a value of the cube map");
  part(Failure::NanInf, "{} NaN or Inf results");
  part(Failure::WrongTirSide, "{} on the wrong side of total internal reflection");
  part(Failure::BeyondBound, "{} beyond the bound (worst {:.3g} bound units)");
  part(Failure::Unfiltered,
       "{} one texel returned where LINEAR blends (up to {:.3g} texels from the blend)");
  part(Failure::SeamsOff,
       "{} filtered as without seamless filtering (up to {:.3g} bound units beyond it)");
  return fmt::format("{} of {} samples fail: {}", fails, samples, fmt::join(parts, ", "));
}

std::string CaseResult::report() const {
  std::string out = summary();
  for (const WorstSample& w : worst)
    out += fmt::format("\n  sample {} [{}, {:.3g} bound units]: {}", w.index,
                       verdictName(w.verdict.verdict), w.verdict.boundUnits, w.detail);
  return out;
}

}  // namespace envmap
