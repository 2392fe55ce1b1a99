// Depth comparison's oracle (compare.hpp) and judge (compare_judge.hpp): the depth cube names
// its texels, the compare functions are the specs' table, D16's step and clamping, LINEAR's
// blend against a brute-force walk of its weights, and readbacks built to pass and to fail do.
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "compare_judge.hpp"
#include "envmap/compare.hpp"
#include "envmap/gather.hpp"
#include "envmap/probe.hpp"

namespace envmap {
namespace {

double d32(const Texel& t, int n, int layer = 0) {
  return compareDepth(t, n, TexelFormat::D32f, layer);
}

TEST(CompareDepths, EveryTexelItsOwnDepthUpToTheLargestSize) {
  for (int n : {1, 7, 64, kCompareMaxSize}) {
    std::set<uint16_t> seen;
    for (int f = 0; f < kFaceCount; ++f)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          ASSERT_TRUE(seen.insert(compareDepthCode({Face(f), i, j}, n)).second);
  }
  // Neighbours far apart: a lookup one texel off compares otherwise for most references.
  EXPECT_GT(std::fabs(d32({Face::PosZ, 5, 5}, 64) - d32({Face::PosZ, 6, 5}, 64)), 0.01);
  // D16 uploads the whole number the D32F value stands for.
  const std::vector<float> red = {float(d32({Face::PosX, 3, 0}, 64)), 0, 0, 1};
  const std::vector<uint8_t> bytes = packTexels(red, TexelFormat::D16);
  EXPECT_EQ(bytes[0] | bytes[1] << 8, compareDepthCode({Face::PosX, 3, 0}, 64));
}

TEST(ComparePasses, TheSpecsTable) {
  // (D_ref < D_t, =, >) for each function, as GL 4.6 §8.23.1 and Vulkan's compareOp list them.
  const bool table[kCompareOpCount][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0},
                                          {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
  for (int o = 0; o < kCompareOpCount; ++o) {
    EXPECT_EQ(comparePasses(CompareOp(o), 0.25, 0.5), table[o][0]) << compareOpName(CompareOp(o));
    EXPECT_EQ(comparePasses(CompareOp(o), 0.5, 0.5), table[o][1]) << compareOpName(CompareOp(o));
    EXPECT_EQ(comparePasses(CompareOp(o), 0.75, 0.5), table[o][2]) << compareOpName(CompareOp(o));
    EXPECT_EQ(compareOpFromName(compareOpName(CompareOp(o))), CompareOp(o));
  }
}

TEST(CompareResults, FloatExactFixedPointWithinOneStepAndClamped) {
  const DepthFormat f32{0}, f16{16};
  const double d = 1000.0 / 65535.0;
  const float at = float(d);
  EXPECT_EQ(compareResults(CompareOp::Equal, at, double(at), f32), 2);  // 1 only
  EXPECT_EQ(compareResults(CompareOp::Equal, std::nextafter(at, 1.0f), double(at), f32), 1);
  // D16: within a step either way, both; one step away, exact arithmetic decides.
  EXPECT_EQ(compareResults(CompareOp::Equal, at, d, f16), 3);
  EXPECT_EQ(compareResults(CompareOp::Less, float(d + 0.5 / 65535.0), d, f16), 3);
  EXPECT_EQ(compareResults(CompareOp::Equal, float(d + 1.5 / 65535.0), d, f16), 1);
  EXPECT_EQ(compareResults(CompareOp::LessOrEqual, float(d - 1.5 / 65535.0), d, f16), 2);
  EXPECT_EQ(compareResults(CompareOp::Equal, 0.0f, 0.0, f16), 2);  // the ends are exact
  EXPECT_EQ(compareResults(CompareOp::Less, 1.0f, 1.0, f16), 1);
  // Fixed point clamps the reference to [0, 1]; float does not (GL 4.6 §8.23.1).
  EXPECT_EQ(compareResults(CompareOp::GreaterOrEqual, -0.5f, 0.0, f16), 2);
  EXPECT_EQ(compareResults(CompareOp::GreaterOrEqual, -0.5f, 0.0, f32), 1);
  EXPECT_EQ(compareResults(CompareOp::LessOrEqual, INFINITY, 1.0, f16), 2);
  EXPECT_EQ(compareResults(CompareOp::LessOrEqual, INFINITY, 1.0, f32), 1);
  // A denormal reference may arrive as zero.
  EXPECT_EQ(compareResults(CompareOp::LessOrEqual, 1e-45f, 0.0, f32), 3);
  // NEVER and ALWAYS whatever the reference.
  EXPECT_EQ(compareResults(CompareOp::Never, at, d, f16), 1);
  EXPECT_EQ(compareResults(CompareOp::Always, at, d, f16), 2);
}

TEST(AcceptCompareNearest, TheFetchedTexelsComparisons) {
  const int n = 64;
  const glm::vec3 inside(0.3f, -0.2f, 1.0f);  // well inside a +Z texel
  const Texel t = nearestTexel(inside, n);
  const float ref = float(d32(t, n));
  const LookupPrecision p = LookupPrecision::spec();
  EXPECT_EQ(acceptCompareNearest(inside, ref, n, CompareOp::Equal, {0}, d32, p), 2);
  EXPECT_EQ(acceptCompareNearest(inside, ref, n, CompareOp::NotEqual, {0}, d32, p), 1);
  // On a texel boundary both texels may be fetched: EQUAL to one of them may give 0 or 1.
  const float boundary = float(2.0 * 40 / n - 1.0);  // s = 40/64 exactly
  const glm::vec3 edge(boundary, -0.2f, 1.0f);
  const Texel a = nearestTexel(edge, n);
  EXPECT_EQ(acceptCompareNearest(edge, float(d32(a, n)), n, CompareOp::Equal, {0}, d32, p), 3);
  EXPECT_EQ(acceptCompareNearest(glm::vec3(0.0f), ref, n, CompareOp::Equal, {0}, d32, p), 0);
}

// LINEAR's strict interval against a brute-force walk: every weight pair on a fine grid of the
// coordinate's error box of each reachable quad, blended; the interval holds them all and no
// more than the slack beyond them.
TEST(AcceptCompareLinear, HoldsEveryBlendOfItsWeightsAndNoMore) {
  const int n = 16;
  const LinearPrecision p = LinearPrecision::strict();
  for (uint64_t k = 0; k < 200; ++k) {
    const double a = std::sin(double(k) * 12.9898) * 0.9, b = std::cos(double(k) * 78.233) * 0.9;
    const glm::vec3 r(float(a), float(b), 1.0f);  // on +Z, away from its edges
    const float ref = float(0.5 + 0.4 * std::sin(double(k)));
    const CompareInterval in =
        acceptCompareLinear(r, ref, n, true, CompareOp::LessOrEqual, {0}, d32, p, true);
    ASSERT_TRUE(in.defined);
    const double exact = exactCompareLinear(r, ref, n, true, CompareOp::LessOrEqual, {0}, d32);
    EXPECT_GE(exact, in.lo);
    EXPECT_LE(exact, in.hi);
    double lo = INFINITY, hi = -INFINITY;
    const double e = p.coordError * n + p.weightError;
    const FaceCoord st = faceCoord(r, Face::PosZ);
    const double u = st.s * n - 0.5, v = st.t * n - 0.5;
    for (int s = 0; s <= 64; ++s)
      for (int t = 0; t <= 64; ++t) {
        const double uu = u - e + 2.0 * e * s / 64, vv = v - e + 2.0 * e * t / 64;
        const int i0 = int(std::floor(uu)), j0 = int(std::floor(vv));
        const double al = uu - i0, be = vv - j0;
        auto c = [&](int i, int j) {
          return comparePasses(CompareOp::LessOrEqual, ref, d32({Face::PosZ, i, j}, n)) ? 1.0 : 0.0;
        };
        const double blend = (1 - al) * (1 - be) * c(i0, j0) + al * (1 - be) * c(i0 + 1, j0) +
                             (1 - al) * be * c(i0, j0 + 1) + al * be * c(i0 + 1, j0 + 1);
        lo = std::min(lo, blend), hi = std::max(hi, blend);
      }
    EXPECT_LE(in.lo, lo + 1e-12) << k;
    EXPECT_GE(in.hi, hi - 1e-12) << k;
    EXPECT_GE(in.lo, lo - 2.0 * e - 1e-6) << k;  // no looser than the box's reach
    EXPECT_LE(in.hi, hi + 2.0 * e + 1e-6) << k;
  }
}

struct CompareJudge : ::testing::Test {
  ProbeSetup setup{ProbeKind::Compare, Stage::Compute,   64, true,
                   Method::Builtin,    TexelFormat::D32f};
  JudgeOptions opt;
  SampleVerdict judge(const glm::vec3& d, float ref, float got) {
    const glm::vec4 in(d, ref), out(got, 0.0f, 0.0f, 0.0f);
    return judgeCompare(setup, &in, &out, opt);
  }
};

TEST_F(CompareJudge, TheRightTexelPassesItsNeighbourAndTheWrongFunctionFail) {
  setup.compare = CompareOp::Equal;
  const glm::vec3 d(0.3f, -0.2f, 1.0f);
  const Texel t = nearestTexel(d, 64);
  const float ref = float(d32(t, 64));
  EXPECT_EQ(judge(d, ref, 1.0f).verdict, Verdict::Exact);
  // What a lookup of the neighbouring texel (or NOTEQUAL) returns.
  const SampleVerdict off = judge(d, ref, 0.0f);
  EXPECT_EQ(off.verdict, Verdict::Fail);
  EXPECT_EQ(off.failure, Failure::WrongCompare);
  EXPECT_EQ(judge(d, ref, NAN).failure, Failure::NanInf);
  EXPECT_EQ(judge(d, ref, 0.5f).verdict, Verdict::Fail);  // NEAREST returns 0 or 1
  EXPECT_EQ(judge(glm::vec3(0.0f), ref, 0.5f).verdict, Verdict::Undefined);
}

TEST_F(CompareJudge, LinearWithinTheFootprintsRangeButOffTheBlendIsAQualityWarning) {
  setup.kind = ProbeKind::CompareLinear;
  setup.compare = CompareOp::LessOrEqual;
  // Find a direction whose footprint compares both ways, then return the fraction of passes
  // (an unweighted percentage-closer filter, which GL allows) and a value beyond every tap.
  for (uint64_t k = 0; k < 1000; ++k) {
    const glm::vec3 d(float(0.8 * std::sin(double(k))), float(0.8 * std::cos(3.0 * k)), 1.0f);
    const float ref = 0.5f;
    const CompareInterval s =
        acceptCompareLinear(d, ref, 64, true, setup.compare, {0}, d32, opt.linear.strict, true);
    const double exact = exactCompareLinear(d, ref, 64, true, setup.compare, {0}, d32);
    if (s.hi - s.lo > 0.1 || exact < 0.3 || exact > 0.7) continue;
    EXPECT_EQ(judge(d, ref, float(exact)).verdict, Verdict::Exact);
    const float off = float(exact < 0.5 ? exact + 0.25 : exact - 0.25);
    EXPECT_EQ(judge(d, ref, off).verdict, Verdict::QualityWarning) << k;
    EXPECT_EQ(judge(d, ref, 1.5f).verdict, Verdict::Fail);
    return;
  }
  FAIL() << "no footprint that compares both ways";
}

TEST_F(CompareJudge, GatherEachTapItsOwnComparisonAndTheCornerTapBetween) {
  setup.method = Method::Gather;
  setup.compare = CompareOp::LessOrEqual;
  const glm::vec3 d(0.3f, -0.2f, 1.0f);
  const GatherQuad q = exactGather(d, 64, true);
  const float ref = float(d32(q.taps[1], 64));  // tap 1 passes at its own depth
  glm::vec4 exact;
  for (int k = 0; k < 4; ++k) exact[k] = ref <= d32(q.taps[k], 64) ? 1.0f : 0.0f;
  const glm::vec4 in(d, ref);
  EXPECT_EQ(judgeCompare(setup, &in, &exact, opt).verdict, Verdict::Exact);
  for (int k = 0; k < 4; ++k) {  // any one tap compared otherwise fails
    glm::vec4 bad = exact;
    bad[k] = 1.0f - bad[k];
    const SampleVerdict v = judgeCompare(setup, &in, &bad, opt);
    EXPECT_EQ(v.verdict, Verdict::Fail) << k;
    EXPECT_EQ(v.failure, Failure::WrongCompare) << k;
  }
  // At a corner the missing tap is the average of the three (strict) or between them (spec).
  const glm::vec3 c(1.0f, 1.0f, 1.0f);
  const GatherQuad cq = exactGather(c, 64, true);
  ASSERT_GE(cq.missing, 0);
  const glm::vec4 at(c, 0.5f);
  glm::vec4 taps;
  float sum = 0.0f;
  for (int k = 0; k < 4; ++k)
    if (k != cq.missing) sum += taps[k] = 0.5f <= d32(cq.taps[k], 64) ? 1.0f : 0.0f;
  if (sum == 0.0f || sum == 3.0f) GTEST_SKIP() << "the corner's three taps compare alike";
  taps[cq.missing] = sum / 3.0f;
  EXPECT_EQ(judgeCompare(setup, &at, &taps, opt).verdict, Verdict::Exact);
  taps[cq.missing] = 1.0f;  // one of the three: the spec tier's, a quality warning
  EXPECT_EQ(judgeCompare(setup, &at, &taps, opt).verdict, Verdict::QualityWarning);
}

}  // namespace
}  // namespace envmap
