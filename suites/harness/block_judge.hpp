// Block-compressed cubes (BC1, BC3, BC7, ETC2 RGBA8): the blocks the driver was given
// (encodeBlock) decoded by the formats' definitions (block.hpp), and a readback judged by the
// texel whose decoded value it is. NEAREST: the texels the readback matches (within
// BlockPrecision's strict tier, else its spec tier, which caps the verdict at a quality warning)
// are judged as the RGBA32F lookup of their ids, the best of them kept (BC1 repeats each value
// within its block every other texel, so a fetch two texels off in the same block passes there:
// its 2 bits a texel hold no more). LINEAR: the blend of the decoded texels (blockValues).
#pragma once

#include <string>

#include <glm/vec4.hpp>

#include "envmap/linear.hpp"
#include "judge.hpp"

namespace envmap {

// The value texel t of a size x size compressed cube in format f decodes to, each channel in
// [0, 1] (the codes over 255), for the LINEAR oracle.
TexelValue blockValues(TexelFormat f);

SampleVerdict judgeBlockTexel(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                              const JudgeOptions& opt);
std::string describeBlockTexel(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                               const JudgeOptions& opt);
// Whether the readback is the decoded value of some texel of the cube (an unfiltered lookup,
// where LINEAR was due).
bool isBlockTexel(const ProbeSetup& setup, const glm::vec4& got);
// The viewer's error of a NEAREST lookup: the matched texel's centre from the direction; LINEAR
// blends of decoded values name no coordinate (NaN).
double viewerBlockTexel(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                        const JudgeOptions& opt);

}  // namespace envmap
