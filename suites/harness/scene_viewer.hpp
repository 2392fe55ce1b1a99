// What a viewer sees of a scene's frame (scenes.hpp): the colours of its pictures and the
// direction a returned texel stands for.
#pragma once

#include <array>
#include <cstdint>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "scenes.hpp"

namespace envmap {

// The heat image's colour for an error of `texels` (green within half a texel, yellow at one,
// red from two), white for the other side of the critical angle or coverage, magenta where
// the driver fails.
std::array<uint8_t, 3> heatColour(double texels, bool fail);
// The environment colour a returned texel stands for: the seed's colour as read back, the
// texel's centre, or LINEAR's (a chain's) blend of ids (the footprint's centre, on the nearest
// face).
std::array<uint8_t, 3> returnedColour(const SceneSetup& s, const glm::vec4& t);
// The exact surface's colour for direction d (black where it refracts nowhere).
std::array<uint8_t, 3> exactColour(const SceneSetup& s, const glm::dvec3& d);
// LINEAR (a chain: trilinear): degrees from `exact` to the footprint's centre that the blend
// of texel ids reveals, where the driver's vector `got` puts every tap on its own face (both
// levels' on a chain); 180 for a blend that is no texel of that face. Where the taps straddle
// an edge, blended ids of two faces name no direction, but a blend the judge accepted is
// centred on the lookup's coordinate, so the driver's vector is scored (NaN where the lookup
// failed). (judge.hpp's viewerDegrees scores footprints on the exact direction's face; a
// scene's lookup direction is the driver's own vector.)
double footprintDegrees(const SceneSetup& s, const glm::dvec3& exact, const glm::vec3& got,
                        const glm::vec4& b, bool lookupFailed);

}  // namespace envmap
