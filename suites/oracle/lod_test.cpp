// Level of detail (oracles/lod.hpp) and the mip probe's judge (suites/harness/mip_judge.hpp),
// each against an evaluation written another way: face derivatives against central differences
// of the face coordinates in long double, level sets against a dense sweep of lambda through
// GL 4.6 §8.14.3's own formulas, and the judge against readbacks built to pass or fail.
#include <array>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "envmap/linear.hpp"
#include "envmap/lod.hpp"
#include "harness/mip_judge.hpp"

namespace envmap {
namespace {

// s, t of direction r on face f in long double (Table 8.19 through cube.hpp's faceCoord is
// double; this is the same table read from faceAxes, in another precision).
std::pair<long double, long double> st(const long double r[3], Face f) {
  const FaceAxes a = faceAxes(f);
  const long double rc = a.rSign * r[axisOf(f)];
  return {0.5L * (a.sSign * r[a.sAxis] / rc + 1.0L), 0.5L * (a.tSign * r[a.tAxis] / rc + 1.0L)};
}

TEST(FaceDerivatives, MatchCentralDifferencesOnEveryFace) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int n = 0; n < 4000; ++n) {
    const glm::vec3 dir(u(rng), u(rng), u(rng)), g(u(rng), u(rng), u(rng));
    if (!isDefinedDirection(dir)) continue;
    const Face f = selectFace(dir);
    const FaceDerivatives d = faceDerivatives(dir, g, glm::vec3(0.0f), f);
    const long double h = 1e-7L;
    long double p[3], m[3];
    for (int c = 0; c < 3; ++c) p[c] = dir[c] + h * g[c], m[c] = dir[c] - h * g[c];
    const auto [sp, tp] = st(p, f);
    const auto [sm, tm] = st(m, f);
    const long double ds = (sp - sm) / (2 * h), dt = (tp - tm) / (2 * h);
    const double scale = 1.0 + std::fabs(double(ds)) + std::fabs(double(dt));
    EXPECT_NEAR(d.sx, double(ds), 1e-6 * scale) << n;
    EXPECT_NEAR(d.tx, double(dt), 1e-6 * scale) << n;
    EXPECT_EQ(d.sy, 0.0);
  }
}

// GL 4.6 §8.14.3, NEAREST_MIPMAP_NEAREST: d = base for lambda <= 1/2; ceil(base + lambda +
// 1/2) - 1 up to q + 1/2; q past it. LINEAR: d' = base + lambda clamped to [base, q].
int glNearestLevel(double lambda, int base, int q) {
  if (lambda <= 0.5) return base;
  if (base + lambda <= q + 0.5) return int(std::ceil(base + lambda + 0.5)) - 1;
  return q;
}

TEST(AcceptMip, LevelSetsHoldEveryLevelOfTheLambdaWindowAndNoOther) {
  for (const bool linear : {false, true})
    for (const auto& [base, top] : {std::pair{0, 6}, {2, 4}, {0, 2}})
      for (double lambda = -2.0; lambda <= 9.0; lambda += 0.03125) {
        MipSampler s{64, base, top, -1000.0, 1000.0, linear};
        LodQuery q;
        q.dir = {0.3f, -0.2f, 1.0f};
        q.explicitLod = true;
        q.lod = float(lambda);
        const LodPrecision p = LodPrecision::spec(4);
        const MipAcceptance a = acceptMip(q, Face::PosZ, s, p);
        ASSERT_TRUE(a.defined);
        int lo = 1000, hi = -1;
        double dlo = 1e9, dhi = -1e9;
        for (int k = -256; k <= 256; ++k) {  // the window lambda +- 2^-4, densely
          const double l = double(q.lod) + p.lodError * k / 256.0;
          // base + clamp(lambda, 0, top - base): lambda's share past the base level
          const double dl = base + std::clamp(l, 0.0, double(top - base));
          // GL's rounding, and Vulkan's alternative floor(d' + 1/2) at a tie
          const int d = glNearestLevel(l, base, top);
          const int alt = std::min(top, int(std::floor(dl + 0.5)));
          lo = std::min({lo, d, alt}), hi = std::max({hi, d, alt});
          dlo = std::min(dlo, dl), dhi = std::max(dhi, dl);
        }
        if (!linear) {
          EXPECT_EQ(a.levelLo, lo) << lambda << " " << base << " " << top;
          EXPECT_EQ(a.levelHi, hi) << lambda << " " << base << " " << top;
        } else {
          EXPECT_NEAR(a.dLo, std::max(double(base), dlo - p.fractionStep), 1e-12) << lambda;
          EXPECT_NEAR(a.dHi, std::min(double(top), dhi + p.fractionStep), 1e-12) << lambda;
        }
      }
}

