// Wrap modes on the cube sampler (probe.hpp's Wrap): REPEAT, MIRRORED_REPEAT and
// CLAMP_TO_BORDER set, where the cube is seamless (Vulkan; GL with TEXTURE_CUBE_MAP_SEAMLESS;
// OpenGL ES), must change nothing: the same edges and corners judged as CLAMP_TO_EDGE.
#include <fmt/format.h>

#include "case_builder.hpp"

namespace envmap {
namespace {

// Near the edges (nearEdges), and exactly on them: s or t = +-1 on every face, where a wrap mode
// would read the other side of the face (u = size, REPEAT's 0).
CaseInputs edgesAndOn(uint64_t seed) {
  CaseInputs c = nearEdges(seed, 64, 4096);
  uint64_t k = seed;
  for (int f = 0; f < kFaceCount; ++f)
    for (double side : {-1.0, 1.0})
      for (int n = 0; n < 32; ++n) {
        const double other = 1.8 * uniform(++k) - 0.9;
        c.inputs.push_back(vec(directionOnFace(Face(f), side, other)));
        c.inputs.push_back(vec(directionOnFace(Face(f), other, side)));
      }
  return c;
}

CaseSpec wrapCase(ProbeKind kind, Wrap wrap, uint64_t seed) {
  ProbeSetup setup{kind, Stage::Fragment, 64, true, Method::Builtin};
  setup.wrap = wrap;
  const bool linear = kind == ProbeKind::Linear;
  return explicitCase(
      fmt::format("wrap/{}-{}", wrapName(wrap), linear ? "linear" : "nearest"), setup,
      fmt::format("{} on the cube sampler, {}, near and on the face edges: as CLAMP_TO_EDGE",
                  wrapName(wrap), linear ? "LINEAR (seamless)" : "NEAREST"),
      [seed] { return edgesAndOn(seed); });
}

}  // namespace

std::vector<CaseSpec> wrapCases() {
  std::vector<CaseSpec> cases;
  uint64_t seed = 96000;
  for (ProbeKind kind : {ProbeKind::Lookup, ProbeKind::Linear})
    for (Wrap wrap : {Wrap::Repeat, Wrap::MirroredRepeat, Wrap::ClampToBorder})
      cases.push_back(wrapCase(kind, wrap, seed += 1000));
  return cases;
}

}  // namespace envmap
