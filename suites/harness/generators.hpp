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

// Samples [first, first + n) of the stream `seed` for `kind`: directions, I and N uniform on
// the unit sphere (float32); sample s refracts with etas[s % etas.size()]. Counter-based: each
// value is a hash of (seed, sample index, which value), so the stream is the same on every
// machine and for any split into calls or threads.
// Writes out.size() / inputVec4s(kind) samples, starting at sample `first`.
void randomInputs(ProbeKind kind, uint64_t seed, size_t first, std::span<const float> etas,
                  std::span<glm::vec4> out);
std::vector<glm::vec4> randomInputs(ProbeKind kind, size_t n, uint64_t seed,
                                    std::span<const float> etas = {});

}  // namespace envmap
