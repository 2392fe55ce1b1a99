// What the fast-path tests share (fast_path_test.cpp, fast_path_sampler_test.cpp).
#pragma once

#include <span>

#include <glm/vec4.hpp>

#include "judge.hpp"

namespace envmap {

// Two judged cases agree in samples, counts, maxima and worst samples.
void expectSameResult(const CaseResult& a, const CaseResult& b);
// A case judged with the fast paths, on one thread and on two, against the case judged
// without them: every count, maximum, worst sample, failure, alternative and heat-map cell,
// and with `exactUnits` the bound-unit histogram too.
void expectSameWithOrWithout(const ProbeSetup& setup, std::span<const glm::vec4> in,
                             std::span<const glm::vec4> got, bool exactUnits);

}  // namespace envmap
