// The scene oracle against independent evaluations on small frames: the meshes' shape, the
// perspective-correct weights against ray casting, coverage against a brute-force ray cast over
// every triangle, the shading acceptance against a float32 emulation of the seed's shaders, and
// the frame judge catching broken frames.
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <tuple>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "envmap/scene.hpp"
#include "scene_emulation.hpp"
#include "scenes.hpp"

namespace envmap {
namespace {

using test::emulate;

SceneView smallView(int w = 32, int h = 24) {
  SceneView v;
  v.width = w, v.height = h;
  return v;
}

TEST(SceneMesh, SeedCubeHasTheSeedsFlatOutwardNormals) {
  const Mesh m = seedCube();
  ASSERT_EQ(m.triangles(), 12u);
  for (size_t t = 0; t < 12; ++t) {
    const glm::vec3 n = m.normals[3 * t];
    EXPECT_FLOAT_EQ(glm::length(n), 1.0f);
    const glm::vec3 centroid =
        (m.positions[3 * t] + m.positions[3 * t + 1] + m.positions[3 * t + 2]) / 3.0f;
    EXPECT_GT(glm::dot(n, centroid), 0.0f) << "triangle " << t;
    const glm::vec3 c = glm::cross(m.positions[3 * t + 1] - m.positions[3 * t],
                                   m.positions[3 * t + 2] - m.positions[3 * t]);
    EXPECT_GT(glm::dot(c, n), 0.0f) << "wound counter-clockwise seen from outside";
  }
}

TEST(SceneMesh, OctasphereIsClosedUnitAndOutward) {
  for (int level = 0; level <= 3; ++level) {
    const Mesh m = octasphere(level);
    ASSERT_EQ(m.triangles(), size_t(8) << (2 * level));
    std::map<std::pair<std::array<float, 3>, std::array<float, 3>>, int> edges;
    for (size_t t = 0; t < m.triangles(); ++t) {
      const glm::vec3* p = &m.positions[3 * t];
      EXPECT_GT(glm::dot(glm::cross(p[1] - p[0], p[2] - p[0]), p[0] + p[1] + p[2]), 0.0f);
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(glm::length(p[k]), 1.0f, 1e-6f);
        EXPECT_EQ(m.normals[3 * t + k], p[k]);
        // Directed edges: in a closed, consistently wound mesh each appears once, and its
        // reverse once.
        ++edges[{{p[k].x, p[k].y, p[k].z}, {p[(k + 1) % 3].x, p[(k + 1) % 3].y, p[(k + 1) % 3].z}}];
      }
    }
    for (const auto& [e, n] : edges) {
      EXPECT_EQ(n, 1);
      EXPECT_EQ(edges.count({e.second, e.first}), 1u) << "level " << level << ": an open edge";
    }
  }
}

// Eq. 14.9's weights from window coordinates, against the eye ray meeting the triangle's plane.
TEST(SceneOracle, PerspectiveWeightsMatchRayCasting) {
  for (SceneObject object : {SceneObject::Cube, SceneObject::Sphere}) {
    const SceneGeometry g = sceneGeometry(
        object, object == SceneObject::Cube ? seedCube() : octasphere(2), smallView());
    int checked = 0;
    for (uint32_t t = 0; t < g.front.triangles(); ++t)
      for (int y = 0; y < g.view.height; ++y)
        for (int x = 0; x < g.view.width; ++x) {
          const glm::dvec3 ray = rayBarycentrics(g, t, x + 0.5, y + 0.5);
          if (ray.x < 0 || ray.y < 0 || ray.z < 0) continue;
          const glm::dvec3 b = perspectiveBarycentrics(g, t, x + 0.5, y + 0.5);
          for (int k = 0; k < 3; ++k) EXPECT_NEAR(b[k], ray[k], 1e-9);
          ++checked;
        }
    EXPECT_GT(checked, 100) << objectName(object);
  }
}

// coverFrame (each triangle's bounds, window-space edge distances) against casting the eye ray
// of every pixel at every front triangle.
TEST(SceneOracle, CoverageMatchesBruteForceRayCasting) {
  const RasterPrecision p;
  for (SceneObject object : {SceneObject::Cube, SceneObject::Sphere}) {
    const SceneGeometry g = sceneGeometry(
        object, object == SceneObject::Cube ? seedCube() : octasphere(3), smallView(40, 36));
    const std::vector<PixelCover> cover = coverFrame(g, p);
    int inside = 0, outside = 0;
    for (int y = 0; y < g.view.height; ++y)
      for (int x = 0; x < g.view.width; ++x) {
        const PixelCover& pc = cover[size_t(y) * g.view.width + x];
        bool hit = false;
        for (uint32_t t = 0; t < g.front.triangles(); ++t) {
          const glm::dvec3 b = rayBarycentrics(g, t, x + 0.5, y + 0.5);
          if (b.x < 0 || b.y < 0 || b.z < 0) continue;
          hit = true;
          bool listed = false;
          for (int k = 0; k < pc.count; ++k) listed = listed || pc.tris[size_t(k)] == t;
          EXPECT_TRUE(listed) << "pixel " << x << "," << y << " triangle " << t;
        }
        if (pc.count == 0) {
          EXPECT_FALSE(hit) << "pixel " << x << "," << y;
        }
        if (!hit) {
          EXPECT_TRUE(pc.backgroundAllowed) << "pixel " << x << "," << y;
        }
        if (pc.certain) {
          EXPECT_TRUE(hit);
        }
        inside += pc.certain, outside += pc.count == 0;
      }
    EXPECT_GT(inside, 300) << objectName(object);
    EXPECT_GT(outside, 300) << objectName(object);
  }
}

TEST(SceneOracle, ShadingAcceptsAFloat32EmulationAndRejectsATurnedVector) {
  const RasterPrecision p;
  const ArithmeticPrecision strict = ArithmeticPrecision::strict();
  const SceneGeometry g = sceneGeometry(SceneObject::Sphere, octasphere(2), smallView(48, 48));
  const std::vector<PixelCover> cover = coverFrame(g, p);
  for (const float eta : {1.0f, 0.59f, 1.33f})
    for (bool perVertex : {true, false}) {
      const SceneShading s{perVertex, eta != 1.0f, eta};
      int judged = 0, tir = 0, rejected = 0, rejected3 = 0;
      for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 48; ++x) {
          const PixelCover& pc = cover[size_t(y) * 48 + x];
          if (!pc.certain) continue;
          const VectorSet set = acceptShading(g, pc.tris[0], x + 0.5, y + 0.5, s, strict, p);
          const glm::vec3 v = emulate(g, pc.tris[0], x + 0.5, y + 0.5, s);
          EXPECT_TRUE(set.contains(v)) << "pixel " << x << "," << y << " eta " << eta
                                       << (perVertex ? " per vertex" : " per fragment");
          if (v == glm::vec3(0.0f)) {
            ++tir;
            continue;
          }
          // One and three degrees off, about an axis across the vector.
          const glm::vec3 axis = glm::normalize(glm::cross(v, glm::vec3(0.3f, 0.9f, 0.1f)));
          auto turned = [&](float degrees) {
            const float a = glm::radians(degrees);
            return v * std::cos(a) + glm::cross(axis, v) * std::sin(a);
          };
          rejected += !set.contains(turned(1.0f));
          rejected3 += !set.contains(turned(3.0f));
          ++judged;
        }
      EXPECT_GT(judged, 500);
      // Not vacuous: a turn of a degree is refused at most pixels, three nearly everywhere;
      // what is left are slivers at the outline, whose weights snapping moves by percents, and
      // per fragment the ball arithmetic of normalize() and reflect() over interpolated inputs.
      EXPECT_GT(rejected, 0.75 * judged) << "eta " << eta;
      EXPECT_GT(rejected3, 0.95 * judged) << "eta " << eta;
      if (eta > 1.0f) {
        EXPECT_GT(tir, 0) << "an air bubble in water refracts nowhere near its rim";
      }
    }
}

