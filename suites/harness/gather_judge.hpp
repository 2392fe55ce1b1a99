// The gather probe's row of the probe-kind table (probe_judges.hpp): its readback is two
// components of textureGather, each the four taps' packed ids (probe.hpp's gatherId), judged
// against gather.hpp's footprints, exactly: a tap is one texel or, at a cube corner, a value
// between the three real ones.
#pragma once

#include <optional>
#include <string>

#include "judge.hpp"

namespace envmap {

SampleVerdict judgeGather(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                          const JudgeOptions& opt);
// The full verdict where the readback is the exact footprint (Exact) or the direction is
// undefined; nothing otherwise.
std::optional<SampleVerdict> quickGather(const ProbeSetup& setup, const glm::vec4* in,
                                         const glm::vec4* out, const JudgeOptions& opt);
// The batch kernel's first look at samples [0, n) (batch.hpp's classifyGathers: cls 1 exact,
// 0 unsettled).
void classifyGatherBlock(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                         size_t n, uint8_t* cls);
std::string describeGather(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                           const JudgeOptions& opt);

}  // namespace envmap
