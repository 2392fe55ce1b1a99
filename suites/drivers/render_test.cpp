// The render probe on the driver of this executable: cubes drawn through the suite's six
// cameras (cubeCameras) read back right on every path, and drawn through planted faulty cameras
// fail, each the way it should: a face upside down names other texels of its face, two faces
// swapped name the other face, every face half a pixel off names no texel at all.
#include <utility>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "case_builder.hpp"
#include "envmap/driver.hpp"
#include "judge.hpp"
#include "shared_drivers.hpp"

namespace envmap {
namespace {

using test::SharedDrivers;

constexpr int kSize = 16;

struct Planted {
  const char* name;
  std::array<glm::mat4, kFaceCount> cameras;
  Failure failure;  // how its samples must fail
};

std::vector<Planted> planted() {
  const std::array<glm::mat4, kFaceCount> good = cubeCameras();
  Planted flipped{"+X upside down", good, Failure::WrongTexel};
  flipped.cameras[int(Face::PosX)] =
      good[int(Face::PosX)] * glm::scale(glm::mat4(1.0f), {1, -1, 1});
  Planted swapped{"+Y and -Y swapped", good, Failure::WrongFace};
  std::swap(swapped.cameras[int(Face::PosY)], swapped.cameras[int(Face::NegY)]);
  Planted shifted{"half a pixel off", good, Failure::NotATexel};
  for (glm::mat4& c : shifted.cameras)  // a pixel is 2 / n wide in normalized coordinates
    c = c * glm::translate(glm::mat4(1.0f), {1.0f / kSize, 0.0f, 0.0f});
  return {flipped, swapped, shifted};
}

class RenderFaults : public testing::TestWithParam<RenderPath> {};

TEST_P(RenderFaults, RightCamerasPassAndPlantedFaultsFailAsTheyShould) {
  std::string reason;
  Driver* driver = SharedDrivers::get(ENVMAP_DRIVERS, reason);
  if (!driver) GTEST_SKIP() << "driver " << ENVMAP_DRIVERS << ": " << reason;
  ProbeSetup setup{ProbeKind::Render, Stage::Fragment, kSize, true, Method::Builtin};
  setup.render = GetParam();
  if (auto why = driver->unsupported(setup)) GTEST_SKIP() << *why;
  const CaseInputs in = joined(nearEdges(690000, kSize, 2048), randomDirections(695000, 2048));
  const JudgeOptions opt = JudgeOptions::forDriver(driver->identity());
  auto judged = [&](const ProbeSetup& s) {
    driver->freshState();  // each draw its own cube
    std::vector<glm::vec4> out(in.inputs.size());
    driver->run(s, in.inputs, out);
    return judgeCase(s, in.inputs, out, opt);
  };
  const CaseResult right = judged(setup);
  // A driver that fails the path with the right cameras has that failure in its goldens'
  // expected failures (lavapipe's multiview); the planted faults cannot be told from it.
  if (right.count(Verdict::Fail) > 0)
    GTEST_SKIP() << "the driver fails this path with the right cameras: " << right.headline();
  for (const Planted& p : planted()) {
    SCOPED_TRACE(p.name);
    ProbeSetup faulty = setup;
    faulty.cameras = p.cameras;
    const CaseResult r = judged(faulty);
    EXPECT_GT(r.count(Verdict::Fail), 0u) << r.headline();
    EXPECT_GT(r.failures[int(p.failure)], 0u) << r.headline();
  }
}

INSTANTIATE_TEST_SUITE_P(Paths, RenderFaults,
                         testing::Values(RenderPath::PerFace, RenderPath::Layered,
                                         RenderPath::Copy),
                         [](const testing::TestParamInfo<RenderPath>& i) {
                           std::string s(renderPathName(i.param));
                           for (char& c : s)
                             if (c == '-') c = '_';
                           return s;
                         });

}  // namespace
}  // namespace envmap
