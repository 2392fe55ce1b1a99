// Face selection, face coordinates and NEAREST texel acceptance (oracles/cube.hpp).
#include <cmath>
#include <utility>

#include <gtest/gtest.h>

#include "envmap/cube.hpp"
#include "envmap/float_bits.hpp"

namespace envmap {
namespace {

struct FaceRowCase {
  const char* name;
  glm::vec3 r;
  Face face;
  double s, t;
};

// One off-centre direction per row of Table 8.19, s and t worked out by hand from the row.
const FaceRowCase kFaceRows[] = {
    {"PosX", {1.0f, 0.5f, 0.25f}, Face::PosX, 0.375, 0.25},   // sc = -rz, tc = -ry
    {"NegX", {-1.0f, 0.5f, 0.25f}, Face::NegX, 0.625, 0.25},  // sc = +rz, tc = -ry
    {"PosY", {0.25f, 1.0f, 0.5f}, Face::PosY, 0.625, 0.75},   // sc = +rx, tc = +rz
    {"NegY", {0.25f, -1.0f, 0.5f}, Face::NegY, 0.625, 0.25},  // sc = +rx, tc = -rz
    {"PosZ", {0.25f, 0.5f, 1.0f}, Face::PosZ, 0.625, 0.25},   // sc = +rx, tc = -ry
    {"NegZ", {0.25f, 0.5f, -1.0f}, Face::NegZ, 0.375, 0.25},  // sc = -rx, tc = -ry
};

void PrintTo(const FaceRowCase& c, std::ostream* os) {
  *os << c.name;
}

class FaceTableTest : public testing::TestWithParam<FaceRowCase> {};

TEST_P(FaceTableTest, RowGivesFaceAndCoordinates) {
  const FaceRowCase& c = GetParam();
  EXPECT_EQ(selectFace(c.r), c.face);
  EXPECT_EQ(tiedFaces(c.r).str(), faceName(c.face));
  const FaceCoord st = faceCoord(c.r, c.face);
  EXPECT_EQ(st.s, c.s);
  EXPECT_EQ(st.t, c.t);
}

TEST_P(FaceTableTest, FaceCentreIsHalfHalf) {
  const Face f = GetParam().face;
  glm::vec3 r(0.0f);
  r[axisOf(f)] = (int(f) % 2) ? -3.0f : 3.0f;
  EXPECT_EQ(selectFace(r), f);
  EXPECT_EQ(faceCoord(r, f).s, 0.5);
  EXPECT_EQ(faceCoord(r, f).t, 0.5);
}

INSTANTIATE_TEST_SUITE_P(Table8_19, FaceTableTest, testing::ValuesIn(kFaceRows),
                         [](const auto& info) { return std::string(info.param.name); });

// The seed's worked example. By the spec table R = (-4, 3, -1) selects -X with sc = +rz = -1,
// tc = -ry = -3, |ma| = 4: s = 0.375, t = 0.125. The lecture's simplified "s = 1/2 + 1/2 y,
// t = 1/2 + 1/2 z" (on the normalized (-1, 0.75, -0.25)) gives 0.875, 0.375: it ignores the
// face orientation of Table 8.19, so the spec result is pinned here.
TEST(SeedExample, MinusFourThreeMinusOne) {
  const glm::vec3 r(-4.0f, 3.0f, -1.0f);
  ASSERT_EQ(selectFace(r), Face::NegX);
  const FaceCoord st = faceCoord(r, Face::NegX);
  EXPECT_EQ(st.s, 0.375);
  EXPECT_EQ(st.t, 0.125);
  EXPECT_NE(st.s, 0.875);
  EXPECT_EQ(nearestTexel(r, 8), (Texel{Face::NegX, 3, 1}));
}

// Every one of the 12 edges: the two tied faces are candidates, the Vulkan rule picks the
// higher-priority axis (z over y over x).
TEST(FaceTies, EveryEdge) {
  int edges = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b)
      for (int sa = 0; sa < 2; ++sa)
        for (int sb = 0; sb < 2; ++sb) {
          glm::vec3 r(0.3f);
          r[a] = sa ? -1.0f : 1.0f;
          r[b] = sb ? -1.0f : 1.0f;
          FaceSet want;
          want.add(faceOn(a, sa));
          want.add(faceOn(b, sb));
          EXPECT_EQ(tiedFaces(r).bits, want.bits) << r.x << " " << r.y << " " << r.z;
          EXPECT_EQ(selectFace(r), faceOn(b, sb)) << "b > a wins";
          ++edges;
        }
  EXPECT_EQ(edges, 12);
}

TEST(FaceTies, EveryCornerSelectsZ) {
  for (int c = 0; c < 8; ++c) {
    const glm::vec3 r(c & 1 ? -2.0f : 2.0f, c & 2 ? -2.0f : 2.0f, c & 4 ? -2.0f : 2.0f);
    EXPECT_EQ(selectFace(r), faceOn(2, c & 4));
    EXPECT_EQ(tiedFaces(r).size(), 3);
    const FaceCoord st = faceCoord(r, selectFace(r));
    EXPECT_TRUE((st.s == 0.0 || st.s == 1.0) && (st.t == 0.0 || st.t == 1.0));
  }
}

TEST(FaceTies, SignBitPicksTheFace) {
  EXPECT_EQ(selectFace({0.0f, 0.0f, -0.0f}), Face::NegZ);  // -0.0 is negative
  EXPECT_EQ(selectFace({0.0f, 0.0f, 0.0f}), Face::PosZ);
  EXPECT_EQ(selectFace({-0.0f, -0.0f, -0.0f}), Face::NegZ);
  EXPECT_EQ(selectFace({2.0f, -0.0f, 0.0f}), Face::PosX);
  EXPECT_EQ(faceCoord({2.0f, -0.0f, 0.0f}, Face::PosX).t, 0.5);
  EXPECT_FALSE(isDefinedDirection({0.0f, 0.0f, -0.0f}));  // the zero vector: undefined lookup
}

TEST(Directions, UndefinedInputs) {
  EXPECT_FALSE(isDefinedDirection({NAN, 1.0f, 0.0f}));
  EXPECT_FALSE(isDefinedDirection({INFINITY, 1.0f, 0.0f}));
  EXPECT_FALSE(isDefinedDirection({1e-40f, -1e-41f, 0.0f}));  // all denormal: may flush to 0
  EXPECT_TRUE(isDefinedDirection({1.2e-38f, 1e-40f, 0.0f}));  // major axis normal
  EXPECT_EQ(judgeLookup({0.0f, 0.0f, 0.0f}, 4, {Face::PosZ, 0, 0}).verdict, Verdict::Undefined);
}

TEST(Nearest, FloorAndClampToEdge) {
  EXPECT_EQ(nearestIndex(0.0, 4), 0);
  EXPECT_EQ(nearestIndex(0.375, 4), 1);
  EXPECT_EQ(nearestIndex(0.5, 4), 2);  // exactly on a boundary: floor takes the upper texel
  EXPECT_EQ(nearestIndex(1.0, 4), 3);  // s = 1 clamps to the last texel
  EXPECT_EQ(nearestIndex(-1e-9, 4), 0);
  EXPECT_EQ(nearestIndex(0.7, 1), 0);
}

// r = (0, 0, 1) on a 2x2 face sits exactly on the boundary of all four texels.
TEST(LookupAcceptance, TexelBoundaryAllowsBothSides) {
  const glm::vec3 r(0.0f, 0.0f, 1.0f);
  EXPECT_EQ(nearestTexel(r, 2), (Texel{Face::PosZ, 1, 1}));
  EXPECT_EQ(judgeLookup(r, 2, {Face::PosZ, 1, 1}).verdict, Verdict::Exact);
  const LookupVerdict alt = judgeLookup(r, 2, {Face::PosZ, 0, 1});
  EXPECT_EQ(alt.verdict, Verdict::Allowed);
  EXPECT_EQ(alt.texelDistance, 0.0);
  EXPECT_EQ(judgeLookup(r, 2, {Face::PosZ, 0, 0}).verdict, Verdict::Allowed);
  EXPECT_EQ(judgeLookup(r, 2, {Face::NegZ, 1, 1}).verdict, Verdict::Fail);
  EXPECT_EQ(judgeLookup(r, 64, {Face::PosZ, 30, 32}).verdict, Verdict::Fail);
}

// A verdict carries the acceptance sets it was decided on (both tiers, as acceptLookup builds
// them), so that the diagnosis and the evidence read them; none where the reference settled it.
TEST(LookupAcceptance, AVerdictCarriesTheSetsItWasDecidedOn) {
  auto same = [](const LookupAcceptance& a, const LookupAcceptance& b) {
    bool eq = a.defined == b.defined && a.reference == b.reference && a.rangeCount == b.rangeCount;
    for (int k = 0; eq && k < a.rangeCount; ++k)
      eq = a.ranges[k].face == b.ranges[k].face && a.ranges[k].i0 == b.ranges[k].i0 &&
           a.ranges[k].i1 == b.ranges[k].i1 && a.ranges[k].j0 == b.ranges[k].j0 &&
           a.ranges[k].j1 == b.ranges[k].j1;
    return eq;
  };
  const glm::vec3 corner(1.0f, 1.0f, 1.0f), edge(0.0f, 0.0f, 1.0f);
  for (const auto& [r, got] :
       {std::pair{edge, Texel{Face::PosZ, 0, 1}}, std::pair{edge, Texel{Face::NegZ, 1, 1}},
        std::pair{corner, Texel{Face::PosY, 1, 0}}}) {
    const LookupVerdict v = judgeLookup(r, 2, got);
    ASSERT_NE(v.verdict, Verdict::Exact);
    const Tiers<LookupPrecision> tiers;
    EXPECT_TRUE(same(v.answer.strict, acceptLookup(r, 2, tiers.strict)));
    EXPECT_TRUE(same(v.answer.spec, acceptLookup(r, 2, tiers.spec)));
    EXPECT_TRUE(v.answer.spec.defined);
  }
  EXPECT_FALSE(judgeLookup(edge, 2, {Face::PosZ, 1, 1}).answer.spec.defined);  // exact
  EXPECT_FALSE(judgeLookup({0.0f, 0.0f, 0.0f}, 2, {Face::PosZ, 0, 0}).answer.spec.defined);
}

// A coordinate 0.01 texels from a boundary: beyond the strict tier (2^-16 texels at size 64),
// inside the spec tier (2^-14 + 2^-4 texels with 4 sub-texel bits); 0.1 texels is beyond both.
TEST(LookupAcceptance, TiersOfTexelError) {
  const int size = 64;
  auto at = [](double u) {  // +Z face: s = (rx + 1) / 2
    return glm::vec3(float(2.0 * u / 64 - 1.0), 0.001f, 1.0f);
  };
  const LookupVerdict near = judgeLookup(at(32.01), size, {Face::PosZ, 31, 31});
  EXPECT_EQ(near.verdict, Verdict::QualityWarning);
  EXPECT_NEAR(near.texelDistance, 0.01, 1e-5);
  EXPECT_LT(near.boundUnits, 1.0);
  const LookupVerdict far = judgeLookup(at(32.1), size, {Face::PosZ, 31, 31});
  EXPECT_EQ(far.verdict, Verdict::Fail);
  EXPECT_GT(far.boundUnits, 1.0);
  EXPECT_EQ(judgeLookup(at(32.1), size, {Face::PosZ, 32, 31}).verdict, Verdict::Exact);
}

// |ry| within 2^-21 of |rx|: only the spec tier lets the sampler take +Y.
TEST(LookupAcceptance, FaceTiedWithinPrecision) {
  const glm::vec3 r(1.0f, 1.0f - 0x1p-21f, 0.0f);
  const int size = 4;
  ASSERT_EQ(selectFace(r), Face::PosX);
  EXPECT_EQ(tiedFaces(r).str(), "+X");
  EXPECT_EQ(acceptLookup(r, size, LookupPrecision::spec()).faces.str(), "+X|+Y");
  const Texel edge{Face::PosY, 3, 2};  // s > 1 clamps to the last column, t = 0.5
  const LookupVerdict v = judgeLookup(r, size, edge);
  EXPECT_EQ(v.verdict, Verdict::QualityWarning);
  EXPECT_NEAR(v.boundUnits, 0.5, 1e-6);  // gap 2^-21 of the spec tier's 2^-20
  EXPECT_EQ(judgeLookup(r, size, {Face::PosY, 0, 2}).verdict, Verdict::Fail);
  EXPECT_EQ(judgeLookup({1.0f, 1.0f, 0.0f}, size, {Face::PosX, 2, 0}).verdict, Verdict::Allowed);
}

TEST(FaceNames, RoundTrip) {
  for (int f = 0; f < kFaceCount; ++f) EXPECT_EQ(faceFromName(faceName(Face(f))), Face(f));
  EXPECT_FALSE(faceFromName("X"));
}

}  // namespace
}  // namespace envmap
