// The compare probes' rows of the probe-kind table (probe_judges.hpp): the readback is the
// depth comparison samplerCubeShadow returned, judged against compare.hpp's results: NEAREST's
// 0 or 1 of the texels the lookup may fetch, LINEAR's interval of the footprints it may filter.
#pragma once

#include <optional>
#include <string>

#include "judge.hpp"

namespace envmap {

SampleVerdict judgeCompare(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                           const JudgeOptions& opt);
// gather with a reference: the full verdict where the readback is the exact footprint's
// comparisons (Exact) or the input is undefined; nothing otherwise, nor for the other compare
// setups, which the batch kernels take first (classifyCompareBlock).
std::optional<SampleVerdict> quickCompare(const ProbeSetup& setup, const glm::vec4* in,
                                          const glm::vec4* out, const JudgeOptions& opt);
// The batch kernels' first look at samples [0, n) of a compare setup but gather's (batch.hpp's
// classifyCompareNearests and classifyCompareLinears: cls 1 exact, 2 allowed with its bound
// units, the full verdict's own, 0 unsettled); false for gather, which they do not judge.
bool classifyCompareBlock(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                          size_t n, const JudgeOptions& opt, uint8_t* cls, double* units);
std::string describeCompare(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                            const JudgeOptions& opt);

}  // namespace envmap
