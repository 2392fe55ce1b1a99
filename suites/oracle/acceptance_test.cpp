// The acceptance balls of reflect() and refract() (oracles/vector_acceptance.hpp): every legal
// float32 evaluation lands inside, results beyond the bound are rejected, and the TIR edge
// accepts both outcomes but never NaN.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "envmap/float_bits.hpp"
#include "envmap/reference.hpp"
#include "envmap/vector_acceptance.hpp"

namespace envmap {
namespace {

TEST(FloatBits, UlpsAndSteps) {
  EXPECT_EQ(ulpF32(1.0), 0x1p-23);
  EXPECT_EQ(ulpF32(1.99), 0x1p-23);
  EXPECT_EQ(ulpF32(-0.75), 0x1p-24);
  EXPECT_EQ(ulpF32(1e-40), 0x1p-149);
  EXPECT_EQ(ulpF32(0.0), 0x1p-149);
  EXPECT_TRUE(std::isinf(ulpF32(INFINITY)));
  EXPECT_EQ(ulpDistance(1.0f, std::nextafter(1.0f, 2.0f)), 1u);
  EXPECT_EQ(ulpDistance(-0.0f, 0.0f), 0u);
  EXPECT_EQ(ulpDistance(-0x1p-149f, 0x1p-149f), 2u);
  EXPECT_EQ(stepUlps(-0.0f, 1), 0x1p-149f);
  EXPECT_EQ(stepUlps(1.0f, -1), std::nextafter(1.0f, 0.0f));
  EXPECT_EQ(stepUlps(3.0f, 1 << 30), INFINITY);
  EXPECT_TRUE(isDenormal(1e-40f));
  EXPECT_FALSE(isDenormal(0.0f));
}

using vec3 = glm::vec3;

// dot(N, I) as a GPU may evaluate it: fused into a chain, in another summation order.
float dotFusedChain(vec3 a, vec3 b) {
  return std::fma(a.z, b.z, std::fma(a.y, b.y, a.x * b.x));
}
float dotOtherOrder(vec3 a, vec3 b) {
  return (a.y * b.y + a.z * b.z) + a.x * b.x;
}

vec3 reflectFused(vec3 I, vec3 N) {
  const float d2 = 2.0f * dotFusedChain(N, I);
  return {std::fma(-d2, N.x, I.x), std::fma(-d2, N.y, I.y), std::fma(-d2, N.z, I.z)};
}
vec3 reflectReordered(vec3 I, vec3 N) {
  return I - N * (dotOtherOrder(N, I) * 2.0f);
}

vec3 refractFused(vec3 I, vec3 N, float eta) {
  const float d = dotFusedChain(N, I);
  const float k = std::fma(-(eta * eta), std::fma(-d, d, 1.0f), 1.0f);
  if (k < 0.0f) return vec3(0.0f);
  const float v = std::fma(eta, d, std::sqrt(k));
  return {std::fma(-v, N.x, eta * I.x), std::fma(-v, N.y, eta * I.y), std::fma(-v, N.z, eta * I.z)};
}
vec3 refractReordered(vec3 I, vec3 N, float eta) {
  const float d = dotOtherOrder(N, I);
  const float k = 1.0f - eta * (eta * (1.0f - d * d));
  if (k < 0.0f) return vec3(0.0f);
  return eta * I - (eta * d + std::sqrt(k)) * N;
}

struct RandomInputs {
  std::mt19937_64 rng{42};
  vec3 direction(double scale) {
    std::normal_distribution<double> g;
    glm::dvec3 v(g(rng), g(rng), g(rng));
    return vec3(v / glm::length(v) * scale);
  }
  double scale() { return std::pow(10.0, std::uniform_real_distribution<double>(-3, 3)(rng)); }
  float eta() { return float(std::uniform_real_distribution<double>(0.25, 4.0)(rng)); }
};

bool passesStrict(Verdict v) {
  return v == Verdict::Exact || v == Verdict::Allowed;
}

TEST(ReflectAcceptance, EveryLegalFloatEvaluationIsInside) {
  RandomInputs in;
  int exact = 0, allowed = 0;
  for (int n = 0; n < 100000; ++n) {
    const vec3 I = in.direction(n % 2 ? in.scale() : 1.0),
               N = in.direction(n % 3 ? 1.0 : in.scale());
    for (const vec3& got : {reflect(I, N), reflectFused(I, N), reflectReordered(I, N)}) {
      const VectorVerdict v = judgeReflect(I, N, got);
      ASSERT_TRUE(passesStrict(v.verdict))
          << "I=" << I.x << "," << I.y << "," << I.z << " N=" << N.x << "," << N.y << "," << N.z;
      for (double u : v.boundUnits) ASSERT_LE(u, 1.0);
      exact += v.verdict == Verdict::Exact;
      allowed += v.verdict == Verdict::Allowed;
    }
  }
  // Both classes occur: the sample is not one where every evaluation rounds the same way.
  EXPECT_GT(exact, 30000);
  EXPECT_GT(allowed, 30000);
}

TEST(RefractAcceptance, EveryLegalFloatEvaluationIsInside) {
  RandomInputs in;
  int tir = 0;
  for (int n = 0; n < 100000; ++n) {
    const vec3 I = in.direction(n % 2 ? in.scale() : 1.0), N = in.direction(1.0);
    const float eta = in.eta();
    for (const vec3& got :
         {refract(I, N, eta).t, refractFused(I, N, eta), refractReordered(I, N, eta)}) {
      const VectorVerdict v = judgeRefract(I, N, eta, got);
      ASSERT_TRUE(passesStrict(v.verdict))
          << "I=" << I.x << "," << I.y << "," << I.z << " N=" << N.x << "," << N.y << "," << N.z
          << " eta=" << eta;
    }
    tir += refract(I, N, eta).tir;
  }
  EXPECT_GT(tir, 1000);  // the sample reaches total internal reflection often
}

// A result just beyond the spec ball, component by component, is rejected; just inside is not.
TEST(ReflectAcceptance, PerturbedBeyondTheBoundFails) {
  RandomInputs in;
  for (int n = 0; n < 2000; ++n) {
    const vec3 I = in.direction(1.0), N = in.direction(1.0);
    const BallVec spec = reflectBounds(I, N, ArithmeticPrecision::spec());
    const vec3 good = reflect(I, N);
    for (int c = 0; c < 3; ++c) {
      vec3 got = good;
      float edge = float(spec[c].hi());
      if (edge > spec[c].hi()) edge = stepUlps(edge, -1);  // largest float inside
      got[c] = edge;
      EXPECT_NE(judgeReflect(I, N, got).verdict, Verdict::Fail);
      got[c] = stepUlps(edge, 3);  // three ULPs beyond
      const VectorVerdict v = judgeReflect(I, N, got);
      EXPECT_EQ(v.verdict, Verdict::Fail);
      EXPECT_GT(v.boundUnits[c], 1.0);
    }
  }
}

TEST(RefractAcceptance, PerturbedBeyondTheBoundFails) {
  RandomInputs in;
  for (int n = 0; n < 2000; ++n) {
    const vec3 I = in.direction(1.0), N = in.direction(1.0);
    const float eta = in.eta();
    const RefractBounds spec = refractBounds(I, N, eta, ArithmeticPrecision::spec());
    if (spec.zeroAllowed) continue;
    vec3 got = refract(I, N, eta).t;
    got.y = stepUlps(float(spec.t[1].lo()), -3);
    EXPECT_EQ(judgeRefract(I, N, eta, got).verdict, Verdict::Fail);
    EXPECT_EQ(judgeRefract(I, N, eta, vec3(0.0f)).verdict, Verdict::Fail);
  }
}

// At the critical angle the driver's k can land on either side of zero.
TEST(RefractAcceptance, CriticalAngleAcceptsBothOutcomesButNeverNaN) {
  const vec3 N(0.0f, 1.0f, 0.0f);
  const float eta = 1.5f;
  auto incident = [](float x) { return vec3(x, -std::sqrt(1.0f - x * x), 0.0f); };
  float x = 1.0f / eta;
  RefractBounds b = refractBounds(incident(x), N, eta, ArithmeticPrecision::spec());
  for (int step = 0; !(b.zeroAllowed && b.refractedAllowed) && step < 64; ++step) {
    x = stepUlps(x, b.k.c > 0 ? 1 : -1);
    b = refractBounds(incident(x), N, eta, ArithmeticPrecision::spec());
  }
  ASSERT_TRUE(b.zeroAllowed && b.refractedAllowed) << "no float input with k's ball around 0";
  const vec3 I = incident(x);
  const float d = glm::dot(N, I);
  const vec3 grazing = eta * I - (eta * d) * N;  // sqrt(k) = 0: the refracted side
  EXPECT_NE(judgeRefract(I, N, eta, vec3(0.0f)).verdict, Verdict::Fail);
  EXPECT_NE(judgeRefract(I, N, eta, grazing).verdict, Verdict::Fail);
  const VectorVerdict nan = judgeRefract(I, N, eta, vec3(NAN, 0.0f, 0.0f));
  EXPECT_EQ(nan.verdict, Verdict::Fail);
  EXPECT_TRUE(nan.nan);

  // Well past the critical angle k is surely negative: only the exact zero vector.
  const vec3 far = incident(stepUlps(x, 100000));
  ASSERT_LT(refractBounds(far, N, eta, ArithmeticPrecision::spec()).k.hi(), 0.0);
  EXPECT_EQ(judgeRefract(far, N, eta, vec3(0.0f)).verdict, Verdict::Exact);
  EXPECT_EQ(judgeRefract(far, N, eta, eta * far - (eta * glm::dot(N, far)) * N).verdict,
            Verdict::Fail);
}

TEST(VectorAcceptance, UndefinedInputsAreNotJudged) {
  const vec3 N(0.0f, 1.0f, 0.0f);
  EXPECT_EQ(judgeReflect(vec3(NAN, 0, 0), N, vec3(0.0f)).verdict, Verdict::Undefined);
  EXPECT_EQ(judgeRefract(vec3(1, 0, 0), N, INFINITY, vec3(0.0f)).verdict, Verdict::Undefined);
}

// Flushing a denormal input or result to zero is allowed; keeping it is too.
TEST(VectorAcceptance, DenormalsMayFlush) {
  const vec3 I(1e-40f, -1.0f, 0.0f), N(0.0f, 1.0f, 0.0f);
  EXPECT_EQ(judgeReflect(I, N, vec3(1e-40f, 1.0f, 0.0f)).verdict, Verdict::Exact);
  EXPECT_EQ(judgeReflect(I, N, vec3(0.0f, 1.0f, 0.0f)).verdict, Verdict::Allowed);
}

}  // namespace
}  // namespace envmap
