#include "compare_judge.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "envmap/batch.hpp"
#include "envmap/compare.hpp"
#include "envmap/gather.hpp"
#include "envmap/layer.hpp"
#include "probe_judges.hpp"

namespace envmap {
namespace {

// The depths the cube holds (probe.hpp's compareDepth), as the oracle takes them: on a cube
// map array, those of the one layer the case's coordinate selects (layer.hpp).
double depthD32f(const Texel& t, int size, int layer) {
  return compareDepth(t, size, TexelFormat::D32f, layer);
}
double depthD16(const Texel& t, int size, int layer) {
  return compareDepth(t, size, TexelFormat::D16, layer);
}
DepthValue depthOf(const ProbeSetup& setup) {
  const int layer = setup.cubeLayers > 0 ? selectLayers(setup.arrayLayer, setup.cubeLayers).lo : 0;
  return DepthValue(setup.format == TexelFormat::D16 ? depthD16 : depthD32f, layer)
      .tabulated(setup.faceSize);
}

// Whether `got` is a result the bits allow (compareResults: bit 0 for 0.0, bit 1 for 1.0).
bool allows(uint8_t bits, float got) {
  return (got == 0.0f && (bits & 1)) || (got == 1.0f && (bits & 2));
}
// How far `got` is from the nearest result the bits allow.
double distance(uint8_t bits, float got) {
  double d = INFINITY;
  if (bits & 1) d = std::min(d, std::fabs(double(got)));
  if (bits & 2) d = std::min(d, std::fabs(double(got) - 1.0));
  return d;
}

// The exact result: the exact texel's comparison (NEAREST), the exact footprint's comparisons
// blended by the exact weights (LINEAR); nothing for an undefined input.
std::optional<double> exactResult(const ProbeSetup& setup, const glm::vec3& dir, float ref) {
  if (!isDefinedDirection(dir) || std::isnan(ref)) return std::nullopt;
  const int n = setup.faceSize;
  const DepthFormat f = depthFormat(setup.format);
  const DepthValue depth = depthOf(setup);
  if (setup.kind == ProbeKind::Compare)
    return comparePasses(setup.compare, f.reference(ref), depth(nearestTexel(dir, n), n)) ? 1.0
                                                                                          : 0.0;
  return exactCompareLinear(dir, ref, n, setup.seamless, setup.compare, f, depth);
}

struct Judged {
  bool defined = false, exact = false, inStrict = false, inSpec = false;
  double exactValue = 0.0, miss = 0.0, units = 0.0;  // miss: distance outside the spec tier
  std::string allowed;                               // what each tier allows, for people
};

bool gathers(const ProbeSetup& setup) {
  return setup.method == Method::Gather;
}

// textureGather with a reference: the footprints gather.hpp allows, each tap compared.
bool readsAny(const GatherAcceptance& a, const ProbeSetup& setup, const float got[4], float ref,
              bool strict) {
  return std::any_of(a.quads.begin(), a.quads.end(), [&](const GatherQuad& q) {
    return readsCompareGather(q, got, ref, setup.faceSize, setup.compare, depthFormat(setup.format),
                              depthOf(setup), strict);
  });
}

bool readsExactGather(const ProbeSetup& setup, const glm::vec3& dir, float ref,
                      const float got[4]) {
  return readsCompareGather(exactGather(dir, setup.faceSize, setup.seamless), got, ref,
                            setup.faceSize, setup.compare, depthFormat(setup.format),
                            depthOf(setup), true, true);
}

// `describe`: with what each tier allows, for people (a failure's evidence only: it costs more
// than the judging).
Judged judged(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
              const JudgeOptions& opt, bool describe = false) {
  Judged j;
  const glm::vec3 dir = xyz(in[0]);
  const float ref = in[0].w, got = out[0].x;
  const int n = setup.faceSize;
  const DepthFormat f = depthFormat(setup.format);
  const DepthValue depth = depthOf(setup);
  if (gathers(setup)) {
    if (!isDefinedDirection(dir) || std::isnan(ref)) return j;
    j.defined = true;
    const float taps[4] = {out[0].x, out[0].y, out[0].z, out[0].w};
    const auto [strict, spec] = answerGather(dir, n, setup.seamless, opt.linear);
    j.exact = readsExactGather(setup, dir, ref, taps);
    j.inStrict = j.exact || readsAny(strict, setup, taps, ref, true);
    j.inSpec = j.inStrict || readsAny(spec, setup, taps, ref, false);
    j.units = j.exact ? 0.0 : j.inSpec ? 1.0 : 2.0;
    j.miss = j.inSpec ? 0.0 : 1.0;
    if (!describe) return j;
    std::string exactTaps;
    const GatherQuad& q = strict.exact;
    for (int k = 0; k < 4; ++k)
      exactTaps += k == q.missing ? " missing"
                                  : fmt::format(" {}({}, {}) {:.9g}", faceName(q.taps[k].face),
                                                q.taps[k].i, q.taps[k].j, depth(q.taps[k], n));
    j.allowed = fmt::format(
        "taps got ({}, {}, {}, {}); exact footprint:{}; footprints allowed: "
        "strict {}, spec {}",
        taps[0], taps[1], taps[2], taps[3], exactTaps, strict.quads.size(), spec.quads.size());
    return j;
  }
  if (setup.kind == ProbeKind::Compare) {
    const std::optional<double> exact = exactResult(setup, dir, ref);
    if (!exact) return j;
    j.defined = true;
    j.exactValue = *exact;
    const Texel t = nearestTexel(dir, n);
    const uint8_t strict =
        acceptCompareNearest(dir, ref, n, setup.compare, f, depth, opt.lookup.strict);
    const uint8_t spec =
        acceptCompareNearest(dir, ref, n, setup.compare, f, depth, opt.lookup.spec);
    j.exact = got == float(j.exactValue);
    j.inStrict = j.exact || allows(strict, got);
    j.inSpec = j.inStrict || allows(spec, got);
    j.miss = j.inSpec ? 0.0 : distance(spec, got);
    j.units = j.exact ? 0.0 : j.inSpec ? 1.0 : 2.0;
    if (!describe) return j;
    auto names = [](uint8_t bits) {
      return bits == 3 ? "0 or 1" : bits == 2 ? "1" : bits == 1 ? "0" : "none";
    };
    j.allowed = fmt::format("texel {}({}, {}) depth {:.9g}; allowed: strict {}, spec {}",
                            faceName(t.face), t.i, t.j, depth(t, n), names(strict), names(spec));
    return j;
  }
  if (std::isnan(ref)) return j;
  const CompareLinearTiers tiers =
      compareLinearTiers(dir, ref, n, setup.seamless, setup.compare, f, depth, opt.linear);
  if (!tiers.defined) return j;
  j.defined = true;
  j.exactValue = tiers.exact;
  const CompareInterval &strict = tiers.strict, &spec = tiers.spec;
  j.exact = got == float(j.exactValue);
  j.inStrict = j.exact || (got >= strict.lo && got <= strict.hi);
  j.inSpec = j.inStrict || (got >= spec.lo && got <= spec.hi);
  j.miss = j.inSpec ? 0.0 : std::isfinite(got) ? std::max(spec.lo - got, got - spec.hi) : INFINITY;
  // Bound units: the distance from the exact blend over the spec interval's reach from it.
  const double reach = std::max({spec.hi - j.exactValue, j.exactValue - spec.lo, 0x1p-24});
  j.units = j.exact ? 0.0 : std::fabs(double(got) - j.exactValue) / reach;
  if (!std::isfinite(j.units)) j.units = 1e9;
  if (describe)
    j.allowed = fmt::format("allowed: strict [{:.9g}, {:.9g}], spec [{:.9g}, {:.9g}]", strict.lo,
                            strict.hi, spec.lo, spec.hi);
  return j;
}

}  // namespace

SampleVerdict judgeCompare(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                           const JudgeOptions& opt) {
  const Judged j = judged(setup, in, out, opt);
  if (!j.defined) return {Verdict::Undefined, 0.0, 0.0};
  SampleVerdict v{classify(j.exact, j.inStrict, j.inSpec), j.units, 0.0};
  v.alternative = j.inSpec && !j.exact;  // another texel or footprint the coordinate allows
  if (v.verdict != Verdict::Fail) return v;
  const glm::vec4& o = out[0];
  const bool finite =
      std::isfinite(o.x) && std::isfinite(o.y) && std::isfinite(o.z) && std::isfinite(o.w);
  v.failure = finite ? Failure::WrongCompare : Failure::NanInf;
  v.measure = std::isfinite(j.miss) ? j.miss : 0.0;
  return v;
}

std::optional<SampleVerdict> quickCompare(const ProbeSetup& setup, const glm::vec4* in,
                                          const glm::vec4* out, const JudgeOptions&) {
  if (!gathers(setup)) return std::nullopt;  // the batch kernels' (classifyCompareBlock)
  const glm::vec3 dir = xyz(in[0]);
  if (!isDefinedDirection(dir) || std::isnan(in[0].w))
    return SampleVerdict{Verdict::Undefined, 0.0, 0.0};
  const float taps[4] = {out[0].x, out[0].y, out[0].z, out[0].w};
  if (!readsExactGather(setup, dir, in[0].w, taps)) return std::nullopt;
  return SampleVerdict{Verdict::Exact, 0.0, 0.0};
}

bool classifyCompareBlock(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                          size_t n, const JudgeOptions& opt, uint8_t* cls, double* units) {
  if (gathers(setup)) return false;
  const double* depths = depthOf(setup).table;
  if (setup.kind == ProbeKind::Compare) {
    classifyCompareNearests(in, out, n, setup.faceSize, setup.compare, depthFormat(setup.format),
                            depths, cls);
    return true;
  }
  classifyCompareLinears(in, out, n, setup.faceSize, setup.compare, depthFormat(setup.format),
                         depths, opt.linear.strict, opt.linear.spec, cls, units);
  return true;
}

std::string describeCompare(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                            const JudgeOptions& opt) {
  const Judged j = judged(setup, in, out, opt, true);
  if (gathers(setup))  // the taps and the footprint are in `allowed`
    return fmt::format("gather {} {} of {}x{}{} dir=({}, {}, {}) ref={:.9g} {}",
                       compareOpName(setup.compare), formatName(setup.format), setup.faceSize,
                       setup.faceSize, setup.seamless ? "" : " non-seamless", in[0].x, in[0].y,
                       in[0].z, in[0].w, j.allowed);
  return fmt::format("{} {} {} of {}x{}{} dir=({}, {}, {}) ref={:.9g} got={:.9g} exact={:.9g} {}",
                     setup.kind == ProbeKind::Compare ? "NEAREST" : "LINEAR",
                     compareOpName(setup.compare), formatName(setup.format), setup.faceSize,
                     setup.faceSize, setup.seamless ? "" : " non-seamless", in[0].x, in[0].y,
                     in[0].z, in[0].w, out[0].x, j.exactValue, j.allowed);
}

}  // namespace envmap
