// A quad of a scene triangle's fragments in each configuration its snapped vertices may take
// (scene.hpp quadShading).
#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>

#include "envmap/scene.hpp"

namespace envmap {

std::optional<QuadShading> quadShading(const SceneGeometry& g, const VertexStage& v,
                                       const VertexStage& strict, uint32_t t, int x0, int y0,
                                       const SceneShading& s, const Tiers<ArithmeticPrecision>& a,
                                       const RasterPrecision& p) {
  RasterPrecision unsnapped = p;  // the arithmetic alone: no vertex moves
  unsnapped.subPixelBits = 1000, unsnapped.positionUlps = 0.0;
  QuadShading q;
  for (int k = 0; k < 4; ++k)
    for (int tier = 0; tier < 2; ++tier) {
      const VectorSet own =
          acceptShading(g, tier ? strict : v, t, x0 + (k & 1) + 0.5, y0 + (k >> 1) + 0.5, s,
                        tier ? a.strict : a.spec, unsnapped);
      if (own.balls.size() != 1 || own.zeroAllowed) return std::nullopt;
      (tier ? q.strictRadius : q.specRadius)[size_t(k)] = radiusOf(own.balls[0]);
    }
  // The shading's exact value at (x, y) for window positions wv.
  std::array<glm::dvec3, 3> value, pos, normal;
  for (int k = 0; k < 3; ++k) {
    value[size_t(k)] = centreOf(v.options[size_t(k)][0]);
    pos[size_t(k)] = centreOf(v.eyePos[size_t(k)]);
    normal[size_t(k)] = centreOf(v.eyeNormal[size_t(k)]);
  }
  bool defined = true;
  auto shade = [&](const std::array<glm::dvec2, 3>& wv, double x, double y) {
    const glm::dvec3 b = perspectiveWeights(wv, &g.w[3 * t], x, y);
    auto blend = [&](const std::array<glm::dvec3, 3>& f) {
      return b.x * f[0] + b.y * f[1] + b.z * f[2];
    };
    if (s.perVertex) return blend(value);
    const glm::dvec3 I = glm::normalize(blend(pos)), N = glm::normalize(blend(normal));
    const double d = glm::dot(N, I);
    if (!s.refract) return I - 2.0 * d * N;
    const double eta = s.eta, k = 1.0 - eta * eta * (1.0 - d * d);
    if (k < 0.0) defined = false;
    return eta * I - (eta * d + std::sqrt(std::max(k, 0.0))) * N;
  };
  // Per axis: half a sub-pixel step and the transform's float error.
  const double h = p.snapPerAxis(g.view.width, g.view.height);
  const glm::dvec2* exact = &g.window[3 * t];
  q.configs.resize(64);
  for (int c = 0; c < 64; ++c) {  // each vertex at a corner of its square (c = 0: unmoved)
    std::array<glm::dvec2, 3> wv;
    for (int k = 0; k < 3; ++k) {
      const int corner = (c >> (2 * k)) & 3;
      wv[size_t(k)] = exact[k] + (c == 0 ? glm::dvec2(0.0)
                                         : glm::dvec2(corner & 1 ? h : -h, corner & 2 ? h : -h));
    }
    for (int k = 0; k < 4; ++k)
      q.configs[size_t(c)][size_t(k)] = shade(wv, x0 + (k & 1) + 0.5, y0 + (k >> 1) + 0.5);
  }
  if (!defined) return std::nullopt;
  return q;
}

}  // namespace envmap
