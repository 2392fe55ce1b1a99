#include "scene_levels.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace envmap {
std::optional<MipWindows> sceneLevels(const SceneFrame& f, const ProbeSetup& setup, int x, int y,
                                      std::span<const uint32_t> tris, SceneQuadCache& cache) {
  const int x0 = x & ~1, y0 = y & ~1, own = (x - x0) + 2 * (y - y0);
  if (cache.y0 != y0) cache.quads.clear(), cache.y0 = y0;
  MipWindows w{{}, mipSampler(setup), {}, {}};
  w.q.dir = glm::vec3(f.px[2 * (size_t(y) * f.g.view.width + x)]);
  bool first = true;
  for (uint32_t t : tris) {
    const uint64_t key = uint64_t(x0) << 32 | t;
    auto it = cache.quads.find(key);
    if (it == cache.quads.end()) {
      const std::optional<QuadShading> q = quadShading(f.g, f.specStages[t], f.strictStages[t], t,
                                                       x0, y0, f.sh, f.opt.arithmetic, f.raster);
      it = cache.quads.emplace(key, q ? acceptQuadMip(*q, w.s, f.opt.lod) : QuadLevels{}).first;
    }
    const QuadLevels& l = it->second;
    if (!l.defined) return std::nullopt;
    if (first) {
      w.spec = l.spec[size_t(own)], w.strict = l.strict[size_t(own)], first = false;
    } else {
      widen(w.spec, l.spec[size_t(own)]), widen(w.strict, l.strict[size_t(own)]);
    }
  }
  if (first) return std::nullopt;
  return w;
}

MipWindows anyLevel(const ProbeSetup& setup, const glm::vec3& dir) {
  MipWindows w{{}, mipSampler(setup), {}, {}};
  w.q.dir = dir;
  MipAcceptance a;
  a.defined = true;
  a.dLo = a.levelLo = w.s.base, a.dHi = a.levelHi = w.s.top;
  a.exactD = a.exactLambda = NAN, a.exactLevel = -1;
  a.lambdaLo = -INFINITY, a.lambdaHi = INFINITY;
  w.spec = w.strict = a;
  return w;
}

std::string describeSceneMip(const ProbeSetup& setup, const glm::vec3& dir, const glm::vec4& got,
                             const std::optional<MipWindows>& w) {
  const std::string levels =
      w ? fmt::format("d' {:.6g} .. {:.6g} (strict {:.6g} .. {:.6g}) from its quad", w->spec.dLo,
                      w->spec.dHi, w->strict.dLo, w->strict.dHi)
        : std::string("any level (its quad's values are not bounded)");
  return fmt::format(
      "trilinear chain of {} levels of {}x{} dir=({}, {}, {}) got=(face {}, i {}, j {}, d {}) "
      "outside the blend of the levels it names, or at a level outside {}",
      setup.mip.levels, setup.faceSize, setup.faceSize, dir.x, dir.y, dir.z, got.x, got.y, got.z,
      got.w, levels);
}

}  // namespace envmap
