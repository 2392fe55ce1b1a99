#include "scene_viewer.hpp"

#include <algorithm>
#include <cmath>

#include "envmap/linear.hpp"

namespace envmap {
namespace {

// The texel-id scale of a readback: ids are u n - 1/2 for the footprint's centre u on a face
// of n texels; a chain's blend of levels d_hi and d_hi + 1 at the same u is
// (1 - delta)(u n_hi - 1/2) + delta (u n_lo - 1/2), so its n is (1 - delta) n_hi + delta n_lo.
double idScale(const SceneSetup& s, const glm::vec4& id) {
  if (!s.mipmapped) return s.mapSize;
  const double d = std::clamp(double(id.w), 0.0, double(fullChain(s.mapSize) - 1));
  const int hi = int(std::floor(d));
  const double delta = d - hi;
  const double nHi = std::max(1, s.mapSize >> hi), nLo = std::max(1, s.mapSize >> (hi + 1));
  return delta > 0.0 ? (1.0 - delta) * nHi + delta * nLo : nHi;
}

}  // namespace

std::array<uint8_t, 3> environmentColour(Face f, double s, double t) {
  static constexpr uint8_t kBase[kFaceCount][3] = {{220, 60, 50},  {60, 190, 80},  {70, 110, 230},
                                                   {60, 200, 210}, {210, 80, 200}, {230, 210, 60}};
  const int cs = std::clamp(int(s * 8.0), 0, 7), ct = std::clamp(int(t * 8.0), 0, 7);
  const double k = (cs + ct) % 2 ? 1.0 : 0.55;
  const auto& b = kBase[int(f)];
  return {uint8_t(b[0] * k), uint8_t(b[1] * k), uint8_t(b[2] * k)};
}

std::array<uint8_t, 3> heatColour(double texels, bool fail) {
  if (fail) return {255, 0, 255};
  if (std::isnan(texels)) return {90, 90, 90};
  if (texels >= 1e6) return {255, 255, 255};
  const double t = std::clamp(texels / 2.0, 0.0, 1.0);
  return {uint8_t(255 * std::min(1.0, 2.0 * t)),
          uint8_t(255 * std::min(1.0, 2.0 - 2.0 * t) * 0.8 + 40), 30};
}

std::array<uint8_t, 3> returnedColour(const SceneSetup& s, const glm::vec4& t) {
  if (s.seedMap)
    return {uint8_t(std::lround(std::clamp(t.x, 0.0f, 1.0f) * 255)),
            uint8_t(std::lround(std::clamp(t.y, 0.0f, 1.0f) * 255)),
            uint8_t(std::lround(std::clamp(t.z, 0.0f, 1.0f) * 255))};
  const glm::vec4 id = canonicalTexel(t, s.linear ? TexelFormat::Rgba32f : s.format);
  if (!std::isfinite(id.x) || !std::isfinite(id.y) || !std::isfinite(id.z) || !std::isfinite(id.w))
    return {0, 0, 0};
  const int f = std::clamp(int(std::lround(id.x)), 0, kFaceCount - 1);
  const double n = idScale(s, id);
  return environmentColour(Face(f), (id.y + 0.5) / n, (id.z + 0.5) / n);
}

std::array<uint8_t, 3> exactColour(const SceneSetup& s, const glm::dvec3& d) {
  if (d == glm::dvec3(0.0)) return {0, 0, 0};
  const glm::vec3 r(d);
  const Face f = selectFace(r);
  if (s.seedMap) {
    const glm::vec4 c = encodeTexel(ProbeKind::Faces, {f, 0, 0}, 1);
    return {uint8_t(c.x * 255), uint8_t(c.y * 255), uint8_t(c.z * 255)};
  }
  const FaceCoord st = faceCoord(r, f);
  return environmentColour(f, st.s, st.t);
}

double footprintDegrees(const SceneSetup& s, const glm::dvec3& exact, const glm::vec3& got,
                        const glm::vec4& b, bool lookupFailed) {
  const Face f = selectFace(got);
  const FaceCoord st = faceCoord(got, f);
  auto onFace = [&](double n) {
    const double u = st.s * n, v = st.t * n;
    return u >= 0.5 && u <= n - 0.5 && v >= 0.5 && v <= n - 0.5;
  };
  bool inside = onFace(s.mapSize);
  if (s.mipmapped && std::isfinite(b.w)) {
    const double d = std::clamp(double(b.w), 0.0, double(fullChain(s.mapSize) - 1));
    const int hi = int(std::floor(d));
    inside = onFace(std::max(1, s.mapSize >> hi)) &&
             (d == hi || onFace(std::max(1, s.mapSize >> (hi + 1))));
  }
  if (!inside) return lookupFailed ? NAN : degreesBetween(exact, glm::dvec3(got));
  const bool level =
      s.mipmapped ? std::isfinite(b.w) && b.w >= 0.0f && b.w <= float(fullChain(s.mapSize) - 1)
                  : std::fabs(b.w - 1.0f) < 1e-3f;
  if (!(std::fabs(b.x - float(int(f))) < 1e-3f) || !level || !std::isfinite(b.y) ||
      !std::isfinite(b.z))
    return 180.0;
  const double n = idScale(s, b);
  return degreesBetween(exact, directionOnFace(f, 2.0 * (double(b.y) + 0.5) / n - 1.0,
                                               2.0 * (double(b.z) + 0.5) / n - 1.0));
}

}  // namespace envmap
