// The rows' batch looks (probe_judges.hpp's ProbeJudge::block): the batch kernels (batch.hpp)
// where a probe kind has them, the row's quick verdict sample by sample where it has none.
#pragma once

#include "probe_judges.hpp"

namespace envmap {

void quickEach(const ProbeSetup&, const glm::vec4* in, const glm::vec4* out, int m,
               const JudgeOptions&, QuickBlock& q);
void quickLookups(const ProbeSetup&, const glm::vec4* in, const glm::vec4* out, int m,
                  const JudgeOptions&, QuickBlock& q);
void quickFaces(const ProbeSetup&, const glm::vec4* in, const glm::vec4* out, int m,
                const JudgeOptions&, QuickBlock& q);
void quickVectors(const ProbeSetup&, const glm::vec4* in, const glm::vec4* out, int m,
                  const JudgeOptions&, QuickBlock& q);
void quickEnvmaps(const ProbeSetup&, const glm::vec4* in, const glm::vec4* out, int m,
                  const JudgeOptions&, QuickBlock& q);
void quickLinears(const ProbeSetup&, const glm::vec4* in, const glm::vec4* out, int m,
                  const JudgeOptions&, QuickBlock& q);
void quickMips(const ProbeSetup&, const glm::vec4* in, const glm::vec4* out, int m,
               const JudgeOptions&, QuickBlock& q);
void quickGathers(const ProbeSetup&, const glm::vec4* in, const glm::vec4* out, int m,
                  const JudgeOptions&, QuickBlock& q);
void quickCompares(const ProbeSetup&, const glm::vec4* in, const glm::vec4* out, int m,
                   const JudgeOptions&, QuickBlock& q);

}  // namespace envmap
