// One row per probe kind: how its samples are judged, described in evidence, settled quickly
// where a verdict is certain, and scored as the viewer's error. judge.cpp dispatches through
// this table; a new probe kind is a new row (and its functions in probe_judges.cpp).
#pragma once

#include <optional>
#include <string>

#include "judge.hpp"

namespace envmap {

struct ProbeJudge {
  // judgeSample, describeSample, viewerDegrees (judge.hpp), for an RGBA32F setup.
  SampleVerdict (*judge)(const ProbeSetup&, const glm::vec4* in, const glm::vec4* out,
                         const JudgeOptions&);
  std::string (*describe)(const ProbeSetup&, const glm::vec4* in, const glm::vec4* out,
                          const JudgeOptions&);
  // A verdict that needs no acceptance set, where one is certain (exact results, undefined
  // inputs, vectors within the strict floor); nothing otherwise. Null: the kind has none.
  std::optional<SampleVerdict> (*quick)(const ProbeSetup&, const glm::vec4* in,
                                        const glm::vec4* out, const JudgeOptions&);
  double (*viewer)(const ProbeSetup&, const glm::vec4* in, const glm::vec4* out,
                   const JudgeOptions&);
};

// The setup's row: its kind's, or the map row for another parameterization's lookup.
const ProbeJudge& probeJudge(const ProbeSetup& setup);

// Shared with judge.cpp: a verdict's severity rank (an undefined part never hides a failure),
// the worse of two checks of one sample, a vec4's xyz, and whether the batch kernels and quick
// verdicts know the setup (not another parameterization, nor another texel format).
int rank(Verdict v);
SampleVerdict worse(const SampleVerdict& a, const SampleVerdict& b);
glm::vec3 xyz(const glm::vec4& v);
bool hasQuickPath(const ProbeSetup& setup);

}  // namespace envmap
