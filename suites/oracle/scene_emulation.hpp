// The seed's shaders in float32, for the scene's oracle tests (scene_test.cpp,
// scene_mip_test.cpp): what a conformant driver could compute, written apart from the oracle.
#pragma once

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include "envmap/scene.hpp"

namespace envmap::test {

// The seed's shaders in float32, as a conformant driver could run them: the vertex shader at
// the three vertices, then the interpolation at weights rounded to float.
inline glm::vec3 emulate(const SceneGeometry& g, uint32_t t, double x, double y,
                         const SceneShading& s) {
  const glm::dvec3 bd = perspectiveBarycentrics(g, t, x, y);
  const glm::vec3 b(bd);
  const glm::mat4& mv = g.camera.modelView;
  glm::vec3 eye[3], nn[3], out[3];
  for (int k = 0; k < 3; ++k) {
    eye[k] = glm::vec3(mv * glm::vec4(g.front.positions[3 * t + k], 1.0f));
    nn[k] = glm::vec3(mv * glm::vec4(g.front.normals[3 * t + k], 0.0f));
    const glm::vec3 I = glm::normalize(eye[k]), N = glm::normalize(nn[k]);
    out[k] = s.refract ? glm::refract(I, N, s.eta) : glm::reflect(I, N);
  }
  if (s.perVertex) return b.x * out[0] + b.y * out[1] + b.z * out[2];
  const glm::vec3 I = glm::normalize(b.x * eye[0] + b.y * eye[1] + b.z * eye[2]);
  const glm::vec3 N = glm::normalize(b.x * nn[0] + b.y * nn[1] + b.z * nn[2]);
  return s.refract ? glm::refract(I, N, s.eta) : glm::reflect(I, N);
}

}  // namespace envmap::test
