// The exact references of reflect() and refract() (oracles/reference.hpp) and the material
// presets (oracles/materials.hpp).
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "envmap/materials.hpp"
#include "envmap/reference.hpp"

namespace envmap {
namespace {

using dvec3 = Vec3<double>;

// These tests check identities of the double reference itself; each evaluation rounds a few
// times at 2^-53, so identities hold to a small multiple of double epsilon.
constexpr double kDoubleSlack = 128 * 0x1p-52;

dvec3 randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return glm::normalize(dvec3(g(rng), g(rng), g(rng)));
}

TEST(Reflect, PreservesLengthAndMirrorsTheNormalComponent) {
  std::mt19937_64 rng(1);
  for (int n = 0; n < 10000; ++n) {
    const dvec3 I = randomUnit(rng) * 3.0, N = randomUnit(rng);
    const dvec3 R = reflect(I, N);
    EXPECT_NEAR(glm::length(R), glm::length(I), kDoubleSlack);
    EXPECT_NEAR(glm::dot(R, N), -glm::dot(I, N), kDoubleSlack);
    const dvec3 back = reflect(R, N);
    EXPECT_NEAR(glm::length(back - I), 0.0, kDoubleSlack);
  }
}

TEST(Reflect, MatchesGlm) {
  std::mt19937_64 rng(2);
  for (int n = 0; n < 10000; ++n) {
    const dvec3 I = randomUnit(rng), N = randomUnit(rng);
    EXPECT_NEAR(glm::length(reflect(I, N) - glm::reflect(I, N)), 0.0, kDoubleSlack);
  }
}

// Snell's law n1 sin(ti) = n2 sin(tt) for every ordered pair of presets, at angles short of
// the critical one, with eta = n1 / n2 as refract() takes it.
TEST(Refract, SnellsLawForEveryPresetPair) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const dvec3 N(0.0, 1.0, 0.0);
  for (const Material& from : materials())
    for (const Material& to : materials()) {
      const double e = eta(from, to);
      const double maxSin = std::min(1.0, 1.0 / e);  // critical angle when e > 1
      for (int n = 0; n < 200; ++n) {
        const double sinI = maxSin * unit(rng) * 0.999;
        const double phi = 6.283185307179586 * unit(rng);
        const dvec3 I(sinI * std::cos(phi), -std::sqrt(1.0 - sinI * sinI), sinI * std::sin(phi));
        const Refraction<double> T = refract(I, N, e);
        ASSERT_FALSE(T.tir) << from.name << " -> " << to.name;
        EXPECT_NEAR(glm::length(T.t), 1.0, kDoubleSlack);
        const double sinT = glm::length(glm::cross(T.t, N)) / glm::length(T.t);
        EXPECT_NEAR(from.ior() * sinI, to.ior() * sinT, kDoubleSlack)
            << from.name << " -> " << to.name;
        EXPECT_LT(glm::dot(T.t, N), 0.0);  // transmitted through the surface
      }
    }
}

TEST(Refract, TotalInternalReflectionBeyondTheCriticalAngleOnly) {
  const dvec3 N(0.0, 1.0, 0.0);
  for (const Material& from : materials())
    for (const Material& to : materials()) {
      const double e = eta(from, to);
      if (e <= 1.0) continue;  // TIR exists only from the denser medium
      const double critical = std::asin(1.0 / e);
      for (double f : {0.9, 0.999, 1.001, 1.1}) {
        const double th = std::min(critical * f, 1.5707963);
        const dvec3 I(std::sin(th), -std::cos(th), 0.0);
        const Refraction<double> T = refract(I, N, e);
        EXPECT_EQ(T.tir, f > 1.0) << from.name << " -> " << to.name << " at " << f;
        if (T.tir) {
          EXPECT_EQ(T.t, dvec3(0.0));
        }
      }
    }
}

TEST(Refract, EtaOnePassesStraightThrough) {
  std::mt19937_64 rng(4);
  for (int n = 0; n < 1000; ++n) {
    const dvec3 N = randomUnit(rng);
    dvec3 I = randomUnit(rng);
    if (glm::dot(N, I) > 0.0) I = -I;  // incident: facing the surface
    const Refraction<double> T = refract(I, N, 1.0);
    EXPECT_NEAR(glm::length(T.t - I), 0.0, kDoubleSlack);
  }
}

// GLM's vec3 refract (not its scalar one, which returns NaN for k < 0).
TEST(Refract, MatchesGlmVectorRefract) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> etas(0.25, 4.0);
  for (int n = 0; n < 10000; ++n) {
    const dvec3 I = randomUnit(rng), N = randomUnit(rng);
    const double e = etas(rng);
    EXPECT_NEAR(glm::length(refract(I, N, e).t - glm::refract(I, N, e)), 0.0, kDoubleSlack);
  }
}

TEST(Materials, SeedTable) {
  EXPECT_NEAR(materialByName("diamond")->ior(), 1.0 / 0.4133, kDoubleSlack);
  EXPECT_NEAR(materialByName("water")->ior(), 1.33, 0.001);
  EXPECT_NEAR(eta(*materialByName("air"), *materialByName("glass-high")), 0.59 / 0.9997,
              kDoubleSlack);
  EXPECT_FALSE(materialByName("unobtainium"));
  EXPECT_EQ(materials().size(), 7u);
}

}  // namespace
}  // namespace envmap
