// textureGather of a cube map (layer 2 for gathered lookups): which four texels come back, and in
// which order.
//
// Vulkan "Texel Gathering" (OpImageGather) and GL 4.6 §8.14.2 (textureGather): the footprint is
// LINEAR's, u = s * size - 1/2, i0 = floor(u), i1 = i0 + 1 (likewise v, j0, j1), on the face the
// direction selects, and the result is one component of the texels
//   (tau_i0j1, tau_i1j1, tau_i1j0, tau_i0j0), in that order (x, y, z, w).
// A texel outside the face comes from the adjacent face across that edge when the cube is
// seamless (Vulkan always; GL with TEXTURE_CUBE_MAP_SEAMLESS), else it is clamped to the edge
// ("Cube Map Edge Handling"; GL 4.6 §8.13.1). At a corner the fourth texel does not exist: as for
// LINEAR (linear.hpp), the spec tier takes any value between the three real ones, the strict
// tier their average.
#pragma once

#include <array>
#include <vector>

#include <glm/vec3.hpp>

#include "envmap/cube.hpp"
#include "envmap/linear.hpp"

namespace envmap {

// One footprint a conformant gather may read: its four taps in the result's order, the one a
// corner lacks (-1: none).
struct GatherQuad {
  std::array<Texel, 4> taps{};
  int missing = -1;
  bool operator==(const GatherQuad&) const = default;
};

// Every footprint the tier allows: the faces within its tie, and on each the quads (i0, j0) the
// coordinate can reach within its error (the face coordinate's, and the sub-texel snapping
// LINEAR's weights are allowed: the same u decides the quad). `exact` is the footprint of the
// exact coordinate on the selected face.
struct GatherAcceptance {
  bool defined = false;
  GatherQuad exact;
  std::vector<GatherQuad> quads;
};
GatherAcceptance acceptGather(const glm::vec3& r, int size, bool seamless,
                              const LinearPrecision& p);

// Both tiers' (the spec tier's only where the strict tier's is defined): what a verdict on the
// gather is decided on, and what a failure's evidence shows.
struct GatherAnswer {
  GatherAcceptance strict, spec;
};
GatherAnswer answerGather(const glm::vec3& r, int size, bool seamless,
                          const Tiers<LinearPrecision>& tiers);

// The footprint (i0, j0) of face f, in the result's order.
GatherQuad gatherQuad(Face f, int i0, int j0, int size, bool seamless);
// acceptGather's `exact` alone (a defined direction).
GatherQuad exactGather(const glm::vec3& r, int size, bool seamless);

}  // namespace envmap
