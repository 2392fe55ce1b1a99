#include "map_judge.hpp"

#include <cmath>

#include <fmt/format.h>

#include "probe_judges.hpp"

namespace envmap {
namespace {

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

}  // namespace

SampleVerdict judgeMap(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                       const JudgeOptions& opt) {
  return judgeMapTexel(*parameterizationOf(setup.method), setup.faceSize, xyz(in[0]), out[0], opt);
}

std::string describeMap(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                        const JudgeOptions& opt) {
  return describeMapTexel(*parameterizationOf(setup.method), setup.faceSize, xyz(in[0]), out[0],
                          opt);
}

double viewerMap(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                 const JudgeOptions&) {
  const glm::vec3 dir = xyz(in[0]);
  if (!isDefinedDirection(dir)) return NAN;
  const Parameterization map = *parameterizationOf(setup.method);
  const MapLayout m = mapLayout(map, setup.faceSize);
  const std::optional<MapTexel> t = decodeMapTexel(out[0], m);
  if (!t) return 180.0;
  return degreesBetween(glm::dvec3(dir), texelDirection(map, m, *t));
}

}  // namespace envmap
