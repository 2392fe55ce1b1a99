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
  // SPHERE_MAP: the sphere-map method's image at matched memory (parameterization.hpp), its
  // texel ids sampled at the generated (s, t).
  const ProbeSetup sphere{ProbeKind::Lookup, Stage::Fragment, 64, true, Method::TexgenSphereMap};
  cases.push_back(explicitCase(
      "texgen/sphere-map-64", sphere,
      "the sphere map of a 64 x 64 cube's memory sampled with SPHERE_MAP texture coordinates, "
      "no shader: each direction the reflection of the point's position about an axis normal; "
      "at random",
      [] { return randomDirections(705000, 8192); }));
  return cases;
}

}  // namespace envmap
