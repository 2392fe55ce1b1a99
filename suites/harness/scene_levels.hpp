// The level of detail of a mipmapped scene: texture()'s implicit derivatives are differences of
// the 2 x 2 quad's values, whether the quad's other fragments are pixels the same triangle drew
// or helper invocations (a triangle's quad holds no other triangle's fragments), so each is the
// drawing triangle's shading there, extrapolated past the triangle for helpers, its vertices
// snapped together (scene.hpp quadShading). lod.hpp's acceptQuadMip turns the quad into level
// windows.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "envmap/scene.hpp"
#include "judge.hpp"
#include "mip_judge.hpp"

namespace envmap {

// What a frame's judging knows, for the quads.
struct SceneFrame {
  const SceneGeometry& g;
  const SceneShading& sh;
  std::span<const glm::vec4> px;  // vector, texel per pixel
  const std::vector<VertexStage>& specStages;
  const std::vector<VertexStage>& strictStages;
  const JudgeOptions& opt;
  RasterPrecision raster;
};

// One judging thread's quads of its current pair of rows, per triangle (the four pixels of a
// quad share them).
struct SceneQuadCache {
  int y0 = -1;
  std::unordered_map<uint64_t, QuadLevels> quads;  // key: x0 and the triangle
};

// The windows of pixel (x, y), its lookup `setup` (a bilinear chain), drawn by one of `tris`
// (the triangles whose shading may give its vector): each tier's union over them. Nothing
// where a value of the quad is no single ball (refraction that may or may not reach the
// critical angle) or the snapping leaves rho without a lower bound: the level is then not
// judged.
std::optional<MipWindows> sceneLevels(const SceneFrame& f, const ProbeSetup& setup, int x, int y,
                                      std::span<const uint32_t> tris, SceneQuadCache& cache);

// Every level of the chain, for a pixel whose level cannot be judged: the texel is still judged
// against the blend of the levels the readback names. No exact level (NaN).
MipWindows anyLevel(const ProbeSetup& setup, const glm::vec3& dir);

// A failing pixel's lookup, described: the chain, the vector, the readback and the windows.
std::string describeSceneMip(const ProbeSetup& setup, const glm::vec3& dir, const glm::vec4& got,
                             const std::optional<MipWindows>& w);

}  // namespace envmap
