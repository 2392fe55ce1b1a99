#include "map_content.hpp"

#include <cmath>

#include <array>
#include <numbers>

#include <glm/geometric.hpp>

#include "envmap/names.hpp"
#include "map_check.hpp"

namespace envmap {
namespace {

constexpr std::array<std::string_view, kMapContentCount> kNames = {"orientation", "sky", "studio"};

double radians(double degrees) {
  return degrees * std::numbers::pi / 180.0;
}

glm::vec3 sky(const glm::dvec3& d) {
  const glm::dvec3 n = glm::normalize(d);
  static const glm::dvec3 sun =
      glm::dvec3(std::cos(radians(35.0)) * std::sin(radians(-30.0)), std::sin(radians(35.0)),
                 std::cos(radians(35.0)) * std::cos(radians(-30.0)));
  if (glm::dot(n, sun) >= std::cos(radians(0.27))) return glm::vec3(2000.0f);
  if (n.y < 0.0) return {0.12f, 0.1f, 0.08f};
  const float h = float(std::sqrt(n.y));  // the blue deepens fast above the horizon
  return glm::mix(glm::vec3(0.55f, 0.7f, 0.9f), glm::vec3(0.1f, 0.25f, 0.65f), h);
}

// Where d meets the axis-aligned cube's face on `axis` at sign `sign`: the other two
// coordinates over |d[axis]|, or nothing when that face is not d's.
bool onWall(const glm::dvec3& d, int axis, double sign, double& a, double& b) {
  const glm::dvec3 m = glm::abs(d);
  if (d[axis] * sign <= 0.0 || m[axis] < m[(axis + 1) % 3] || m[axis] < m[(axis + 2) % 3])
    return false;
  a = d[(axis + 1) % 3] / m[axis], b = d[(axis + 2) % 3] / m[axis];
  return true;
}

glm::vec3 studio(const glm::dvec3& d) {
  double a = 0.0, b = 0.0;
  // Windows (y is the second coordinate on the x walls, the first on the z walls).
  if (onWall(d, 2, 1.0, a, b) && std::fabs(b) < 0.35 && a > -0.1 && a < 0.5)  // +Z: (x, y)
    return glm::vec3(25.0f);
  if (onWall(d, 0, -1.0, a, b) && a > 0.0 && a < 0.6 && b > -0.7 && b < -0.2)  // -X: (y, z)
    return glm::vec3(25.0f, 24.0f, 22.0f);
  if (onWall(d, 0, 1.0, a, b) && a > -0.2 && a < 0.3 && b > 0.3 && b < 0.8)  // +X: (y, z)
    return glm::vec3(22.0f, 24.0f, 25.0f);
  if (onWall(d, 1, 1.0, a, b) && std::fabs(a) < 0.25 && std::fabs(b) < 0.6)  // the ceiling
    return glm::vec3(60.0f);
  if (onWall(d, 1, -1.0, a, b)) {  // the floor: checks of a fifth of the wall
    const bool dark = (int(std::floor(5.0 * a)) + int(std::floor(5.0 * b))) & 1;
    return dark ? glm::vec3(0.03f) : glm::vec3(0.3f, 0.28f, 0.25f);
  }
  const glm::dvec3 n = glm::normalize(d);
  return glm::vec3(float(0.035 + 0.015 * n.y));  // walls, lighter toward the ceiling
}

}  // namespace

std::string_view contentName(MapContent c) {
  return kNames[int(c)];
}

std::optional<MapContent> contentFromName(std::string_view name) {
  return fromName<MapContent>(kNames, name);
}

std::vector<std::string> contentNames() {
  return {kNames.begin(), kNames.end()};
}

MapPaint mapContent(MapContent c) {
  switch (c) {
    case MapContent::Sky:
      return sky;
    case MapContent::Studio:
      return studio;
    case MapContent::Orientation:
      break;
  }
  return orientationColour;
}

}  // namespace envmap
