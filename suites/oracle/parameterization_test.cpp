// The other parameterizations' oracles (oracles/parameterization.hpp), each checked against an
// independent evaluation: the inverse mapping written from each map's geometry, a brute-force
// search over every texel, a float32 emulation of the shader's formula, and by hand at the
// edges, poles and singular points.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "envmap/parameterization.hpp"

namespace envmap {

// ctest's names show a parameterization by its name, not as a byte.
void PrintTo(Parameterization p, std::ostream* os) {
  *os << parameterizationName(p);
}

namespace {

constexpr Parameterization kAll[] = {Parameterization::Sphere, Parameterization::Equirect,
                                     Parameterization::DualParaboloid,
                                     Parameterization::Octahedral};

class MapTest : public testing::TestWithParam<Parameterization> {};

std::string mapName(const testing::TestParamInfo<Parameterization>& info) {
  std::string n(parameterizationName(info.param));
  for (char& c : n) c = c == '-' ? '_' : c;
  return n;
}

// Texels whose centre lies inside the map's domain, a texel away from any disc's rim (the sphere
// map and the paraboloid leave the square's corners unused).
bool interior(Parameterization p, const MapLayout& m, const MapTexel& t) {
  if (p != Parameterization::Sphere && p != Parameterization::DualParaboloid) return true;
  const double a = 2.0 * (t.i + 0.5) / m.width - 1.0, b = 2.0 * (t.j + 0.5) / m.height - 1.0;
  return std::hypot(a, b) < 1.0 - 2.0 / m.width;
}

// Matched memory: the cube's 6 n^2 texels, up to the rounding of the side (5 % at n = 8, 1 %
// from n = 64).
TEST_P(MapTest, HoldsAsManyTexelsAsTheCube) {
  for (int n : {8, 64, 512}) {
    const double cube = 6.0 * n * n;
    EXPECT_NEAR(double(mapLayout(GetParam(), n).texels()) / cube, 1.0, n < 64 ? 0.05 : 0.01) << n;
  }
}

// The inverse mapping, written separately, brings every texel centre back to its texel.
TEST_P(MapTest, EveryTexelCentreMapsBackToItsTexel) {
  const Parameterization p = GetParam();
  for (int n : {3, 8, 20}) {
    const MapLayout m = mapLayout(p, n);
    int checked = 0;
    for (int l = 0; l < m.layers; ++l)
      for (int j = 0; j < m.height; ++j)
        for (int i = 0; i < m.width; ++i) {
          const MapTexel t{l, i, j};
          if (!interior(p, m, t)) continue;
          const glm::dvec3 d = texelDirection(p, m, t);
          EXPECT_NEAR(glm::length(d), 1.0, 1e-12);
          EXPECT_EQ(nearestMapTexel(p, m, glm::vec3(d)), t)
              << parameterizationName(p) << " n " << n << " texel " << l << " " << i << " " << j;
          ++checked;
        }
    EXPECT_GT(checked, m.texels() / 4);
  }
}

// Brute force over every texel: no texel centre is nearer the direction than the reference
// texel's centre by more than that texel's own size, and the reference texel's centre is within
// its size of the direction (its footprint holds the direction).
TEST_P(MapTest, ReferenceTexelIsTheNearestUpToItsOwnSize) {
  const Parameterization p = GetParam();
  const MapLayout m = mapLayout(p, 6);
  std::vector<glm::dvec3> centres;
  for (int l = 0; l < m.layers; ++l)
    for (int j = 0; j < m.height; ++j)
      for (int i = 0; i < m.width; ++i) centres.push_back(texelDirection(p, m, {l, i, j}));
  std::mt19937 rng(7);
  std::normal_distribution<float> g;
  for (int k = 0; k < 3000; ++k) {
    const glm::vec3 d(g(rng), g(rng), g(rng));
    const MapTexel t = nearestMapTexel(p, m, d);
    const glm::dvec3 u = glm::normalize(glm::dvec3(d));
    double best = 180.0;
    for (const glm::dvec3& c : centres) best = std::min(best, degreesBetween(u, c));
    // The texel's size: the largest angle from its centre to its corners.
    double size = 0.0;
    for (double ci : {0.0, 1.0})
      for (double cj : {0.0, 1.0})
        size = std::max(size, degreesBetween(texelDirection(p, m, t),
                                             mapDirection(p, t.layer, (t.i + ci) / m.width,
                                                          (t.j + cj) / m.height)));
    const double got = degreesBetween(u, texelDirection(p, m, t));
    EXPECT_LE(got, size * 1.0001 + 1e-9) << parameterizationName(p) << " " << k;
    EXPECT_LE(got, best + size) << parameterizationName(p) << " " << k;
  }
}

// The shader's formula in float32 (probe.glsl), as a conformant driver may evaluate it; every
// answer lies in the strict tier, and most are the reference texel.
glm::vec3 shaderPoint(Parameterization p, const glm::vec3& d) {
  switch (p) {
    case Parameterization::Sphere: {
      const glm::vec3 r = glm::normalize(d);
      const float m = 2.0f * std::sqrt(r.x * r.x + r.y * r.y + (r.z + 1.0f) * (r.z + 1.0f));
      return {r.x / m + 0.5f, r.y / m + 0.5f, 0.0f};
    }
    case Parameterization::Equirect:
      return {std::atan2(d.x, -d.z) * 0.15915494f + 0.5f,
              0.5f - std::atan2(d.y, std::sqrt(d.x * d.x + d.z * d.z)) * 0.31830989f, 0.0f};
    case Parameterization::DualParaboloid: {
      const glm::vec3 r = glm::normalize(d);
      const float den = 1.0f + std::fabs(r.z);
      return {r.x / den * 0.5f + 0.5f, r.y / den * 0.5f + 0.5f, d.z >= 0.0f ? 0.0f : 1.0f};
    }
    case Parameterization::Octahedral: {
      const float n = std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z);
      float px = d.x / n, py = d.y / n;
      if (d.z < 0.0f) {
        const float fx = (1.0f - std::fabs(py)) * (px >= 0.0f ? 1.0f : -1.0f);
        py = (1.0f - std::fabs(px)) * (py >= 0.0f ? 1.0f : -1.0f);
        px = fx;
      }
      return {px * 0.5f + 0.5f, py * 0.5f + 0.5f, 0.0f};
    }
  }
  return {};
}

MapTexel sampled(const MapLayout& m, const glm::vec3& st) {
  auto idx = [](float s, int size) {
    return std::clamp(int(std::floor(double(s) * size)), 0, size - 1);
  };
  return {int(st.z), idx(st.x, m.width), idx(st.y, m.height)};
}

TEST_P(MapTest, AFloat32EvaluationIsWithinTheStrictTier) {
  const Parameterization p = GetParam();
  for (int n : {8, 64, 512}) {
    const MapLayout m = mapLayout(p, n);
    std::mt19937 rng(11 + n);
    std::normal_distribution<float> g;
    int exact = 0;
    const int count = 20000;
    for (int k = 0; k < count; ++k) {
      glm::vec3 d(g(rng), g(rng), g(rng));
      if (k % 4 == 1) d.z = -std::fabs(d.z) * 1e-3f - 1.0f, d.x *= 1e-3f;  // toward the back
      if (k % 4 == 2) d.x *= 1e-6f;                                        // toward the seam
      const MapTexel got = sampled(m, shaderPoint(p, d));
      const MapAcceptance a = acceptMapLookup(p, m, d, MapPrecision::strict());
      ASSERT_TRUE(a.contains(got))
          << parameterizationName(p) << " n " << n << " d " << d.x << " " << d.y << " " << d.z;
      exact += got == a.reference;
    }
    EXPECT_GT(exact, count * 95 / 100) << parameterizationName(p) << " n " << n;
  }
}

// A texel far from the direction fails, with its distance; a neighbour across a boundary the
// arithmetic cannot reach fails too, one it can reach is allowed.
TEST_P(MapTest, FarTexelsFailAndNearBoundariesAreAllowed) {
  const Parameterization p = GetParam();
  const MapLayout m = mapLayout(p, 64);
  const glm::vec3 d(0.3f, 0.4f, 0.8f);
  const MapTexel ref = nearestMapTexel(p, m, d);
  EXPECT_EQ(judgeMapLookup(p, m, d, ref).verdict, Verdict::Exact);
  MapTexel far = ref;
  far.i = (ref.i + m.width / 2) % m.width;
  const LookupVerdict v = judgeMapLookup(p, m, d, far);
  EXPECT_EQ(v.verdict, Verdict::Fail);
  EXPECT_GT(v.texelDistance, 10.0);
  EXPECT_GT(v.boundUnits, 1.0);
  // Just past texel boundary i = ref.i: the direction whose exact s is i / W plus a hair.
  const MapPoint q = *mapPoint(p, glm::dvec3(d));
  const glm::dvec3 onBoundary =
      mapDirection(p, q.layer, (ref.i + 1e-9) / m.width, (ref.j + 0.5) / m.height);
  const MapTexel left{ref.layer, ref.i - 1, ref.j};
  EXPECT_NE(judgeMapLookup(p, m, glm::vec3(onBoundary), left).verdict, Verdict::Fail);
  const glm::dvec3 inside =
      mapDirection(p, q.layer, (ref.i + 0.5) / m.width, (ref.j + 0.5) / m.height);
  EXPECT_EQ(judgeMapLookup(p, m, glm::vec3(inside), left).verdict, Verdict::Fail);
}

INSTANTIATE_TEST_SUITE_P(Maps, MapTest, testing::ValuesIn(kAll), mapName);

bool allowsEveryTexel(const MapAcceptance& a, const MapLayout& m, int layer) {
  for (int j = 0; j < m.height; ++j)
    for (int i = 0; i < m.width; ++i)
      if (!a.contains({layer, i, j})) return false;
  return true;
}

// The sphere map's back direction is every rim point: any texel is allowed there, and nearby
// the allowed region grows as the arithmetic loses the direction.
TEST(SphereMap, BackDirectionIsSingular) {
  const MapLayout m = mapLayout(Parameterization::Sphere, 16);
  EXPECT_FALSE(mapPoint(Parameterization::Sphere, {0.0, 0.0, -1.0}));
  const MapAcceptance back =
      acceptMapLookup(Parameterization::Sphere, m, {0.0f, 0.0f, -1.0f}, MapPrecision::spec());
  EXPECT_TRUE(allowsEveryTexel(back, m, 0));
  const glm::vec3 front(0.0f, 0.0f, 1.0f);
  EXPECT_EQ(nearestMapTexel(Parameterization::Sphere, m, front),
            (MapTexel{0, m.width / 2, m.height / 2}));
  auto width = [&](float off) {
    const MapAcceptance a =
        acceptMapLookup(Parameterization::Sphere, m, {off, 0.0f, -1.0f}, MapPrecision::spec());
    return a.ranges[0].i1 - a.ranges[0].i0;
  };
  EXPECT_LE(width(0.5f), 1);  // far from the back: one texel or two
  // At 1e-4 rad from the back rz + 1 is below float32's resolution, yet rx^2 dominates m: still
  // one texel or two. At 1e-7 rad the rounding of rz decides m, and most of the rim is allowed.
  EXPECT_LE(width(1e-4f), 1);
  EXPECT_GT(width(1e-7f), m.width / 4);
}

// Equirectangular: the seam allows both ends of the row, the poles any column of the first or
// last row.
TEST(Equirect, SeamAndPoles) {
  const Parameterization p = Parameterization::Equirect;
  const MapLayout m = mapLayout(p, 16);
  const glm::vec3 seam(0.0f, 0.1f, 1.0f);
  const MapAcceptance a = acceptMapLookup(p, m, seam, MapPrecision::spec());
  const int j = nearestMapTexel(p, m, seam).j;
  EXPECT_TRUE(a.contains({0, 0, j}));
  EXPECT_TRUE(a.contains({0, m.width - 1, j}));
  EXPECT_FALSE(a.contains({0, m.width / 2, j}));
  const MapAcceptance pole = acceptMapLookup(p, m, {0.0f, 1.0f, 0.0f}, MapPrecision::spec());
  for (int i = 0; i < m.width; ++i) EXPECT_TRUE(pole.contains({0, i, 0})) << i;
  EXPECT_FALSE(pole.contains({0, 0, 1}));
  // The latitude of the pole row: its centre is half a row from the pole.
  EXPECT_NEAR(degreesBetween(texelDirection(p, m, {0, 3, 0}), {0.0, 1.0, 0.0}), 90.0 / m.height,
              1e-9);
}

// Dual paraboloid: the rim belongs to the front layer for z = +0 and -0; a negative denormal z
// may flush, so either layer is allowed; the rim point maps to s = 1 on both.
TEST(DualParaboloid, RimAndLayers) {
  const Parameterization p = Parameterization::DualParaboloid;
  const MapLayout m = mapLayout(p, 16);
  EXPECT_EQ(nearestMapTexel(p, m, {1.0f, 0.0f, -0.0f}).layer, 0);
  EXPECT_EQ(nearestMapTexel(p, m, {1.0f, 0.0f, -1e-3f}).layer, 1);
  const MapAcceptance a = acceptMapLookup(p, m, {1.0f, 0.0f, -1e-40f}, MapPrecision::spec());
  const int mid = m.height / 2;
  EXPECT_TRUE(a.contains({0, m.width - 1, mid}));
  EXPECT_TRUE(a.contains({1, m.width - 1, mid}));
  const MapAcceptance front = acceptMapLookup(p, m, {1.0f, 0.0f, 0.0f}, MapPrecision::spec());
  EXPECT_FALSE(front.contains({1, m.width - 1, mid}));
  EXPECT_NEAR(glm::length(mapDirection(p, 1, 0.5, 0.5) - glm::dvec3(0, 0, -1)), 0.0, 1e-15);
}

// Octahedral: -Z is the square's four corners; directions on the fold's edges map to either
// side, and both sides are the same point of the sphere.
TEST(Octahedral, CornersAndFold) {
  const Parameterization p = Parameterization::Octahedral;
  const MapLayout m = mapLayout(p, 16);
  const MapAcceptance back = acceptMapLookup(p, m, {0.0f, 0.0f, -1.0f}, MapPrecision::spec());
  const int w = m.width - 1, h = m.height - 1;
  for (const MapTexel t :
       {MapTexel{0, 0, 0}, MapTexel{0, w, 0}, MapTexel{0, 0, h}, MapTexel{0, w, h}}) {
    EXPECT_TRUE(back.contains(t)) << t.i << " " << t.j;
    EXPECT_LT(degreesBetween(texelDirection(p, m, t), {0.0, 0.0, -1.0}),
              2.0 * texelDegrees(m.texels()));
  }
  // (0, 0.5, -0.5): p = (0, 0.5) on the back half, folded to (0.5, 1): s = 0.75, t = 1.
  const MapTexel ref = nearestMapTexel(p, m, {0.0f, 0.5f, -0.5f});
  EXPECT_EQ(ref.j, h);
  EXPECT_LT(degreesBetween(texelDirection(p, m, ref), glm::normalize(glm::dvec3(0, 0.5, -0.5))),
            2.0 * texelDegrees(m.texels()));
}

// The viewer's units: one texel of the 64 x 64 cube covers sqrt(4 pi / 24576) rad, 1.2956 deg.
TEST(ViewerError, TexelDegreesAtMatchedMemory) {
  EXPECT_NEAR(texelDegrees(6 * 64 * 64), 1.2956, 1e-4);
  EXPECT_NEAR(degreesBetween({1, 0, 0}, {0, 1, 0}), 90.0, 1e-12);
  EXPECT_NEAR(degreesBetween({1, 0, 0}, {1, 1e-9, 0}), 1e-9 * 180.0 / M_PI, 1e-18);
}

}  // namespace
}  // namespace envmap
