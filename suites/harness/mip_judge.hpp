// The mip probe's row of the probe-kind table (probe_judges.hpp): its readback (face, i, j, d)
// names the level coordinate d the sampler used and the texel (or the blend of two levels'
// texels) it read, judged against lod.hpp's level coordinates and cube.hpp's texels per level.
#pragma once

#include <optional>
#include <string>

#include "envmap/lod.hpp"
#include "judge.hpp"

namespace envmap {

// The sampler the setup's chain and filters make, and what picks a sample's level.
MipSampler mipSampler(const ProbeSetup& setup);
LodQuery lodQuery(const ProbeSetup& setup, const glm::vec4* in);

SampleVerdict judgeMip(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                       const JudgeOptions& opt);
// The full verdict without the lookup's acceptance sets, where the readback is the reference
// texel of its level (or the blend of both levels' reference texels) and the level coordinate
// lies in the strict window: Exact, or Allowed for a blend; nothing otherwise.
std::optional<SampleVerdict> quickMip(const ProbeSetup& setup, const glm::vec4* in,
                                      const glm::vec4* out, const JudgeOptions& opt);
std::string describeMip(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                        const JudgeOptions& opt);
// textureQueryLod's readback (lod_query_judge.cpp).
SampleVerdict judgeQueryLod(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                            const JudgeOptions& opt);

// Shared with lod_query_judge.cpp: a sample's query, sampler and both tiers' level windows on
// the face its direction selects (nothing where the spec defines no result); whether v is a
// whole number.
struct MipWindows {
  LodQuery q;
  MipSampler s;
  MipAcceptance spec, strict;
};
std::optional<MipWindows> windowsOn(const ProbeSetup& setup, const glm::vec4* in,
                                    const JudgeOptions& opt);
bool isWholeNumber(float v);

// A bilinear chain's readback (MipChain::bilinear) judged on windows given by the caller: a
// scene's quads, whose level coordinates come from the fragments' own values (acceptQuadMip).
SampleVerdict judgeMipOn(const ProbeSetup& setup, const MipWindows& w, const glm::vec4* out,
                         const JudgeOptions& opt);

// The viewer's error of a single level's texel (its centre's direction); NaN for a blend.
double viewerMip(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                 const JudgeOptions& opt);

}  // namespace envmap
