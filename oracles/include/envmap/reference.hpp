// Layer 1 of the oracle: the literal GLSL formulas, templated on the arithmetic type.
// With T = double and float32 inputs this is the exact reference (double has 29 more bits than
// any operand, so products are exact and sums lose at most 2^-53 relative); with T = float it
// is what a naive float32 implementation computes in source order.
#pragma once

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace envmap {

template <typename T>
using Vec3 = glm::vec<3, T, glm::defaultp>;

// GLSL 4.60 §8.5: reflect(I, N) = I - 2 * dot(N, I) * N.
template <typename T>
Vec3<T> reflect(const Vec3<T>& I, const Vec3<T>& N) {
  return I - T(2) * glm::dot(N, I) * N;
}

template <typename T>
struct Refraction {
  Vec3<T> t;  // the refracted vector, or (0,0,0) under total internal reflection
  T k;        // 1 - eta^2 (1 - dot(N,I)^2); k < 0 is total internal reflection
  bool tir;   // k < 0: the result is the zero vector
};

// GLSL 4.60 §8.5: k = 1 - eta*eta*(1 - dot(N,I)*dot(N,I)); k < 0 gives genType(0), else
// eta*I - (eta*dot(N,I) + sqrt(k))*N. The formula as written, not the physics: for
// dot(N,I) > 0 the result is non-physical, and that is what a GPU must return.
template <typename T>
Refraction<T> refract(const Vec3<T>& I, const Vec3<T>& N, T eta) {
  const T d = glm::dot(N, I);
  const T k = T(1) - eta * eta * (T(1) - d * d);
  if (k < T(0)) return {Vec3<T>(T(0)), k, true};
  return {eta * I - (eta * d + std::sqrt(k)) * N, k, false};
}

inline Vec3<double> widen(const glm::vec3& v) {
  return Vec3<double>(v);
}

}  // namespace envmap
