// OpenGL's fixed-function cube maps (the texgen-* methods) on the driver of this executable:
// NORMAL_MAP, REFLECTION_MAP and SPHERE_MAP pass the exact NEAREST lookup (the sphere map's
// oracle for SPHERE_MAP), widened only by TexgenPrecision,
// and the judge still catches what a broken texture coordinate generation would return: the
// position not reflected, the normal's opposite, a texel one off.
#include <gtest/gtest.h>

#include "case_builder.hpp"
#include "envmap/driver.hpp"
#include "judge.hpp"
#include "shared_drivers.hpp"

namespace envmap {
namespace {

using test::SharedDrivers;

class TexgenFaults : public testing::TestWithParam<Method> {};

TEST_P(TexgenFaults, PassesAndAPlantedFaultFails) {
  std::string reason;
  Driver* driver = SharedDrivers::get(ENVMAP_DRIVERS, reason);
  if (!driver) GTEST_SKIP() << "driver " << ENVMAP_DRIVERS << ": " << reason;
  const ProbeSetup setup{ProbeKind::Lookup, Stage::Fragment, 16, true, GetParam()};
  if (auto why = driver->unsupported(setup)) GTEST_SKIP() << *why;
  const CaseInputs in = joined(nearEdges(710000, 16, 2048), randomDirections(715000, 2048));
  const JudgeOptions opt = JudgeOptions::forDriver(driver->identity());
  driver->freshState();
  std::vector<glm::vec4> out(in.inputs.size());
  driver->run(setup, in.inputs, out);
  const CaseResult right = judgeCase(setup, in.inputs, out, opt);
  EXPECT_EQ(right.count(Verdict::Fail), 0u) << right.headline();
  EXPECT_EQ(right.count(Verdict::Undefined), 0u) << right.headline();

  // What a texgen without the reflection (or with the normal reversed) returns, judged
  // against what it should have: another face.
  std::vector<glm::vec4> unreflected = in.inputs;
  for (size_t k = 0; k < unreflected.size(); ++k)
    if (GetParam() == Method::TexgenNormalMap)
      unreflected[k] = -unreflected[k];
    else
      unreflected[k][int(k % 3)] = -unreflected[k][int(k % 3)];
  const CaseResult wrong = judgeCase(setup, unreflected, out, opt);
  EXPECT_GT(wrong.count(Verdict::Fail), unreflected.size() / 4) << wrong.headline();
  if (GetParam() != Method::TexgenSphereMap) {
    EXPECT_GT(wrong.failures[int(Failure::WrongFace)], unreflected.size() / 4) << wrong.headline();
  }

  // One texel one off (i, the readback's y, of the cube's and the sphere map's ids alike), at a
  // random sample: the widening is far below a texel.
  std::vector<glm::vec4> off = out;
  const size_t k = in.inputs.size() - 1;
  off[k].y += off[k].y >= 1.0f ? -1.0f : 1.0f;
  const CaseResult one = judgeCase(setup, in.inputs, off, opt);
  EXPECT_EQ(one.count(Verdict::Fail), right.count(Verdict::Fail) + 1) << one.headline();
}

INSTANTIATE_TEST_SUITE_P(Modes, TexgenFaults,
                         testing::Values(Method::TexgenNormalMap, Method::TexgenReflectionMap,
                                         Method::TexgenSphereMap),
                         [](const testing::TestParamInfo<Method>& i) {
                           std::string s(methodName(i.param));
                           for (char& c : s)
                             if (c == '-') c = '_';
                           return s;
                         });

}  // namespace
}  // namespace envmap
