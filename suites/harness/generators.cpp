#include "generators.hpp"

#include <cmath>
#include <random>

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

std::vector<glm::vec4> randomInputs(ProbeKind kind, size_t n, uint64_t seed,
                                    std::span<const float> etas) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  auto unit = [&] {
    double x, y, z, len;
    do {
      x = g(rng), y = g(rng), z = g(rng);
      len = std::sqrt(x * x + y * y + z * z);
    } while (len < 1e-6);
    return glm::vec4(float(x / len), float(y / len), float(z / len), 0.0f);
  };
  const int per = inputVec4s(kind);
  const bool refracts = kind == ProbeKind::Refract || kind == ProbeKind::EnvmapRefract;
  std::vector<glm::vec4> in;
  in.reserve(n * per);
  for (size_t s = 0; s < n; ++s) {
    in.push_back(unit());
    if (per == 1) continue;
    if (refracts && !etas.empty()) in.back().w = etas[s % etas.size()];
    in.push_back(unit());
  }
  return in;
}

}  // namespace envmap