TEST(AcceptMip, ClampsAndUndefinedInputs) {
  MipSampler s{64, 0, 6, 1.25, 3.5, true};
  LodQuery q;
  q.dir = {0.0f, 0.0f, 1.0f};
  q.explicitLod = true;
  for (float l : {-INFINITY, -5.0f, 1.0f}) {
    q.lod = l;
    const MipAcceptance a = acceptMip(q, Face::PosZ, s, LodPrecision::strict());
    EXPECT_DOUBLE_EQ(a.exactD, 1.25) << l;  // the sampler's min LOD
  }
  for (float l : {4.0f, 1e30f, INFINITY}) {
    q.lod = l;
    EXPECT_DOUBLE_EQ(acceptMip(q, Face::PosZ, s, LodPrecision::strict()).exactD, 3.5) << l;
  }
  q.lod = NAN;
  EXPECT_FALSE(acceptMip(q, Face::PosZ, s, LodPrecision::strict()).defined);
  q.explicitLod = false;
  q.dPdx = {INFINITY, 0.0f, 0.0f};
  EXPECT_FALSE(acceptMip(q, Face::PosZ, s, LodPrecision::strict()).defined);
  q.dPdx = {0.0f, 0.0f, 0.0f};  // a point footprint: lambda -inf, the min LOD
  EXPECT_DOUBLE_EQ(acceptMip(q, Face::PosZ, s, LodPrecision::strict()).exactD, 1.25);
}

// Every approximation of rho the rule allows (the lengths, the max-norm, sqrt(2) times the sum,
// and blends of them, all continuous and monotonic) gives a level coordinate in the spec window.
TEST(AcceptMip, GradientWindowHoldsEveryAllowedRho) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const MipSampler s{64, 0, 6, -1000.0, 1000.0, true};
  for (int n = 0; n < 2000; ++n) {
    LodQuery q;
    q.dir = {u(rng), u(rng), u(rng)};
    if (!isDefinedDirection(q.dir)) continue;
    const float scale = std::exp2(6.0f * u(rng) - 4.0f);
    q.dPdx = scale * glm::vec3(u(rng), u(rng), u(rng));
    q.dPdy = scale * glm::vec3(u(rng), u(rng), u(rng));
    const Face f = selectFace(q.dir);
    const MipAcceptance a = acceptMip(q, f, s, LodPrecision::spec(4));
    const FaceDerivatives d = faceDerivatives(q.dir, q.dPdx, q.dPdy, f);
    const double ux = std::fabs(d.sx) * 64, vx = std::fabs(d.tx) * 64;
    const double uy = std::fabs(d.sy) * 64, vy = std::fabs(d.ty) * 64;
    for (double w : {0.0, 0.3, 1.0}) {
      auto rho = [&](double a1, double b1) {
        const double lo = std::max(a1, b1), hi = std::sqrt(2.0) * (a1 + b1);
        return lo + w * (hi - lo);
      };
      for (double r :
           {std::max(rho(ux, vx), rho(uy, vy)), std::max(std::hypot(ux, vx), std::hypot(uy, vy))}) {
        const double dl = std::clamp(std::log2(r), 0.0, 6.0);
        EXPECT_LE(a.dLo, dl + 1e-9) << n;
        EXPECT_GE(a.dHi, dl - 1e-9) << n;
      }
    }
  }
}

// The judge: readbacks built from the chain's own texel ids pass or fail as they should.
struct MipJudge : ::testing::Test {
  ProbeSetup setup{ProbeKind::Mip, Stage::Compute, 64, true, Method::Lod};
  JudgeOptions opt;
  glm::vec4 in[3] = {glm::vec4(0.3f, -0.2f, 1.0f, 2.25f), glm::vec4(0.0f), glm::vec4(0.0f)};
  glm::vec4 texelAt(int level) {  // the exact texel of the direction at `level`
    const Texel t = nearestTexel(glm::vec3(in[0]), std::max(1, 64 >> level));
    return {float(t.face), float(t.i), float(t.j), float(level)};
  }
  SampleVerdict judge(const glm::vec4& got) { return judgeMip(setup, in, &got, opt); }
};