TEST(SceneOracle, ExactSurfaceIsTheTrueSphere) {
  const SceneGeometry g = sceneGeometry(SceneObject::Sphere, octasphere(1), smallView(64, 64));
  const std::optional<SurfaceHit> hit = exactSurface(g, 32.0, 32.0, {});
  ASSERT_TRUE(hit);
  // The centre pixel's ray meets the sphere facing the eye: it comes straight back.
  const glm::dvec3 ray = glm::normalize(eyeRay(g, 32.0, 32.0));
  EXPECT_NEAR(glm::dot(hit->normal, -ray), 1.0, 1e-9);
  EXPECT_NEAR(glm::dot(glm::normalize(hit->direction), -ray), 1.0, 1e-9);
  EXPECT_FALSE(exactSurface(g, 0.5, 0.5, {}));
}

// A frame the scene's oracle itself would accept (the float32 emulation, texels looked up
// exactly), then broken in one pixel each way: each break fails that pixel, and only it.
TEST(SceneJudge, CatchesAHoleAWrongVectorAndAWrongTexel) {
  SceneSetup s;
  s.level = 2, s.view = smallView(40, 40), s.mapSize = 16, s.format = TexelFormat::Rgba32f;
  const SceneGeometry g = geometryOf(s);
  const std::vector<PixelCover> cover = coverFrame(g, RasterPrecision{});
  std::vector<glm::vec4> px(size_t(40) * 40 * 2, glm::vec4(0.0f));
  size_t interior = 0;
  for (size_t p = 0; p < cover.size(); ++p) {
    if (cover[p].count == 0 || (!cover[p].certain && cover[p].backgroundAllowed)) continue;
    const glm::vec3 v =
        emulate(g, cover[p].tris[0], double(p % 40) + 0.5, double(p / 40) + 0.5, *shadingOf(s));
    px[2 * p] = glm::vec4(v, 1.0f);
    px[2 * p + 1] = encodeTexel(ProbeKind::Lookup, nearestTexel(v, s.mapSize), s.mapSize);
    if (!interior && cover[p].certain && p % 40 == 20) interior = p;
  }
  ASSERT_NE(interior, 0u);
  const JudgeOptions opt;
  const SceneResult good = judgeScene(s, g, px, opt);
  EXPECT_EQ(good.fails(), 0u) << good.headline();
  EXPECT_GT(good.pixels, 600u);

  std::vector<glm::vec4> hole = px;
  hole[2 * interior] = hole[2 * interior + 1] = glm::vec4(0.0f);
  const SceneResult h = judgeScene(s, g, hole, opt);
  EXPECT_EQ(h.fails(), 1u);
  EXPECT_EQ(h.coverageFails, 1u);

  std::vector<glm::vec4> bent = px;
  bent[2 * interior].x += 0.01f;
  const SceneResult b = judgeScene(s, g, bent, opt);
  EXPECT_EQ(b.vectorFails, 1u) << b.headline();

  std::vector<glm::vec4> texel = px;
  const std::optional<Texel> t = decodeTexelId(texel[2 * interior + 1], s.mapSize);
  ASSERT_TRUE(t);
  texel[2 * interior + 1] =
      encodeTexel(ProbeKind::Lookup, {t->face, (t->i + 3) % s.mapSize, t->j}, s.mapSize);
  const SceneResult w = judgeScene(s, g, texel, opt);
  EXPECT_EQ(w.lookupFails, 1u) << w.headline();
  EXPECT_EQ(w.fails(), 1u);
}

