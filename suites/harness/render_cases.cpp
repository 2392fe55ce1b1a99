// Cubes drawn through the six 90-degree cameras (probe.hpp's RenderPath, cubeCameras), sampled
// back by NEAREST lookups: each texel must hold the direction through its centre, so a face
// drawn from the wrong camera, flipped, swapped or half a pixel off names another texel or none
// (decodeRenderedTexel). Each path on a power-of-two and an odd face.
#include <fmt/format.h>

#include "case_builder.hpp"

namespace envmap {

std::vector<CaseSpec> renderCases() {
  std::vector<CaseSpec> cases;
  uint64_t seed = 680000;
  for (RenderPath path : {RenderPath::PerFace, RenderPath::Layered, RenderPath::Copy})
    for (int size : {64, 63}) {
      ProbeSetup setup{ProbeKind::Render, Stage::Fragment, size, true, Method::Builtin};
      setup.render = path;
      const uint64_t s = seed += 1000;
      cases.push_back(explicitCase(
          fmt::format("render/{}-{}", renderPathName(path), size), setup,
          fmt::format("a {} x {} cube drawn through the six cameras by the {} path, each texel the "
                      "direction through its centre; NEAREST lookups near the edges and at random",
                      size, size, renderPathName(path)),
          [s, size] {
            return joined(nearEdges(s, size, 4096), randomDirections(s + 50000, 4096));
          }));
    }
  return cases;
}

}  // namespace envmap
