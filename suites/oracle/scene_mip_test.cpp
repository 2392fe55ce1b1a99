// A mipmapped scene's levels against drivers emulated apart from the oracle: each quad's
// values in float32 (scene_emulation.hpp) with the triangle's vertices snapped anywhere within
// a sub-pixel step, lambda computed here from the quad's differences as the spec states it;
// and the frame judge refusing frames read at the wrong level.
#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <tuple>

#include <fmt/format.h>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "envmap/linear.hpp"
#include "envmap/lod.hpp"
#include "envmap/scene.hpp"
#include "scene_emulation.hpp"
#include "scenes.hpp"

namespace envmap {
namespace {

using test::emulate;

constexpr int kMap = 64;

// lambda of a quad's float32 differences at P (GL 4.6 §8.14.1: rho the lengths of the face
// derivatives, scaled by the base level), as d' on a chain of `top` + 1 levels.
double levelOf(const glm::vec3& P, const glm::vec3& dx, const glm::vec3& dy, int size, int top) {
  const DerivativeLengths len = derivativeLengths(faceDerivatives(P, dx, dy, selectFace(P)));
  return std::clamp(std::log2(std::max(len.x, len.y) * size), 0.0, double(top));
}

TEST(SceneLevels, QuadWindowsHoldWhatSnappedFloat32DriversCompute) {
  const RasterPrecision raster;
  const MipSampler chain{kMap, 0, fullChain(kMap) - 1, -1000.0, 1000.0, true, 0.0};
  const double h = std::ldexp(1.0, -(raster.subPixelBits + 1));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-h, h);
  for (int level : {3, 5})
    for (const float eta : {1.0f, 0.66f})
      for (bool perVertex : {true, false}) {
        SceneView view;
        view.width = view.height = 64;
        const SceneGeometry g = sceneGeometry(SceneObject::Sphere, octasphere(level), view);
        const std::vector<PixelCover> cover = coverFrame(g, raster);
        const SceneShading s{perVertex, eta != 1.0f, eta};
        const Tiers<ArithmeticPrecision> a;
        const std::vector<VertexStage> spec = vertexStages(g, s, a.spec),
                                       strict = vertexStages(g, s, a.strict);
        int judged = 0, free = 0, refused = 0, unclamped = 0;
        SceneGeometry moved = g;  // triangle t's vertices moved for a trial, then put back
        std::map<std::tuple<int, int, uint32_t>, std::pair<std::optional<QuadShading>, QuadLevels>>
            quads;  // a quad's four pixels share its windows
        for (int y = 0; y < 64; ++y)
          for (int x = 0; x < 64; ++x) {
            const PixelCover& pc = cover[size_t(y) * 64 + x];
            if (!pc.certain) continue;
            const uint32_t t = pc.tris[0];
            const int x0 = x & ~1, y0 = y & ~1, own = (x - x0) + 2 * (y - y0);
            auto [it, added] = quads.try_emplace({x0, y0, t});
            auto& [q, l] = it->second;
            if (added) {
              q = quadShading(g, spec[t], strict[t], t, x0, y0, s, a, raster);
              if (q) l = acceptQuadMip(*q, chain, Tiers<LodPrecision>{});
            }
            if (!l.defined) {
              ++free;
              continue;
            }
            const MipAcceptance& w = l.strict[size_t(own)];
            ++judged;
            for (int trial = 0; trial < 3; ++trial) {
              for (int k = 0; k < 3; ++k)
                moved.window[3 * t + k] =
                    g.window[3 * t + k] + glm::dvec2(jitter(rng), jitter(rng));
              glm::vec3 v[4];
              for (int k = 0; k < 4; ++k)
                v[k] = emulate(moved, t, x0 + (k & 1) + 0.5, y0 + (k >> 1) + 0.5, s);
              // Fine at this fragment, and coarse from the first row and column.
              const glm::vec3 fine[2] = {v[2 * (own / 2) + 1] - v[2 * (own / 2)],
                                         v[2 + own % 2] - v[own % 2]};
              const glm::vec3 coarse[2] = {v[1] - v[0], v[2] - v[0]};
              for (const glm::vec3* d : {fine, coarse}) {
                const double level = levelOf(v[own], d[0], d[1], kMap, chain.top);
                EXPECT_GE(level, w.dLo) << x << "," << y << " level " << level;
                EXPECT_LE(level, w.dHi) << x << "," << y << " level " << level;
              }
            }
            // Not vacuous: a quarter of a level off is refused where the chain does not clamp on
            // triangles of several pixels (level 3), a whole level on level 5's, smaller than a
            // pixel at 64 x 64, which snapping moves by a tenth of their size.
            const auto& c = q->configs[0];
            const int r0 = 2 * (own / 2), c0 = own % 2;
            const double exact =
                levelOf(glm::vec3(c[size_t(own)]), glm::vec3(c[size_t(r0 + 1)] - c[size_t(r0)]),
                        glm::vec3(c[size_t(c0 + 2)] - c[size_t(c0)]), kMap, chain.top);
            const double off = level == 3 ? 0.25 : 1.0;
            if (exact + off < chain.top && exact > 0.0) {
              ++unclamped;
              refused += exact + off > w.dHi;
            }
          }
        const std::string what = fmt::format("level {} eta {} {}", level, eta,
                                             perVertex ? "per vertex" : "per fragment");
        EXPECT_GT(judged, 1000) << what;
        EXPECT_LT(free, judged / 10) << what;
        EXPECT_GT(unclamped, judged / 8) << what;
        EXPECT_GT(refused, 0.7 * unclamped) << what;
      }
}

// The texel-id chain's exact trilinear blend at level coordinate d (both levels at the same
// coordinate, linear.hpp's exact bilinear blends), its alpha d.
glm::vec4 trilinearId(const glm::vec3& v, double d, int size) {
  const int hi = int(std::floor(d));
  const double delta = d - hi;
  auto at = [&](int l) {
    return acceptLinear(v, std::max(1, size >> l), true, texelIdValue, LinearPrecision::strict())
        .exact;
  };
  glm::dvec4 b = at(hi);
  if (delta > 0.0) b = (1.0 - delta) * b + delta * at(hi + 1);
  return {float(b.x), float(b.y), float(b.z), float(d)};
}

// A trilinear frame the oracle accepts (the emulated vectors, each texel the exact blend at the
// level its quad's fine derivatives give), then read without the chain (level 0) and 1.5 levels
// too coarse (past rho's widest approximation, sqrt(2) (m_u + m_v), at most twice the length):
// each fails at nearly every pixel the chain does not clamp.
TEST(SceneLevels, TheFrameJudgeRefusesTheWrongLevel) {
  SceneSetup s;
  s.level = 3, s.mapSize = kMap, s.linear = s.mipmapped = true, s.format = TexelFormat::Rgba32f;
  s.view.width = s.view.height = 48;
  const SceneGeometry g = geometryOf(s);
  const std::vector<PixelCover> cover = coverFrame(g, RasterPrecision{});
  const SceneShading sh = *shadingOf(s);
  const int top = fullChain(kMap) - 1;
  std::vector<glm::vec4> good(size_t(48) * 48 * 2, glm::vec4(0.0f)), flat = good, coarse = good;
  int minified = 0, coarsened = 0;
  for (size_t p = 0; p < cover.size(); ++p) {
    if (cover[p].count == 0 || (!cover[p].certain && cover[p].backgroundAllowed)) continue;
    const int x = int(p % 48), y = int(p / 48), x0 = x & ~1, y0 = y & ~1;
    const uint32_t t = cover[p].tris[0];
    glm::vec3 v[4];
    for (int k = 0; k < 4; ++k) v[k] = emulate(g, t, x0 + (k & 1) + 0.5, y0 + (k >> 1) + 0.5, sh);
    const int own = (x - x0) + 2 * (y - y0), r0 = 2 * (own / 2), c0 = own % 2;
    const double d = levelOf(v[own], v[r0 + 1] - v[r0], v[c0 + 2] - v[c0], kMap, top);
    for (auto* f : {&good, &flat, &coarse}) (*f)[2 * p] = glm::vec4(v[own], 1.0f);
    good[2 * p + 1] = trilinearId(v[own], d, kMap);
    flat[2 * p + 1] = trilinearId(v[own], 0.0, kMap);
    coarse[2 * p + 1] = trilinearId(v[own], std::min(d + 1.5, double(top)), kMap);
    minified += d > 1.0;
    coarsened += d + 1.5 <= top;
  }
  const JudgeOptions opt;
  const SceneResult r = judgeScene(s, g, good, opt);
  EXPECT_EQ(r.fails(), 0u) << r.headline() << "\n" << (r.worst.empty() ? "" : r.worst[0]);
  EXPECT_LT(r.freeLevels, r.pixels / 20);
  ASSERT_GT(minified, 300);
  ASSERT_GT(coarsened, 300);
  const SceneResult f = judgeScene(s, g, flat, opt);
  EXPECT_GT(f.lookupFails, uint64_t(0.9 * minified)) << f.headline();
  // Named as what went wrong: the base level where lambda selects a smaller one.
  EXPECT_GT(f.lookupFailures[int(Failure::BaseLevelOnly)], uint64_t(0.9 * minified));
  EXPECT_NE(f.headline().find("the base level returned where lambda selects a smaller one"),
            std::string::npos)
      << f.headline();
  const SceneResult c = judgeScene(s, g, coarse, opt);
  EXPECT_GT(c.lookupFails, uint64_t(0.9 * coarsened)) << c.headline();
}

}  // namespace
}  // namespace envmap