TEST(SceneBudget, ParsesAndRefuses) {
  std::string why;
  const auto b = parseBudget("p99.9<=0.5texel", why);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->quantile, "p99.9");
  EXPECT_EQ(b->limit, 0.5);
  EXPECT_EQ(b->unit, SceneBudget::Unit::Texels);
  EXPECT_EQ(parseBudget("max<=2deg", why)->unit, SceneBudget::Unit::Degrees);
  const auto de = parseBudget("p99<=2.5de", why);
  ASSERT_TRUE(de);
  EXPECT_EQ(de->unit, SceneBudget::Unit::DeltaE);
  EXPECT_EQ(de->text(), "p99<=2.5de");
  // A colour budget reads the colour error, and a setup never drawn in colour cannot meet it.
  SceneResult r;
  r.scored = 100, r.degrees.p99 = 9.0, r.colourDeltaE.p99 = 2.0;
  EXPECT_FALSE(de->meets(r));
  r.colourScored = 100;
  EXPECT_TRUE(de->meets(r));
  EXPECT_EQ(de->measure(r), 2.0);
  r.colourDeltaE.p99 = 2.6;
  EXPECT_FALSE(de->meets(r));
  for (const char* bad : {"", "p98<=1deg", "p99<1deg", "p99<=deg", "p99<=-1deg", "p99<=1rad",
                          "p99<=1e999deg", "p99<=nandeg", "p99<=1dE", "p99<=de"})
    EXPECT_FALSE(parseBudget(bad, why)) << bad;
}

