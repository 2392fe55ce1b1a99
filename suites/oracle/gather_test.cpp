// textureGather's oracle (gather.hpp) and judge (gather_judge.hpp): the packed ids name their
// texels, the footprint's order is the spec's, and readbacks built to pass and to fail do.
#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "envmap/gather.hpp"
#include "envmap/probe.hpp"
#include "gather_judge.hpp"

namespace envmap {
namespace {

TEST(GatherIds, EveryComponentNamesItsTexelAlone) {
  for (int n : {1, 2, 7, 64})
    for (int c = 0; c < 4; ++c)
      for (int f = 0; f < kFaceCount; ++f)
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i) {
            const Texel t{Face(f), i, j};
            const float v = gatherId(t, c, n);
            ASSERT_EQ(decodeGatherId(v, c, n), t) << n << " " << c;
            ASSERT_NE(v, 0.0f);
          }
  EXPECT_FALSE(decodeGatherId(0.0f, 0, 64));  // a tap read as zero is no texel
  EXPECT_FALSE(decodeGatherId(2.5f, 1, 64));
  EXPECT_FALSE(decodeGatherId(NAN, 2, 64));
  // Another component's packing names another texel.
  const Texel t{Face::PosY, 3, 5};
  EXPECT_NE(decodeGatherId(gatherId(t, 0, 64), 1, 64), t);
}

TEST(AcceptGather, TheFootprintInTheSpecsOrderAndAcrossEdges) {
  // +Z at (s, t) = (0.5 + 1/8 + 1/256, 0.5): u - 1/2 = 40.25 - 0.5 .. on a 64 face.
  const glm::vec3 r(0.25f + 0.0078125f, 0.0f, 1.0f);
  const FaceCoord st = faceCoord(r, Face::PosZ);
  const int i0 = int(std::floor(st.s * 64 - 0.5)), j0 = int(std::floor(st.t * 64 - 0.5));
  const GatherAcceptance a = acceptGather(r, 64, true, LinearPrecision::strict());
  ASSERT_TRUE(a.defined);
  const std::array<Texel, 4> order = {Texel{Face::PosZ, i0, j0 + 1},
                                      Texel{Face::PosZ, i0 + 1, j0 + 1},
                                      Texel{Face::PosZ, i0 + 1, j0}, Texel{Face::PosZ, i0, j0}};
  EXPECT_EQ(a.exact.taps, order);
  EXPECT_EQ(a.exact.missing, -1);
  // Past +Z's right edge (s > 1 - 1/128): i1 comes from +X, seamless; clamped otherwise.
  const glm::vec3 e(0.999f, 0.0f, 1.0f);
  const GatherQuad seam = acceptGather(e, 64, true, LinearPrecision::strict()).exact;
  const GatherQuad clamp = acceptGather(e, 64, false, LinearPrecision::strict()).exact;
  EXPECT_EQ(seam.taps[1].face, Face::PosX);
  EXPECT_EQ(clamp.taps[1], (Texel{Face::PosZ, 63, clamp.taps[1].j}));
  // At a corner one tap does not exist.
  EXPECT_GE(
      acceptGather(glm::vec3(1.0f, 1.0f, 1.0f), 64, true, LinearPrecision::strict()).exact.missing,
      0);
}

struct GatherJudge : ::testing::Test {
  ProbeSetup setup{ProbeKind::Gather, Stage::Compute, 64, true, Method::Builtin};
  JudgeOptions opt;
  glm::vec4 in[1] = {glm::vec4(0.3f, -0.2f, 1.0f, 0.0f)};
  std::array<glm::vec4, 2> readback(const GatherQuad& q) {
    const auto [c0, c1] = gatherComponents(setup.method);
    std::array<glm::vec4, 2> out;
    for (int k = 0; k < 4; ++k) {
      out[0][k] = k == q.missing ? 0.0f : gatherId(q.taps[k], c0, setup.faceSize);
      out[1][k] = k == q.missing ? 0.0f : gatherId(q.taps[k], c1, setup.faceSize);
    }
    return out;
  }
  SampleVerdict judge(const std::array<glm::vec4, 2>& out) {
    return judgeGather(setup, in, out.data(), opt);
  }
  GatherQuad exact() {
    return acceptGather(glm::vec3(in[0]), setup.faceSize, setup.seamless, opt.linear.strict).exact;
  }
};

TEST_F(GatherJudge, TheExactFootprintPassesAndAnyOtherOrderOrComponentFails) {
  for (Method m : {Method::Builtin, Method::BlueAlpha}) {
    setup.method = m;
    EXPECT_EQ(judge(readback(exact())).verdict, Verdict::Exact);
    GatherQuad swapped = exact();
    std::swap(swapped.taps[0], swapped.taps[3]);  // (i0, j0) where (i0, j1) is due
    EXPECT_EQ(judge(readback(swapped)).failure, Failure::WrongTexel);
    auto out = readback(exact());
    std::swap(out[0], out[1]);  // the components read the other way round
    EXPECT_EQ(judge(out).verdict, Verdict::Fail);
    out = readback(exact());
    out[1].y = 0.0f;  // a tap read as zero
    EXPECT_EQ(judge(out).failure, Failure::NotATexel);
  }
}

TEST_F(GatherJudge, AtACornerTheMissingTapLiesBetweenTheThree) {
  in[0] = glm::vec4(1.0f, 1.0f, 1.0f, 0.0f);
  const GatherQuad q = exact();
  ASSERT_GE(q.missing, 0);
  auto out = readback(q);
  const auto [c0, c1] = gatherComponents(setup.method);
  const int comps[2] = {c0, c1};
  for (int o = 0; o < 2; ++o) {
    double sum = 0.0, lo = INFINITY;
    for (int k = 0; k < 4; ++k)
      if (k != q.missing) {
        const double id = gatherId(q.taps[k], comps[o], 64);
        sum += id, lo = std::min(lo, id);
      }
    out[o][q.missing] = float(sum / 3.0);
  }
  EXPECT_EQ(judge(out).verdict, Verdict::Exact);  // the average: the strict tier's
  for (int o = 0; o < 2; ++o) out[o][q.missing] = out[o][(q.missing + 1) % 4];
  EXPECT_NE(judge(out).verdict, Verdict::Fail);  // one of the three: the spec tier's
  out[0][q.missing] = 1e7f;
  EXPECT_EQ(judge(out).verdict, Verdict::Fail);
}

TEST_F(GatherJudge, SeamlessFootprintsNeedTheAdjacentFace) {
  in[0] = glm::vec4(0.999f, 0.1f, 1.0f, 0.0f);
  const GatherQuad seam = exact();
  setup.seamless = false;
  const GatherQuad clamped = exact();
  setup.seamless = true;
  EXPECT_EQ(judge(readback(seam)).verdict, Verdict::Exact);
  EXPECT_EQ(judge(readback(clamped)).verdict, Verdict::Fail);
  setup.seamless = false;
  EXPECT_EQ(judge(readback(clamped)).verdict, Verdict::Exact);
}

// The quick look settles exactly the readbacks the full verdict calls exact (and undefined
// directions), nothing else.
TEST_F(GatherJudge, TheQuickVerdictIsTheFullOne) {
  int settled = 0;
  for (int k = 0; k < 4000; ++k) {
    const float a = float(k) * 0.61803398f, b = float(k) * 0.41421356f;
    in[0] = glm::vec4(std::sin(a), std::cos(a) * std::sin(b), std::cos(a) * std::cos(b), 0.0f);
    auto out = readback(exactGather(glm::vec3(in[0]), 64, true));
    if (k % 97 == 0) in[0] = glm::vec4(NAN, 0.0f, 1.0f, 0.0f);  // undefined: settled as such
    if (k % 3 == 1) out[1].z += 1.0f;                           // another texel's id in one tap
    const std::optional<SampleVerdict> q = quickGather(setup, in, out.data(), opt);
    const SampleVerdict full = judgeGather(setup, in, out.data(), opt);
    if (q) {
      ++settled;
      ASSERT_EQ(q->verdict, full.verdict) << k;
    } else {
      ASSERT_NE(full.verdict, Verdict::Exact) << k;
    }
  }
  EXPECT_GT(settled, 2000);
}

}  // namespace
}  // namespace envmap
