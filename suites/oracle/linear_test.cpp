// LINEAR filtering oracle (oracles/linear.hpp): seamless edge adjacency, blends, corner rules.
#include <map>

#include <gtest/gtest.h>

#include "envmap/linear.hpp"

namespace envmap {
namespace {

TEST(Adjacency, PlusXPastItsRightEdgeIsMinusZ) {
  // +X: sc = -rz, so s > 1 means rz < -1: the -Z face, whose sc = -rx = -1 gives column 0, and
  // both faces' tc is -ry, so the row is kept.
  for (int j = 0; j < 4; ++j)
    EXPECT_EQ(adjacentTexel(Face::PosX, 4, j, 4), (Texel{Face::NegZ, 0, j}));
  EXPECT_FALSE(adjacentTexel(Face::PosX, 4, 4, 4));  // a corner
  EXPECT_FALSE(adjacentTexel(Face::PosX, 1, 1, 4));  // inside
}

// Every texel one step past an edge maps to an edge texel of another face; each face's edge
// texels are reached once, its four corner texels twice (from its two neighbours there).
TEST(Adjacency, IsABijectionOntoEdgeTexels) {
  for (int size : {1, 2, 5, 8}) {
    std::map<std::tuple<int, int, int>, int> hits;
    for (int f = 0; f < kFaceCount; ++f)
      for (int k = 0; k < size; ++k)
        for (auto [i, j] : {std::pair{-1, k}, {size, k}, {k, -1}, {k, size}}) {
          const std::optional<Texel> t = adjacentTexel(Face(f), i, j, size);
          ASSERT_TRUE(t) << f << " " << i << " " << j;
          EXPECT_NE(t->face, Face(f));
          EXPECT_TRUE(t->i == 0 || t->i == size - 1 || t->j == 0 || t->j == size - 1);
          ++hits[{int(t->face), t->i, t->j}];
        }
    for (const auto& [t, n] : hits) {
      const auto [f, i, j] = t;
      const bool corner = (i == 0 || i == size - 1) && (j == 0 || j == size - 1);
      EXPECT_EQ(n, size == 1 ? 4
                   : corner  ? 2
                             : 1)
          << "size " << size << " texel " << f << " " << i << " " << j;
    }
  }
}

// On +Z (sc = rx, tc = -ry, |ma| = 1) the texel centre (i + 1/2, j + 1/2) is at
// rx = 2(i + 1/2)/size - 1, ry = -(2(j + 1/2)/size - 1).
glm::vec3 onPosZ(double u, double v, int size) {
  return {float(2.0 * u / size - 1.0), float(-(2.0 * v / size - 1.0)), 1.0f};
}

TEST(LinearBlend, TexelCentresAndMidpoints) {
  const LinearAcceptance centre =
      acceptLinear(onPosZ(2.5, 1.5, 8), 8, true, texelIdValue, LinearPrecision::strict());
  EXPECT_EQ(centre.exact, glm::dvec4(4, 2, 1, 1));
  const LinearAcceptance mid =
      acceptLinear(onPosZ(3.0, 1.5, 8), 8, true, texelIdValue, LinearPrecision::strict());
  EXPECT_EQ(mid.exact, glm::dvec4(4, 2.5, 1, 1));
  EXPECT_LE(mid.lo.y, 2.5 - 0.5 / 256);  // weights snapped to 8 bits, either way... to nearest
  EXPECT_GE(mid.hi.y, 2.5 + 0.5 / 256);
  EXPECT_LT(mid.hi.y, 2.5 + 1.0 / 256);
}

TEST(LinearBlend, EdgesClampOrCrossToTheNeighbour) {
  // A quarter texel from +Z's s = 1 edge: u = 7.75 on an 8-texel face, so i0 = 7, alpha = 0.25.
  const glm::vec3 r = onPosZ(7.75, 4.5, 8);
  const LinearAcceptance clamped =
      acceptLinear(r, 8, false, texelIdValue, LinearPrecision::strict());
  EXPECT_EQ(clamped.exact, glm::dvec4(4, 7, 4, 1));  // both columns are column 7
  const LinearAcceptance seamless =
      acceptLinear(r, 8, true, texelIdValue, LinearPrecision::strict());
  // +Z past s = 1 is +X (rx > 1), column 0... +X's sc = -rz = -1: column 0, row kept.
  const Texel across = *adjacentTexel(Face::PosZ, 8, 4, 8);
  EXPECT_EQ(across, (Texel{Face::PosX, 0, 4}));
  EXPECT_EQ(seamless.exact, 0.75 * glm::dvec4(4, 7, 4, 1) + 0.25 * glm::dvec4(0, 0, 4, 1));
}

TEST(LinearBlend, CornerAverageOrBetweenTheThree) {
  const glm::vec3 corner(1.0f, 1.0f, 1.0f);  // +Z (z wins): s = 1, t = 0: u = 7.5, v = -0.5
  const LinearAcceptance strict =
      acceptLinear(corner, 8, true, texelIdValue, LinearPrecision::strict());
  const LinearAcceptance spec =
      acceptLinear(corner, 8, true, texelIdValue, LinearPrecision::spec());
  // Three real texels at 1/4 each, the missing one their average: the result is their average.
  const glm::dvec4 a = texelIdValue({Face::PosZ, 7, 0}, 8);
  const glm::dvec4 b = texelIdValue(*adjacentTexel(Face::PosZ, 7, -1, 8), 8);
  const glm::dvec4 c = texelIdValue(*adjacentTexel(Face::PosZ, 8, 0, 8), 8);
  EXPECT_EQ(strict.exact, (a + b + c) / 3.0);
  for (int k = 0; k < 4; ++k) {
    const double lo = std::min({a[k], b[k], c[k]}), hi = std::max({a[k], b[k], c[k]});
    EXPECT_LE(spec.lo[k], 0.75 * strict.exact[k] + 0.25 * lo + 1e-9);  // the weaker rule
    EXPECT_GE(spec.hi[k], 0.75 * strict.exact[k] + 0.25 * hi - 1e-9);
  }
  // Where the three are equal (a cube whose corner texels share a value), the result must be
  // that value, in both tiers: no range beyond the blend's own arithmetic (16 ULPs of 1).
  const LinearAcceptance equal =
      acceptLinear(corner, 2, true, cornerIdValue, LinearPrecision::spec());
  EXPECT_EQ(equal.exact, glm::dvec4(1, 1, 1, 1));
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(equal.lo[k], 1.0 - 16 * 0x1p-23);
    EXPECT_EQ(equal.hi[k], 1.0 + 16 * 0x1p-23);
  }
}

// A driver that filtered across the edge where the cube is not seamless (or the reverse) fails
// wherever the two differ: past the last texel centre of a face.
TEST(LinearVerdicts, SeamlessAndClampedDisagreeNearEdgesOnly) {
  for (double u : {7.6, 7.9, 7.999}) {
    const glm::vec3 r = onPosZ(u, 4.5, 8);
    const glm::vec4 seamless(
        acceptLinear(r, 8, true, texelIdValue, LinearPrecision::strict()).exact);
    EXPECT_EQ(judgeLinear(r, 8, true, texelIdValue, seamless).verdict, Verdict::Exact);
    EXPECT_EQ(judgeLinear(r, 8, false, texelIdValue, seamless).verdict, Verdict::Fail) << u;
  }
  const glm::vec3 inside = onPosZ(7.4, 4.5, 8);  // before the last centre: no neighbour involved
  const glm::vec4 v(acceptLinear(inside, 8, true, texelIdValue, LinearPrecision::strict()).exact);
  EXPECT_NE(judgeLinear(inside, 8, false, texelIdValue, v).verdict, Verdict::Fail);
}

TEST(LinearVerdicts, Classes) {
  const glm::vec3 r = onPosZ(3.3, 5.6, 8);
  const LinearAcceptance a = acceptLinear(r, 8, true, texelIdValue, LinearPrecision::strict());
  const glm::vec4 exact(a.exact);
  EXPECT_EQ(judgeLinear(r, 8, true, texelIdValue, exact).verdict, Verdict::Exact);
  glm::vec4 near = exact;
  near.y += 0.001f;  // within 8-bit weight snapping
  EXPECT_EQ(judgeLinear(r, 8, true, texelIdValue, near).verdict, Verdict::Allowed);
  near.y = exact.y + 0.03f;  // beyond 8 bits, within 4
  EXPECT_EQ(judgeLinear(r, 8, true, texelIdValue, near).verdict, Verdict::QualityWarning);
  near.y = exact.y + 0.2f;
  const LinearVerdict far = judgeLinear(r, 8, true, texelIdValue, near);
  EXPECT_EQ(far.verdict, Verdict::Fail);
  EXPECT_NEAR(far.texelError, 0.2, 1e-6);
  EXPECT_EQ(judgeLinear({0, 0, 0}, 8, true, texelIdValue, exact).verdict, Verdict::Undefined);
}

}  // namespace
}  // namespace envmap
