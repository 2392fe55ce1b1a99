#include "generators.hpp"

#include <algorithm>
#include <cmath>

#include "envmap/materials.hpp"

namespace envmap {

std::vector<float> iorSweep(int denseSteps) {
  std::vector<float> etas;
  for (const Material& from : materials())
    for (const Material& to : materials())
      if (from.name != to.name) etas.push_back(float(eta(from, to)));
  for (int i = 0; i < denseSteps; ++i)
    etas.push_back(float(std::exp2(-2.0 + 4.0 * i / (denseSteps - 1))));  // 2^-2 .. 2^2
  return etas;
}

namespace {

// A 32-bit integer hash with low bias (C. Wellons' "lowbias32"): the counter-based generator.
inline uint32_t hash32(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

// Uniform on the unit sphere from two uniforms (Archimedes: z uniform in [-1, 1], the angle
// uniform): z = 1 - 2 u, (x, y) = sqrt(1 - z^2) (cos 2 pi v, sin 2 pi v). cos and sin are
// minimax polynomials on the octant after an exact quadrant reduction (error < 1e-7, so
// |v| = 1 within float32 rounding), written without branches so the loop vectorizes.
inline void unitVector(uint32_t hu, uint32_t hv, float* out) {
  const float u = float(hu >> 8) * 0x1p-24f, v = float(hv >> 8) * 0x1p-24f;  // [0, 1)
  const float z = 1.0f - 2.0f * u;
  const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
  const float q = float(int(v * 4.0f + 0.5f));      // quadrant 0..4: round(4 v), exact
  const float t = (v * 4.0f - q) * 1.57079632679f;  // [-pi/4, pi/4]
  const float t2 = t * t;
  const float sn =
      t * (1.0f + t2 * (-1.66666546e-1f + t2 * (8.33216087e-3f + t2 * -1.95152959e-4f)));
  const float cs =
      1.0f + t2 * (-0.5f + t2 * (4.16666418e-2f + t2 * (-1.38873163e-3f + t2 * 2.44331571e-5f)));
  const int quadrant = int(q) & 3;
  const float c = quadrant == 0 ? cs : quadrant == 1 ? -sn : quadrant == 2 ? -cs : sn;
  const float s = quadrant == 0 ? sn : quadrant == 1 ? cs : quadrant == 2 ? -sn : -cs;
  out[0] = r * c;
  out[1] = r * s;
  out[2] = z;
  out[3] = 0.0f;
}

// `per` unit vectors for each of samples [first, first + n), into f (4 floats each). Built
// for AVX2 and baseline x86-64 like the oracle's batch kernels; the same floats either way.
// (clang multiversions no templates: one clone per count, each inlining the loop.)
template <int per>
__attribute__((always_inline)) inline void unitVectors(uint32_t key, uint64_t first, size_t n,
                                                       float* f) {
  for (size_t k = 0; k < n; ++k) {
    const uint64_t s = first + k;
    const uint32_t base = hash32(key ^ hash32(uint32_t(s >> 30))) + uint32_t(s) * 4u;
    for (int v = 0; v < per; ++v)
      unitVector(hash32(base + 2u * v), hash32(base + 2u * v + 1u), f + 4 * (per * k + v));
  }
}
__attribute__((target_clones("avx2", "default"))) void oneUnitVector(uint32_t key, uint64_t first,
                                                                     size_t n, float* f) {
  unitVectors<1>(key, first, n, f);
}
__attribute__((target_clones("avx2", "default"))) void twoUnitVectors(uint32_t key, uint64_t first,
                                                                      size_t n, float* f) {
  unitVectors<2>(key, first, n, f);
}

__attribute__((target_clones("avx2", "default"))) void threeUnitVectors(uint32_t key,
                                                                        uint64_t first, size_t n,
                                                                        float* f) {
  unitVectors<3>(key, first, n, f);
}

// The mip probe's: lambda uniform in [-1, 8) in the direction's w (textureLod), and the two
// gradients scaled to 2^-2 .. 2^8 texels of a 64 x 64 face each (textureGrad).
void mipScales(uint32_t key, uint64_t first, std::span<glm::vec4> out) {
  for (size_t k = 0; k < out.size() / 3; ++k) {
    const uint32_t h = hash32(key ^ 0x85ebca6bu ^ hash32(uint32_t(first + k)));
    const float u0 = float(h >> 8) * 0x1p-24f, u1 = float(hash32(h) >> 8) * 0x1p-24f;
    const float u2 = float(hash32(h + 1u) >> 8) * 0x1p-24f;
    out[3 * k].w = -1.0f + 9.0f * u0;
    out[3 * k + 1] *= std::exp2(10.0f * u1 - 2.0f) / 32.0f;
    out[3 * k + 2] *= std::exp2(10.0f * u2 - 2.0f) / 32.0f;
  }
}

// The compare probes': the reference D_ref uniform in [0, 1) in the direction's w.
void compareReferences(uint32_t key, uint64_t first, std::span<glm::vec4> out) {
  for (size_t k = 0; k < out.size(); ++k)
    out[k].w = float(hash32(key ^ 0x27d4eb2fu ^ hash32(uint32_t(first + k))) >> 8) * 0x1p-24f;
}

}  // namespace

void randomInputs(ProbeKind kind, uint64_t seed, size_t first, std::span<const float> etas,
                  std::span<glm::vec4> out) {
  const size_t per = inputVec4s(kind), n = out.size() / per;
  const uint32_t key = hash32(uint32_t(seed) ^ hash32(uint32_t(seed >> 32) + 0x9e3779b9u));
  if (per == 1)
    oneUnitVector(key, first, n, &out[0].x);
  else if (per == 2)
    twoUnitVectors(key, first, n, &out[0].x);
  else
    threeUnitVectors(key, first, n, &out[0].x);
  if (mipmapped(kind)) mipScales(key, first, out);
  if (compares(kind)) compareReferences(key, first, out);
  if ((kind != ProbeKind::Refract && kind != ProbeKind::EnvmapRefract) || etas.empty()) return;
  for (size_t k = 0, e = first % etas.size(); k < n; ++k, e = e + 1 == etas.size() ? 0 : e + 1)
    out[k * per].w = etas[e];
}

std::vector<glm::vec4> randomInputs(ProbeKind kind, size_t n, uint64_t seed,
                                    std::span<const float> etas) {
  std::vector<glm::vec4> out(n * inputVec4s(kind));
  randomInputs(kind, seed, 0, etas, out);
  return out;
}

}  // namespace envmap
