// The seed's scene on the driver(s) of this executable: per-fragment shading of a finely
// tessellated sphere passes with a small error; coarse per-vertex shading passes too (it is the
// method's error, not the driver's) and shows that error where interpolation puts it: inside
// the triangles, not at their vertices.
#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "envmap/driver.hpp"
#include "envmap/parameterization.hpp"
#include "scenes.hpp"
#include "shared_drivers.hpp"

namespace envmap {
namespace {

using test::SharedDrivers;

class SceneDriverTest : public testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    std::string reason;
    driver_ = SharedDrivers::get(GetParam(), reason);
    if (!driver_) GTEST_SKIP() << "driver " << GetParam() << ": " << reason;
    opt_ = JudgeOptions::forDriver(driver_->identity());
  }
  std::optional<std::string> unsupported(const SceneSetup& s) {
    SceneDraw d;
    d.lookup = lookupOf(s), d.width = s.view.width, d.height = s.view.height;
    return driver_->unsupportedScene(d);
  }
  SceneResult run(const SceneSetup& s) {
    const SceneResult r = runScene(*driver_, s, opt_, 1);
    if (r.status == Status::Skipped) ADD_FAILURE() << r.reason;
    return r;
  }
  Driver* driver_ = nullptr;
  JudgeOptions opt_;
};

TEST_P(SceneDriverTest, FineSpherePerFragmentPasses) {
  SceneSetup s;
  s.level = 4, s.perVertex = false, s.mapSize = 256, s.view.width = s.view.height = 96;
  if (auto why = unsupported(s)) GTEST_SKIP() << *why;
  const SceneResult r = run(s);
  EXPECT_EQ(r.status, Status::Pass) << r.headline() << "\n" << (r.worst.empty() ? "" : r.worst[0]);
  EXPECT_GT(r.pixels, 4000u);
  EXPECT_LT(r.shadingDegrees.p50, 0.5) << r.headline();
}

TEST_P(SceneDriverTest, CoarsePerVertexErrsInsideTrianglesNotAtVertices) {
  SceneSetup s;
  s.level = 1, s.perVertex = true, s.view.width = s.view.height = 96;
  if (auto why = unsupported(s)) GTEST_SKIP() << *why;
  const SceneResult r = run(s);
  EXPECT_EQ(r.status, Status::Pass) << r.headline() << "\n" << (r.worst.empty() ? "" : r.worst[0]);
  // The frame itself, pixel by pixel: the driver's vector against the exact surface's.
  const SceneGeometry g = geometryOf(s);
  std::vector<glm::vec4> vertices, px(size_t(96) * 96 * 2);
  driver_->renderScene(sceneDraw(s, g, vertices), px);
  const std::vector<PixelCover> cover = coverFrame(g, RasterPrecision{});
  double nearSum = 0, insideSum = 0;
  int nearN = 0, insideN = 0;
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) {
      const size_t p = size_t(y) * 96 + x;
      if (!cover[p].certain || px[2 * p].w == 0.0f) continue;
      const auto hit = exactSurface(g, x + 0.5, y + 0.5, *shadingOf(s));
      if (!hit) continue;
      const glm::dvec3 b = perspectiveBarycentrics(g, cover[p].tris[0], x + 0.5, y + 0.5);
      const double err = degreesBetween(hit->direction, glm::dvec3(glm::vec3(px[2 * p])));
      if (std::max({b.x, b.y, b.z}) > 0.9) nearSum += err, ++nearN;
      if (std::min({b.x, b.y, b.z}) > 0.25) insideSum += err, ++insideN;
    }
  ASSERT_GT(nearN, 20);
  ASSERT_GT(insideN, 100);
  const double nearMean = nearSum / nearN, insideMean = insideSum / insideN;
  EXPECT_GT(insideMean, 5.0);
  EXPECT_GT(insideMean, 3.0 * nearMean) << "near vertices " << nearMean << " deg";
  EXPECT_GT(r.shadingDegrees.p50, 5.0) << r.headline();
}

TEST_P(SceneDriverTest, SeedCubeAndRefractionPass) {
  for (const char* material : {"mirror", "glass-high", "bubble-in-water"})
    for (SceneObject object : {SceneObject::Cube, SceneObject::Sphere}) {
      SceneSetup s;
      s.object = object, s.level = 2, s.material = material, s.seedMap = true;
      s.view.width = s.view.height = 64;
      if (auto why = unsupported(s)) GTEST_SKIP() << *why;
      const SceneResult r = run(s);
      EXPECT_EQ(r.status, Status::Pass) << r.label << ": " << r.headline();
      if (std::string(material) == "bubble-in-water" && object == SceneObject::Sphere) {
        EXPECT_GT(r.tirPixels, 0u) << "past the critical angle near the outline";
      }
    }
}

// A full chain, trilinear, the level from each quad's derivatives: within the spec at every
// pixel (the level judged at all but a few), and its viewer's error LINEAR's at the same size
// (the blend is centred on the same coordinate; what the chain changes is the footprint).
TEST_P(SceneDriverTest, TrilinearChainConformsAtTheLevelsItsQuadsAllow) {
  for (bool perVertex : {true, false}) {
    SceneSetup s;
    s.level = 4, s.perVertex = perVertex, s.mapSize = 64, s.format = TexelFormat::Rgba32f;
    s.linear = s.mipmapped = true, s.view.width = s.view.height = 96;
    if (auto why = unsupported(s)) GTEST_SKIP() << *why;
    const SceneResult r = run(s);
    EXPECT_FALSE(failsRun(r.status)) << r.label << ": " << r.headline() << "\n"
                                     << (r.worst.empty() ? "" : r.worst[0]);
    EXPECT_GT(r.pixels, 4000u);
    EXPECT_LT(r.freeLevels, r.pixels / 20) << r.headline();
    SceneSetup single = s;
    single.mipmapped = false;
    const SceneResult l = run(single);
    EXPECT_NEAR(r.degrees.p99, l.degrees.p99, 0.1 * l.degrees.p99) << r.label;
  }
}

INSTANTIATE_TEST_SUITE_P(Scene, SceneDriverTest, testing::Values(ENVMAP_DRIVERS),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

}  // namespace
}  // namespace envmap
