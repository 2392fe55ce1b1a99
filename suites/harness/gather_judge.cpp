#include "gather_judge.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "envmap/batch.hpp"
#include "envmap/gather.hpp"
#include "probe_judges.hpp"

namespace envmap {
namespace {

// Whether the readback is footprint q read through the method's two components: each tap that
// exists exactly its texel's id in both; the missing corner tap (if any) the average of the
// three real ones (strict) or anything between them (spec).
bool reads(const GatherQuad& q, const glm::vec4* out, const ProbeSetup& setup, bool strict) {
  const auto [c0, c1] = gatherComponents(setup.method);
  const int comps[2] = {c0, c1}, n = setup.faceSize;
  for (int o = 0; o < 2; ++o)
    for (int k = 0; k < 4; ++k) {
      const float got = out[o][k];
      if (k != q.missing) {
        if (got != gatherId(q.taps[k], comps[o], n)) return false;
        continue;
      }
      double lo = INFINITY, hi = -INFINITY, sum = 0.0;
      for (int m = 0; m < 4; ++m)
        if (m != k) {
          const double id = gatherId(q.taps[m], comps[o], n);
          lo = std::min(lo, id), hi = std::max(hi, id), sum += id;
        }
      // The average in float arithmetic: within 4 ULPs of the exact third of the sum.
      const double avg = sum / 3.0, slack = 4.0 * std::ldexp(1.0, std::ilogb(avg + 1.0) - 23);
      if (strict ? !(std::fabs(got - avg) <= slack) : !(got >= lo - slack && got <= hi + slack))
        return false;
    }
  return true;
}

bool readsAny(const GatherAcceptance& a, const glm::vec4* out, const ProbeSetup& setup,
              bool strict) {
  return std::any_of(a.quads.begin(), a.quads.end(),
                     [&](const GatherQuad& q) { return reads(q, out, setup, strict); });
}

// The texel each tap names in the first component, where it names one.
std::array<std::optional<Texel>, 4> tapsRead(const glm::vec4* out, const ProbeSetup& setup) {
  std::array<std::optional<Texel>, 4> t;
  const int c = gatherComponents(setup.method).first;
  for (int k = 0; k < 4; ++k) t[k] = decodeGatherId(out[0][k], c, setup.faceSize);
  return t;
}

std::string tapName(const std::optional<Texel>& t) {
  return t ? fmt::format("{}({}, {})", faceName(t->face), t->i, t->j) : "none";
}

}  // namespace

SampleVerdict judgeGather(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                          const JudgeOptions& opt) {
  const glm::vec3 dir = xyz(in[0]);
  const int n = setup.faceSize;
  const auto [strict, spec] = answerGather(dir, n, setup.seamless, opt.linear);
  if (!strict.defined) return {Verdict::Undefined, 0.0, 0.0};
  const bool exact = reads(strict.exact, out, setup, true);
  const bool inStrict = exact || readsAny(strict, out, setup, true);
  const bool inSpec = inStrict || readsAny(spec, out, setup, false);
  SampleVerdict v{classify(exact, inStrict, inSpec), exact ? 0.0 : inSpec ? 1.0 : 2.0, 0.0};
  v.alternative = inSpec && !exact;  // another footprint the coordinate's error allows
  if (v.verdict != Verdict::Fail) return v;
  const auto taps = tapsRead(out, setup);
  // Every tap a texel (the missing corner aside), both components naming the same one.
  const int c1 = gatherComponents(setup.method).second;
  for (int k = 0; k < 4; ++k) {
    const bool corner = k == strict.exact.missing;
    if (!corner && (!taps[k] || decodeGatherId(out[1][k], c1, n) != taps[k])) {
      v.failure = std::isfinite(out[0][k]) && std::isfinite(out[1][k]) ? Failure::NotATexel
                                                                       : Failure::NanInf;
      return v;
    }
  }
  // A tap on a face no allowed footprint reads: degrees to its centre; else texels from the
  // exact footprint's tap.
  FaceSet faces;
  for (const GatherQuad& q : spec.quads)
    for (int k = 0; k < 4; ++k)
      if (k != q.missing) faces.add(q.taps[k].face);
  v.failure = Failure::WrongTexel;
  for (int k = 0; k < 4; ++k) {
    if (!taps[k] || k == strict.exact.missing) continue;
    if (!faces.has(taps[k]->face)) {
      v.failure = Failure::WrongFace;
      v.measure =
          std::max(v.measure, degreesBetween(glm::dvec3(dir), texelCentreDirection(*taps[k], n)));
    } else if (v.failure == Failure::WrongTexel) {
      const Texel& e = strict.exact.taps[k];
      v.measure = std::max(
          v.measure, e.face == taps[k]->face
                         ? double(std::max(std::abs(e.i - taps[k]->i), std::abs(e.j - taps[k]->j)))
                         : 1.0);
    }
  }
  return v;
}

std::optional<SampleVerdict> quickGather(const ProbeSetup& setup, const glm::vec4* in,
                                         const glm::vec4* out, const JudgeOptions&) {
  const glm::vec3 dir = xyz(in[0]);
  if (!isDefinedDirection(dir)) return SampleVerdict{Verdict::Undefined, 0.0, 0.0};
  if (!reads(exactGather(dir, setup.faceSize, setup.seamless), out, setup, true))
    return std::nullopt;
  return SampleVerdict{Verdict::Exact, 0.0, 0.0};
}

namespace {
// gatherId as a texelTable's function, the component its parameter.
double gatherIdOf(const Texel& t, int size, int component) {
  return gatherId(t, component, size);
}
}  // namespace

void classifyGatherBlock(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                         size_t n, uint8_t* cls) {
  const auto [c0, c1] = gatherComponents(setup.method);
  const int size = setup.faceSize;
  classifyGathers(in, out, n, size, texelTable(gatherIdOf, size, c0),
                  texelTable(gatherIdOf, size, c1), cls);
}

std::string describeGather(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                           const JudgeOptions& opt) {
  const glm::vec3 dir = xyz(in[0]);
  // The oracle's own answer: the sets a verdict on this gather is decided on.
  const auto [strict, spec] = answerGather(dir, setup.faceSize, setup.seamless, opt.linear);
  const auto taps = tapsRead(out, setup);
  std::string exact;
  for (int k = 0; k < 4; ++k)
    exact += fmt::format("{}{}", k ? " " : "",
                         k == strict.exact.missing ? "missing" : tapName(strict.exact.taps[k]));
  const auto [c0, c1] = gatherComponents(setup.method);
  return fmt::format(
      "gather components {}, {} of {}x{}{} dir=({}, {}, {}) got=[{} {} {} {}] raw=({}, {}, {}, "
      "{}) exact=[{}] footprints allowed: strict {}, spec {}",
      c0, c1, setup.faceSize, setup.faceSize, setup.seamless ? " seamless" : " non-seamless", dir.x,
      dir.y, dir.z, tapName(taps[0]), tapName(taps[1]), tapName(taps[2]), tapName(taps[3]),
      out[0].x, out[0].y, out[0].z, out[0].w, exact, strict.quads.size(), spec.quads.size());
}

}  // namespace envmap
