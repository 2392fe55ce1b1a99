// OpenGL's own cube maps: the compatibility profile's texture coordinate generation
// (NORMAL_MAP, REFLECTION_MAP; probe.hpp's texgen-* methods) drawn with no shader, one point a
// sample, and judged by the same exact NEAREST lookup as the shaders' cases, widened only by
// the generation's own error (TexgenPrecision). On a power-of-two and an odd face.
#include <fmt/format.h>

#include "case_builder.hpp"

namespace envmap {

std::vector<CaseSpec> texgenCases() {
  std::vector<CaseSpec> cases;
  uint64_t seed = 700000;
  for (Method m : {Method::TexgenNormalMap, Method::TexgenReflectionMap})
    for (int size : {64, 63}) {
      const ProbeSetup setup{ProbeKind::Lookup, Stage::Fragment, size, true, m};
      const bool normal = m == Method::TexgenNormalMap;
      const uint64_t s = seed += 1000;
      cases.push_back(explicitCase(
          fmt::format("texgen/{}-{}", normal ? "normal-map" : "reflection-map", size), setup,
          fmt::format("a {} x {} texel-id cube sampled with {} texture coordinates, no shader: "
                      "{}; near the edges and at random",
                      size, size, normal ? "NORMAL_MAP" : "REFLECTION_MAP",
                      normal ? "each direction the point's normal"
                             : "each direction the reflection of the point's position about an "
                               "axis normal"),
          [s, size] {
            return joined(nearEdges(s, size, 4096), randomDirections(s + 50000, 4096));
          }));
    }
  return cases;
}

}  // namespace envmap