TEST(SceneBudget, CheapestIsFewestTrianglesThenPerVertexThenSmallestMapThenNearest) {
  auto result = [](int level, bool perVertex, int size, bool linear, double p99) {
    SceneResult r;
    r.setup.level = level, r.setup.perVertex = perVertex, r.setup.mapSize = size;
    r.setup.linear = linear, r.setup.format = linear ? TexelFormat::Rgba32f : TexelFormat::Rgba8;
    r.degrees.p99 = p99, r.scored = 100, r.texelDegrees = 1.0;
    return r;
  };
  std::string why;
  const SceneBudget budget = *parseBudget("p99<=1deg", why);
  const std::vector<SceneResult> rs = {
      result(5, true, 64, false, 0.5), result(4, false, 64, false, 0.9),
      result(4, true, 256, false, 0.8), result(4, true, 64, true, 0.7),
      result(3, true, 64, false, 1.5)};
  // Level 3 misses the budget; of level 4, per vertex beats per fragment, and LINEAR at 64
  // (6 x 64^2 x 16 bytes) is smaller than NEAREST at 256 (6 x 256^2 x 4).
  EXPECT_EQ(cheapestSetup(rs, budget), std::optional<size_t>(3));
  std::vector<SceneResult> failing = rs;
  failing[3].status = Status::Fail;
  EXPECT_EQ(cheapestSetup(failing, budget), std::optional<size_t>(2));
  // A chain of 64 (6 x 16 x (64^2 + 32^2 + ... + 1) bytes, 4/3 of its first level) loses to its
  // first level alone at the same error, and beats NEAREST at 256.
  SceneResult chain = result(4, true, 64, true, 0.7);
  chain.setup.mipmapped = true;
  EXPECT_EQ(mapBytes(chain.setup), size_t(6) * 16 * 5461);
  std::vector<SceneResult> chains = rs;
  chains.push_back(chain);
  EXPECT_EQ(cheapestSetup(chains, budget), std::optional<size_t>(3));
  chains[3].status = Status::Fail;
  EXPECT_EQ(cheapestSetup(chains, budget), std::optional<size_t>(5));
}

namespace envmap {
namespace {

// A label names one frame: its images and its test name are keyed by it.
TEST(SceneLabel, SweepsAndCandidatesDiffer) {
  SceneSetup candidate;
  candidate.level = 3;
  SceneSetup sweep = candidate;
  sweep.sweep = SceneSweep::Silhouette;
  EXPECT_EQ(sceneLabel(candidate), "sphere-512.per-vertex.mirror.256-rgba8-nearest");
  EXPECT_EQ(sceneLabel(sweep), "silhouette-sweep.sphere-512.per-vertex.mirror.256-rgba8-nearest");
  SceneSetup chain = candidate;
  chain.linear = chain.mipmapped = true, chain.format = TexelFormat::Rgba32f;
  EXPECT_EQ(sceneLabel(chain), "sphere-512.per-vertex.mirror.256-rgba32f-trilinear");
  const ProbeSetup lookup = lookupOf(chain);
  EXPECT_EQ(lookup.kind, ProbeKind::Mip);
  EXPECT_EQ(lookup.mip.levels, 9);
  EXPECT_TRUE(lookup.mip.linear && lookup.mip.bilinear);
}

}  // namespace
}  // namespace envmap

// A map painted by direction (each texel the colour of its centre's direction), as a user's
// map arrives: RGBA32F colours, face after face.
std::shared_ptr<const CubeImage> paintedMap(int n) {
  auto img = std::make_shared<CubeImage>(CubeImage{CubeImage::Format::Rgba32f, n, {}, {}});
  img->colours = true;
  for (int f = 0; f < kFaceCount; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 d = glm::normalize(texelCentreDirection({Face(f), i, j}, n));
        img->rgba32f.insert(img->rgba32f.end(), {float(0.5 + 0.5 * d.x), float(0.5 + 0.5 * d.y),
                                                 float(0.5 + 0.5 * d.z), 1.0f});
      }
  return img;
}