TEST_F(MipJudge, NearestLevelsPassTheRightLevelAndFailTheOthers) {
  setup.mip = {7};
  EXPECT_EQ(judge(texelAt(2)).verdict, Verdict::Exact);  // lambda 2.25: level 2
  const SampleVerdict wrong = judge(texelAt(4));
  EXPECT_EQ(wrong.verdict, Verdict::Fail);
  EXPECT_EQ(wrong.failure, Failure::WrongLevel);
  EXPECT_EQ(judge(texelAt(0)).failure, Failure::BaseLevelOnly);
  glm::vec4 off = texelAt(2);
  off.y += 3.0f;  // three texels off at the right level
  EXPECT_EQ(judge(off).failure, Failure::WrongTexel);
}

TEST_F(MipJudge, LinearLevelsNeedTheBlendOfTheSameCoordinate) {
  setup.mip = {7, 0, 1000, -1000.0f, 1000.0f, true};
  const glm::vec4 blend = 0.75f * texelAt(2) + 0.25f * texelAt(3);
  EXPECT_NE(judge(blend).verdict, Verdict::Fail);
  const SampleVerdict one = judge(texelAt(2));
  EXPECT_EQ(one.verdict, Verdict::Fail);
  EXPECT_EQ(one.failure, Failure::Unblended);
  glm::vec4 unrelated = blend;  // the right weights, a coarser texel from another place
  unrelated.y = 0.75f * texelAt(2).y + 0.25f * (texelAt(3).y + 4.0f);
  EXPECT_EQ(judge(unrelated).failure, Failure::WrongTexel);
  in[0].w = NAN;  // undefined: never judged
  EXPECT_EQ(judge(blend).verdict, Verdict::Undefined);
}

// The bias adds to lambda before the LOD clamps (GL 4.6 §8.14.1; Vulkan "LOD Operation"), the
// sampler's and the shader's together; past +-2 any limit from 2 to the sum is allowed.
TEST(AcceptMip, BiasAddsBeforeTheClamps) {
  MipSampler s{64, 0, 6, -1000.0, 1000.0, true, 1.5};
  LodQuery q;
  q.dir = {0.0f, 0.0f, 1.0f};
  q.explicitLod = true;
  q.lod = 1.0f;
  EXPECT_DOUBLE_EQ(acceptMip(q, Face::PosZ, s, LodPrecision::strict()).exactD, 2.5);
  q.bias = -0.25f;  // the shader's bias adds to the sampler's
  EXPECT_DOUBLE_EQ(acceptMip(q, Face::PosZ, s, LodPrecision::strict()).exactD, 2.25);
  s.maxLod = 3.5, s.bias = 2.0, q.bias = 0.0f, q.lod = 3.0f;  // 3 + 2, then clamped: 3.5, not 5
  EXPECT_DOUBLE_EQ(acceptMip(q, Face::PosZ, s, LodPrecision::strict()).exactD, 3.5);
  s.maxLod = 1000.0, s.bias = 0.0, q.lod = 0.0f, q.bias = 5.0f;  // the limit may be 2 .. 5
  const MipAcceptance a = acceptMip(q, Face::PosZ, s, LodPrecision::strict());
  EXPECT_LE(a.dLo, 2.0);
  EXPECT_GE(a.dHi, 5.0);
  EXPECT_GT(a.dLo, 1.9);
  EXPECT_LT(a.dHi, 5.1);
  q.bias = NAN;
  EXPECT_FALSE(acceptMip(q, Face::PosZ, s, LodPrecision::strict()).defined);
}

