// Position dependence is legal, not a failure (GLSL 4.60 §4.8), unless the shader declares the
// computation `precise` (§4.8.2). A driver double plants it: reflect() computed in float32, and
// at every fourth position of a batch in double, rounded once at the end (as a SIMD lane that
// fuses its operations would): both inside the spec, different bits for the same input. It
// stands in for no real driver and is never reported as one.
#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "cases.hpp"
#include "generators.hpp"
#include "results.hpp"

namespace envmap {
namespace {

class PlantedVariance final : public Driver {
 public:
  explicit PlantedVariance(bool planted) : planted_(planted) {
    caps_.maxCubeSize = caps_.max2dSize = 1 << 14;  // reflect only: no image is made
    id_ = {"planted-variance", "none", "a test double", "0", 0};
  }

 protected:
  void prepare(const ProbeSetup&, uint32_t) override {}
  void runChunk(const ProbeSetup&, uint32_t n, std::span<const glm::vec4> in,
                std::span<glm::vec4> out, DriverTimings&) override {
    for (uint32_t s = 0; s < n; ++s) {
      const glm::vec3 i(in[2 * s]), normal(in[2 * s + 1]);
      glm::vec3 r = i - 2.0f * glm::dot(normal, i) * normal;
      if (planted_ && s % 4 == 1) {  // this lane rounds once, at the end (as with fused ops)
        const glm::dvec3 di(i), dn(normal);
        r = glm::vec3(di - 2.0 * glm::dot(dn, di) * dn);
      }
      out[s] = glm::vec4(r, 0.0f);
    }
  }
  void releaseCaseState() override {}
  void drawScene(const SceneDraw&, std::span<const glm::vec4>, std::span<glm::vec4>,
                 DriverTimings&) override {
    throw DriverError("no scene");
  }

 private:
  bool planted_;
};

// Reflect inputs, each pair twice: once in the first half, once in the second at a position
// that differs by 1 modulo 4.
CaseSpec twice(Method method) {
  CaseSpec c;
  c.name = "reflect/planted-variance";
  c.setup = {ProbeKind::Reflect, Stage::Compute, 64, true, method};
  c.inputs = [] {
    CaseInputs ci;
    ci.inputs = randomInputs(ProbeKind::Reflect, 1000, 77);
    ci.inputs.insert(ci.inputs.end(),
                     {glm::vec4(0.0f, 0.0f, -1.0f, 0.0f), glm::vec4(0.0f, 0.0f, 1.0f, 0.0f)});
    const std::vector<glm::vec4> first(ci.inputs.begin(), ci.inputs.begin() + 2000);
    ci.inputs.insert(ci.inputs.end(), first.begin(), first.end());
    return ci;
  };
  return c;
}

CaseResult judged(bool planted, Method method) {
  PlantedVariance driver(planted);
  return runCase(driver, twice(method), Stage::Compute, JudgeOptions::forDriver(driver.identity()));
}

TEST(PositionDependence, IsAQualityWarningWithItsEvidenceAndPasses) {
  const CaseResult clean = judged(false, Method::Builtin);
  EXPECT_EQ(clean.positionDependent, 0u);
  EXPECT_EQ(report::statusOf(clean), Status::Pass);
  const CaseResult r = judged(true, Method::Builtin);
  EXPECT_EQ(r.count(Verdict::Fail), 0u) << r.report();
  EXPECT_EQ(r.nondeterministic, 0u);
  EXPECT_GT(r.positionDependent, 0u);
  EXPECT_EQ(report::statusOf(r), Status::QualityWarning);
  EXPECT_FALSE(failsRun(report::statusOf(r)));
  // The evidence: the input, both results and both positions.
  bool evidence = false;
  for (const std::string& note : r.notes)
    evidence = evidence || (note.find(" at position ") != std::string::npos &&
                            note.find("input (") != std::string::npos);
  EXPECT_TRUE(evidence) << r.report();
}

TEST(PositionDependence, FailsWhereTheShaderDeclaresItPrecise) {
  EXPECT_EQ(report::statusOf(judged(false, Method::ExplicitPrecise)), Status::Pass);
  const CaseResult r = judged(true, Method::ExplicitPrecise);
  EXPECT_GT(r.positionDependent, 0u);
  EXPECT_EQ(report::statusOf(r), Status::PositionDependent);
  EXPECT_TRUE(failsRun(report::statusOf(r)));
}

}  // namespace
}  // namespace envmap
