// Case generators: deterministic, seeded inputs in a probe's input layout (probe.hpp).
// Generators know nothing of drivers or oracles.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec4.hpp>

#include "envmap/probe.hpp"

namespace envmap {

// The refraction ratios a refract case sweeps: eta = n_from / n_to for every ordered pair of
// the seed's materials (both directions), then a dense log-uniform range 0.25 .. 4.
std::vector<float> iorSweep(int denseSteps = 64);

// n samples for `kind`, uniform on the unit sphere (directions, I and N; float32), each
// refracting sample taking the next eta of `etas` in turn.
std::vector<glm::vec4> randomInputs(ProbeKind kind, size_t n, uint64_t seed,
                                    std::span<const float> etas = {});

}  // namespace envmap