// textureQueryLod's (x, y): x the level accessed relative to the base, clamped and (NEAREST)
// rounded; y lambda' relative to the base, not clamped.
TEST_F(MipJudge, QueryLodReportsTheLevelAccessedAndTheUnclampedLambda) {
  setup.method = Method::QueryLod;
  setup.stage = Stage::Fragment;
  // A quad on +Z at distance 1: P = (0.25, 0.125, 1) + a dx + b dy with dx, dy 2^-5 along x and
  // y, so ds/dx = dt/dy = 2^-6 and rho = 2^-6 * 64 = 1 at base level 0: lambda 0.
  in[0] = glm::vec4(0.25f, 0.125f, 1.0f, 0.0f);
  in[1] = glm::vec4(0x1p-5f, 0.0f, 0.0f, 0.0f);
  in[2] = glm::vec4(0.0f, 0x1p-5f, 0.0f, 0.0f);
  setup.mip = {7, 1, 1000, -1000.0f, 1000.0f, true};  // base level 1 (32 x 32): lambda -1
  auto query = [&](float x, float y) {
    return judgeMip(setup, in, std::array{glm::vec4(x, y, 0, 0)}.data(), opt);
  };
  EXPECT_NE(query(0.0f, -1.0f).verdict, Verdict::Fail);  // clamped to the base; y not clamped
  EXPECT_EQ(query(0.0f, 0.0f).failure, Failure::WrongLod);
  EXPECT_EQ(query(1.0f, -1.0f).failure, Failure::WrongLevel);           // x is relative to the base
  setup.mip.base = 0, setup.mip.bias = 2.25f, setup.mip.maxLod = 2.0f;  // lambda' 2.25, x 2
  EXPECT_NE(query(2.0f, 2.25f).verdict, Verdict::Fail);
  EXPECT_EQ(query(2.25f, 2.25f).failure, Failure::WrongLevel);  // x clamped by max LOD
  setup.mip.linear = false, setup.mip.maxLod = 1000.0f;         // NEAREST: x a whole level
  EXPECT_NE(query(2.0f, 2.25f).verdict, Verdict::Fail);
  EXPECT_EQ(query(2.25f, 2.25f).failure, Failure::WrongLevel);
  EXPECT_EQ(query(NAN, 2.25f).failure, Failure::NanInf);
}

// LINEAR within a level: the readback is each level's bilinear blend of its texel ids (the
// same coordinate on both levels), alpha the level coordinate.
TEST_F(MipJudge, BilinearLevelsNeedEachLevelsBlendAndSeamlessEdges) {
  setup.mip = {7, 0, 1000, -1000.0f, 1000.0f, true, 0.0f, true};
  auto blendAt = [&](const glm::vec3& dir, int level, bool seamless) {
    return acceptLinear(dir, std::max(1, 64 >> level), seamless, texelIdValue,
                        LinearPrecision::strict())
        .exact;
  };
  const glm::vec3 dir(in[0]);  // lambda 2.25: levels 2 and 3, delta 1/4
  const glm::dvec4 b2 = blendAt(dir, 2, true), b3 = blendAt(dir, 3, true);
  const glm::dvec4 tri = 0.75 * b2 + 0.25 * b3;
  EXPECT_NE(judge(glm::vec4(float(tri.x), float(tri.y), float(tri.z), 2.25f)).verdict,
            Verdict::Fail);
  // NEAREST within the levels (each level's texel id, blended): not filtered.
  const glm::vec4 ids = 0.75f * texelAt(2) + 0.25f * texelAt(3);
  EXPECT_EQ(judge(ids).verdict, Verdict::Fail);
  // Level 3's blend taken one texel over (another coordinate on the coarser level).
  const glm::dvec4 off = 0.75 * b2 + 0.25 * (b3 + glm::dvec4(0.0, 1.0, 0.0, 0.0));
  EXPECT_EQ(judge(glm::vec4(float(off.x), float(off.y), float(off.z), 2.25f)).failure,
            Failure::BeyondBound);
  // One texel where a single level blends four: unfiltered.
  setup.mip.linear = false;
  in[0].w = 2.0f;
  EXPECT_EQ(judge(texelAt(2)).failure, Failure::Unfiltered);
  // At an edge of level 2 (16 x 16): the taps across it come from the adjacent face.
  in[0] = glm::vec4(0.99f, -0.2f, 1.0f, 2.0f);  // +Z, a footprint that crosses to +X
  const glm::dvec4 clamped = blendAt(glm::vec3(in[0]), 2, false);
  const glm::dvec4 seam = blendAt(glm::vec3(in[0]), 2, true);
  ASSERT_GT(std::fabs(seam.x - clamped.x), 0.01);
  EXPECT_NE(judge(glm::vec4(float(seam.x), float(seam.y), float(seam.z), 2.0f)).verdict,
            Verdict::Fail);
  EXPECT_EQ(judge(glm::vec4(float(clamped.x), float(clamped.y), float(clamped.z), 2.0f)).failure,
            Failure::SeamsOff);
  setup.seamless = false;  // and the other way round without seamless filtering
  EXPECT_NE(judge(glm::vec4(float(clamped.x), float(clamped.y), float(clamped.z), 2.0f)).verdict,
            Verdict::Fail);
}

}  // namespace
}  // namespace envmap