TEST(SceneColour, SamplingAndResamplingKeepWhatTheMapHolds) {
  const auto map = paintedMap(8);
  // At a texel's centre the lookup is that texel; the map at its own size is itself.
  const glm::vec4 t = sampleCube(*map, texelCentreDirection({Face::NegY, 3, 5}, 8));
  const float* want = &map->rgba32f[((size_t(Face::NegY) * 8 + 5) * 8 + 3) * 4];
  for (int c = 0; c < 4; ++c) EXPECT_FLOAT_EQ(t[c], want[c]);
  EXPECT_EQ(resampleCube(map, 8), map);
  // Halved: each texel the mean of the four under it; a third (8 / 3 not whole): the mean of
  // samples across it, which for a constant map is the constant.
  const auto half = resampleCube(map, 4);
  ASSERT_EQ(half->size, 4);
  EXPECT_TRUE(half->colours);
  for (int c = 0; c < 3; ++c) {
    double sum = 0.0;
    for (int y = 2; y < 4; ++y)
      for (int x = 0; x < 2; ++x)
        sum += map->rgba32f[((size_t(Face::PosZ) * 8 + y) * 8 + x) * 4 + c];
    EXPECT_NEAR(half->rgba32f[((size_t(Face::PosZ) * 4 + 1) * 4 + 0) * 4 + c], sum / 4, 1e-6);
  }
  auto flat = std::make_shared<CubeImage>(*map);
  std::fill(flat->rgba32f.begin(), flat->rgba32f.end(), 0.25f);
  const auto third = resampleCube(flat, 3);
  ASSERT_EQ(third->rgba32f.size(), 6u * 3 * 3 * 4);
  for (float v : third->rgba32f) EXPECT_FLOAT_EQ(v, 0.25f);
  // A chain of the map at 8: levels 8, 4, 2 and 1, each what the map at that size is, level
  // after level as the uploads read them.
  SceneMap user;
  user.source = map;
  const auto chain = user.at(8, true);
  ASSERT_EQ(chain->levels, 4);
  ASSERT_EQ(chain->rgba32f.size(), chain->levelOffset(4));
  EXPECT_TRUE(chain->colours);
  for (int l = 0; l < 4; ++l) {
    const auto level = resampleCube(map, 8 >> l);
    EXPECT_TRUE(std::equal(level->rgba32f.begin(), level->rgba32f.end(),
                           chain->rgba32f.begin() + ptrdiff_t(chain->levelOffset(l))))
        << "level " << l;
  }
  EXPECT_EQ(user.at(8), map);  // the single level is kept apart
}

TEST(SceneColour, TheReferenceScoresZeroAndAWrongFaceScoresWhatAViewerSees) {
  SceneSetup s;
  s.level = 2, s.view = smallView(40, 40), s.mapSize = 16, s.perVertex = false;
  const SceneGeometry g = geometryOf(s);
  SceneMap map;
  map.source = paintedMap(32);
  std::vector<glm::vec4> px(size_t(40) * 40 * 2, glm::vec4(0.0f));
  const SceneShading sh = *shadingOf(s);
  size_t shown = 0;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) {
      const auto hit = exactSurface(g, x + 0.5, y + 0.5, sh);
      if (!hit) continue;
      const size_t p = size_t(y) * 40 + x;
      px[2 * p] = glm::vec4(glm::vec3(hit->direction), 1.0f);
      px[2 * p + 1] = sampleCube(*map.source, hit->direction);
      ++shown;
    }
  ASSERT_GT(shown, 600u);
  SceneResult r;
  SceneImages im;
  judgeColour(s, g, px, map, r, &im);
  EXPECT_EQ(r.colourScored, shown);
  EXPECT_EQ(r.colourDeltaE.max, 0.0);
  EXPECT_EQ(im.colour, im.reference);
  // Every pixel showing +Y painted as -Y would be (green flipped): seen, and only there.
  size_t flipped = 0;
  for (size_t p = 0; p < px.size() / 2; ++p)
    if (px[2 * p].w != 0.0f && selectFace(glm::vec3(px[2 * p])) == Face::PosY)
      px[2 * p + 1].y = 1.0f - px[2 * p + 1].y, ++flipped;
  ASSERT_GT(flipped, 20u);
  ASSERT_LT(flipped, shown / 2);
  judgeColour(s, g, px, map, r);
  EXPECT_GT(r.colourDeltaE.max, 20.0);
  EXPECT_EQ(r.colourDeltaE.p50, 0.0);
  // An empty frame scores nothing: no pixel both shows.
  judgeColour(s, g, std::vector<glm::vec4>(px.size(), glm::vec4(0.0f)), map, r);
  EXPECT_EQ(r.colourScored, 0u);
}

TEST(SceneColour, TheStreamHeaderIsReadOrRefused) {
  std::string why;
  const auto s = cubeStreamHeader("envmap-cube 1 4 exr cross-h", why);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->cube->size, 4);
  EXPECT_EQ(s->cube->rgba32f.size(), 6u * 4 * 4 * 4);
  EXPECT_EQ(s->format, "exr");
  EXPECT_EQ(s->layout, "cross-h");
  for (const char* bad : {"", "envmap-cube 2 4 exr cross-h", "envmap-cube 1 0 exr cross-h",
                          "envmap-cube 1 4 exr", "PF 1 4 exr cross-h"})
    EXPECT_FALSE(cubeStreamHeader(bad, why)) << bad;
}

}  // namespace
}  // namespace envmap
