// The row of the probe-kind table (probe_judges.hpp) for a lookup of another parameterization
// than the cube (parameterization.hpp: sphere, dual-paraboloid, octahedral, latlong maps):
// NEAREST texels judged as the cube's are, a texel of a layer the direction cannot reach
// counting as a wrong face.
#pragma once

#include <string>

#include "judge.hpp"

namespace envmap {

SampleVerdict judgeMap(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                       const JudgeOptions& opt);
std::string describeMap(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                        const JudgeOptions& opt);
double viewerMap(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                 const JudgeOptions& opt);

}  // namespace envmap
