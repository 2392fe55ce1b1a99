#include "judge.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

namespace envmap {
namespace {

// Severity for combining a sample's checks and ranking worst samples: an undefined part never
// hides a judged failure.
int rank(Verdict v) {
  static constexpr int kRank[kVerdictCount] = {0, 1, 3, 4, 2};  // exact allowed qw fail undefined
  return kRank[int(v)];
}

SampleVerdict worse(const SampleVerdict& a, const SampleVerdict& b) {
  return {rank(a.verdict) >= rank(b.verdict) ? a.verdict : b.verdict,
          std::max(a.boundUnits, b.boundUnits), std::max(a.ulps, b.ulps)};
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

SampleVerdict fromVector(const VectorVerdict& v) {
  SampleVerdict s{v.verdict, 0.0, v.nan ? INFINITY : 0.0};
  for (int c = 0; c < 3; ++c) {
    s.boundUnits = std::max(s.boundUnits, v.boundUnits[c]);
    s.ulps = std::max(s.ulps, v.ulps[c]);
  }
  if (v.verdict == Verdict::Undefined) s.boundUnits = s.ulps = 0.0;
  return s;
}

SampleVerdict judgeTexel(ProbeKind kind, int size, const glm::vec3& dir, const glm::vec4& texel,
                         const JudgeOptions& opt) {
  if (!isDefinedDirection(dir)) return {Verdict::Undefined, 0.0, 0.0};
  const std::optional<Texel> t = decodeTexel(kind, texel, size);
  if (!t) return {Verdict::Fail, INFINITY, 0.0};  // not a value the cube map holds
  const LookupVerdict v = judgeLookup(dir, size, *t, opt.lookup);
  return {v.verdict, v.boundUnits, 0.0};
}

VectorVerdict judgeVector(ProbeKind kind, const glm::vec4* in, const glm::vec3& got,
                          const JudgeOptions& opt) {
  const glm::vec3 I = xyz(in[0]), N = xyz(in[1]);
  return refracts(kind) ? judgeRefract(I, N, in[0].w, got, opt.arithmetic)
                        : judgeReflect(I, N, got, opt.arithmetic);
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
      t ? fmt::format("{}({}, {})", faceName(t->face), t->i, t->j)
        : fmt::format("raw({}, {}, {}, {})", texel.x, texel.y, texel.z, texel.w);
  const LookupAcceptance strict = acceptLookup(dir, size, opt.lookup.strict);
  const Texel& ref = strict.reference;
  return fmt::format("lookup dir={} got={} exact={}({}, {}) strict=[{}] spec=[{}]", str(dir), got,
                     faceName(ref.face), ref.i, ref.j, describeRange(strict),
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

}  // namespace

JudgeOptions JudgeOptions::forDriver(const DriverIdentity& id) {
  JudgeOptions opt;
  if (id.subTexelPrecisionBits > 0)
    opt.lookup.spec = LookupPrecision::spec(id.subTexelPrecisionBits);
  return opt;
}

SampleVerdict judgeSample(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                          const JudgeOptions& opt) {
  const int size = cubeSize(setup.kind, setup.faceSize);
  switch (setup.kind) {
    case ProbeKind::Lookup:
    case ProbeKind::Faces:
      return judgeTexel(setup.kind, size, xyz(in[0]), out[0], opt);
    case ProbeKind::Reflect:
    case ProbeKind::Refract:
      return fromVector(judgeVector(setup.kind, in, xyz(out[0]), opt));
    case ProbeKind::EnvmapReflect:
    case ProbeKind::EnvmapRefract:
      // The vector against the reflect/refract oracle; the texel against the lookup oracle
      // applied to the driver's own vector, so the two errors stay separable.
      return worse(fromVector(judgeVector(setup.kind, in, xyz(out[0]), opt)),
                   judgeTexel(setup.kind, size, xyz(out[0]), out[1], opt));
  }
  return {Verdict::Fail, INFINITY, 0.0};
}

std::string describeSample(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                           const JudgeOptions& opt) {
  const int size = cubeSize(setup.kind, setup.faceSize);
  if (!samplesCube(setup.kind)) return describeVector(setup.kind, in, xyz(out[0]), opt);
  if (inputVec4s(setup.kind) == 1) return describeTexel(setup.kind, size, xyz(in[0]), out[0], opt);
  return describeVector(setup.kind, in, xyz(out[0]), opt) + "; " +
         describeTexel(setup.kind, size, xyz(out[0]), out[1], opt);
}

CaseResult judgeCase(const ProbeSetup& setup, std::span<const glm::vec4> inputs,
                     std::span<const glm::vec4> outputs, const JudgeOptions& opt) {
  const auto start = std::chrono::steady_clock::now();
  const size_t in = inputVec4s(setup.kind), out = outputVec4s(setup.kind);
  CaseResult r;
  r.setup = setup;
  r.samples = inputs.size() / in;
  // The worst samples, kept as a heap whose top is the least bad of them.
  auto lessBad = [](const WorstSample& a, const WorstSample& b) {
    return std::make_pair(rank(a.verdict.verdict), a.verdict.boundUnits) >
           std::make_pair(rank(b.verdict.verdict), b.verdict.boundUnits);
  };
  for (size_t s = 0; s < r.samples; ++s) {
    const SampleVerdict v = judgeSample(setup, &inputs[s * in], &outputs[s * out], opt);
    ++r.counts[int(v.verdict)];
    if (v.verdict == Verdict::Exact || v.verdict == Verdict::Undefined) continue;
    r.maxBoundUnits = std::max(r.maxBoundUnits, v.boundUnits);
    r.maxUlps = std::max(r.maxUlps, v.ulps);
    if (opt.worstCount == 0) continue;
    r.worst.push_back({s, v, {}});
    std::push_heap(r.worst.begin(), r.worst.end(), lessBad);
    if (r.worst.size() > opt.worstCount) {
      std::pop_heap(r.worst.begin(), r.worst.end(), lessBad);
      r.worst.pop_back();
    }
  }
  std::sort_heap(r.worst.begin(), r.worst.end(), lessBad);
  for (WorstSample& w : r.worst)
    w.detail = describeSample(setup, &inputs[w.index * in], &outputs[w.index * out], opt);
  r.oracleSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::string CaseResult::summary() const {
  std::string counted;
  for (int v = 0; v < kVerdictCount; ++v)
    counted += fmt::format("{}{} {}", v ? ", " : "", verdictName(Verdict(v)), counts[v]);
  return fmt::format(
      "{}/{}/{}: {} samples: {}; worst {:.3g} bound units, {:.3g} ULP; driver {:.1f} ms "
      "(upload {:.1f}, execute {:.1f}, readback {:.1f}), oracle {:.1f} ms",
      probeName(setup.kind), stageName(setup.stage), cubeSize(setup.kind, setup.faceSize), samples,
      counted, maxBoundUnits, maxUlps, driver.total() * 1e3, driver.upload * 1e3,
      driver.execute * 1e3, driver.readback * 1e3, oracleSeconds * 1e3);
}

std::string CaseResult::report() const {
  std::string out = summary();
  for (const WorstSample& w : worst)
    out += fmt::format("\n  sample {} [{}, {:.3g} bound units]: {}", w.index,
                       verdictName(w.verdict.verdict), w.verdict.boundUnits, w.detail);
  return out;
}

}  // namespace envmap
