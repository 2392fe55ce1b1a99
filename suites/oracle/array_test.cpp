// Cube map arrays: the layer selection (layer.hpp) against a brute force over the layers, the
// layered ids (cubeArrayTexels) against the array judge's decoding, and readbacks built to pass
// and to fail (array_judge.hpp through judgeSample).
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "array_judge.hpp"
#include "envmap/compare.hpp"
#include "envmap/float_bits.hpp"
#include "envmap/gather.hpp"
#include "envmap/layer.hpp"
#include "envmap/linear.hpp"
#include "envmap/probe.hpp"
#include "judge.hpp"

namespace envmap {
namespace {

// The layers within half a layer of a (both at a tie), each clamped to the array: brute force
// in long double, where a - l is exact for these coordinates.
LayerRange bruteLayers(float a, int layers) {
  int lo = layers, hi = -1;
  for (int d = -1; d <= 2; ++d)  // past 2^64 every neighbour is a itself
    if (const long double l = std::floor(static_cast<long double>(a)) + d;
        std::fabs(static_cast<long double>(a) - l) <= 0.5L) {
      const int c = int(std::clamp<long double>(l, 0, layers - 1));
      lo = std::min(lo, c), hi = std::max(hi, c);
    }
  return {lo, hi};
}

TEST(LayerSelection, TheNearestLayerEitherWayAtATieClampedToTheArray) {
  std::vector<float> qs = {0.0f,     -0.0f, std::numeric_limits<float>::denorm_min(),
                           1e9f,     -1e9f, 0x1p31f,
                           -0x1p31f, 1e30f, 3.4e38f,
                           -3.4e38f};
  for (int k = -3; k <= 9; ++k)
    for (int64_t u = -64; u <= 64; ++u) {
      qs.push_back(stepUlps(float(k) + 0.5f, u));
      qs.push_back(stepUlps(float(k), u));
    }
  for (int layers : {1, 2, 6})
    for (float q : qs) {
      const LayerRange got = selectLayers(q, layers), want = bruteLayers(q, layers);
      ASSERT_EQ(got.lo, want.lo) << q << " of " << layers;
      ASSERT_EQ(got.hi, want.hi) << q << " of " << layers;
    }
  EXPECT_EQ(selectLayers(2.5f, 6).lo, 2);  // RNE's 2 and floor(a + 1/2)'s 3
  EXPECT_EQ(selectLayers(2.5f, 6).hi, 3);
  EXPECT_EQ(selectLayers(std::numeric_limits<float>::infinity(), 6).lo, 5);
  EXPECT_EQ(selectLayers(NAN, 6).lo, 0);  // undefined: any layer
  EXPECT_EQ(selectLayers(NAN, 6).hi, 5);
}

struct ArrayJudge : ::testing::Test {
  static constexpr int kLayers = 6, kSize = 8;
  JudgeOptions opt;
  ProbeSetup setup(ProbeKind k, Method m = Method::Builtin) const {
    ProbeSetup s{k, Stage::Compute, kSize, true, m};
    s.cubeLayers = kLayers;
    return s;
  }
  // Layer l's texel t as cubeArrayTexels holds it.
  static glm::vec4 texel(const std::vector<float>& texels, int l, const Texel& t) {
    const size_t k =
        ((size_t(l) * kFaceCount + size_t(t.face)) * kSize + size_t(t.j)) * kSize + size_t(t.i);
    return {texels[4 * k], texels[4 * k + 1], texels[4 * k + 2], texels[4 * k + 3]};
  }
};

TEST_F(ArrayJudge, EveryLayersIdsDecodeAsTheirLayerAndLayerZerosTexel) {
  for (ProbeKind k : {ProbeKind::Lookup, ProbeKind::Gather}) {
    const CubeImage cube = cubeImageFor(k, kSize);
    const std::vector<float> texels = cubeArrayTexels(cube, k, kLayers);
    ASSERT_EQ(texels.size(), cube.rgba32f.size() * kLayers);
    const glm::vec4 in(0.0f, 0.0f, 1.0f, 0.0f);
    for (int l = 0; l < kLayers; ++l)
      for (int f = 0; f < kFaceCount; ++f)
        for (int j = 0; j < kSize; ++j)
          for (int i = 0; i < kSize; ++i) {
            const Texel t{Face(f), i, j};
            const glm::vec4 v = texel(texels, l, t);
            glm::vec4 out[2] = {v, v};
            const LayerReading r = readLayer(setup(k), &in, out);
            ASSERT_EQ(r.layer, l);
            ASSERT_EQ(r.other, -1);
            if (k == ProbeKind::Lookup)
              ASSERT_EQ(decodeTexelId(r.plain[0], kSize), t);
            else
              for (int c = 0; c < 4; ++c) ASSERT_EQ(decodeGatherId(r.plain[0][c], c, kSize), t);
          }
  }
}

TEST_F(ArrayJudge, ALookupPassesOnItsLayerAndFailsOnAnother) {
  const ProbeSetup s = setup(ProbeKind::Lookup);
  const glm::vec3 dir(0.3f, -0.2f, 1.0f);
  const Texel t = nearestTexel(dir, kSize);
  auto out = [&](int l) {
    glm::vec4 v = encodeTexel(ProbeKind::Lookup, t, kSize);
    v.w = float(1 + l);
    return v;
  };
  const glm::vec4 on3(dir, 2.75f), tie(dir, 2.5f), past(dir, 1e30f);
  glm::vec4 o = out(3);
  EXPECT_EQ(judgeSample(s, &on3, &o, opt).verdict, Verdict::Exact);
  o = out(2);
  const SampleVerdict wrong = judgeSample(s, &on3, &o, opt);
  EXPECT_EQ(wrong.failure, Failure::WrongLayer);
  EXPECT_EQ(wrong.measure, 1.0);
  for (int l : {2, 3}) {  // at a tie, either neighbour
    o = out(l);
    EXPECT_NE(judgeSample(s, &tie, &o, opt).verdict, Verdict::Fail) << l;
  }
  o = out(5);
  EXPECT_NE(judgeSample(s, &past, &o, opt).verdict, Verdict::Fail);
  o = out(0);  // a conversion that overflows
  EXPECT_EQ(judgeSample(s, &past, &o, opt).failure, Failure::WrongLayer);
  // The right layer, the wrong face: the plain judge's failure.
  o = encodeTexel(ProbeKind::Lookup, Texel{Face::NegZ, t.i, t.j}, kSize);
  o.w = 4.0f;
  EXPECT_EQ(judgeSample(s, &on3, &o, opt).failure, Failure::WrongFace);
  EXPECT_NE(describeSample(s, &on3, &o, opt).find("layer coordinate 2.75"), std::string::npos);
}

TEST_F(ArrayJudge, ALinearBlendOfTwoLayersFails) {
  const ProbeSetup s = setup(ProbeKind::Linear);
  const glm::vec3 dir(0.31f, -0.17f, 1.0f);
  const LinearAcceptance a = acceptLinear(dir, kSize, true, texelIdValue, opt.linear.strict);
  const glm::vec4 blend(a.exact);  // layer 0's exact blend, alpha 1
  const glm::vec4 in(dir, 2.0f);
  glm::vec4 o = blend;
  o.w = 3.0f;
  EXPECT_NE(judgeSample(s, &in, &o, opt).verdict, Verdict::Fail);
  o.w = 2.5f;  // half layer 1's and half layer 2's
  EXPECT_EQ(judgeSample(s, &in, &o, opt).verdict, Verdict::Fail);
  o.w = 4.0f;  // a good blend of layer 3
  EXPECT_EQ(judgeSample(s, &in, &o, opt).failure, Failure::WrongLayer);
}

TEST_F(ArrayJudge, GatherTapsOfTwoLayersFail) {
  const ProbeSetup s = setup(ProbeKind::Gather);
  const glm::vec3 dir(0.3f, -0.2f, 1.0f);
  const GatherQuad q = exactGather(dir, kSize, true);
  const double ids = double(kFaceCount) * kSize * kSize;
  glm::vec4 out[2];
  for (int k = 0; k < 4; ++k) {
    out[0][k] = float(gatherId(q.taps[k], 0, kSize) + 4 * ids);
    out[1][k] = float(gatherId(q.taps[k], 1, kSize) + 4 * ids);
  }
  const glm::vec4 in(dir, 4.0f);
  EXPECT_EQ(judgeSample(s, &in, out, opt).verdict, Verdict::Exact);
  out[1][2] -= float(ids);  // one tap from layer 3
  EXPECT_EQ(judgeSample(s, &in, out, opt).failure, Failure::WrongLayer);
}

// A shadow cube array compares with the depths of the case's one layer: a readback of the
// layer coordinate's layer passes, the same readback judged for another layer fails.
TEST_F(ArrayJudge, AShadowArrayComparesWithItsLayersDepths) {
  ProbeSetup s{ProbeKind::Compare, Stage::Fragment, 32, true, Method::Builtin, TexelFormat::D32f};
  s.cubeLayers = kLayers, s.arrayLayer = 3.0f, s.compare = CompareOp::Equal;
  int failsOnAnother = 0;
  for (int k = 0; k < 256; ++k) {
    const float a = float(k) * 0.61803398f, b = float(k) * 0.41421356f;
    const glm::vec3 dir(std::sin(a), std::cos(a) * std::sin(b), std::cos(a) * std::cos(b));
    const Texel t = nearestTexel(dir, 32);
    const glm::vec4 in(dir, float(compareDepth(t, 32, TexelFormat::D32f, 3)));
    const glm::vec4 out(1.0f, 0.0f, 0.0f, 0.0f);  // EQUAL to layer 3's depth
    s.arrayLayer = 3.0f;
    ASSERT_NE(judgeSample(s, &in, &out, opt).verdict, Verdict::Fail) << k;
    s.arrayLayer = 2.0f;
    failsOnAnother += judgeSample(s, &in, &out, opt).failure == Failure::WrongCompare;
  }
  EXPECT_GT(failsOnAnother, 200);  // layer 2's depths differ texel by texel
}

// A mipmapped cube array's texel names its layer in the face channel (f + 6 l) and its level in
// alpha: the level right on the case's layer passes, on another layer fails as wrong-layer, and
// another level on the right layer fails as the plain chain's judge says.
TEST_F(ArrayJudge, AMipmappedArraysLevelIsJudgedOnItsLayer) {
  ProbeSetup s{ProbeKind::Mip, Stage::Fragment, kSize, true, Method::Lod};
  s.mip = {fullChain(kSize)};                   // NEAREST between levels
  s.cubeLayers = kLayers, s.arrayLayer = 3.6f;  // layer 4
  const glm::vec3 dir(0.3f, -0.2f, 1.0f);
  const glm::vec4 in[3] = {glm::vec4(dir, 2.0f), glm::vec4(0.0f), glm::vec4(0.0f)};  // level 2
  auto out = [&](int layer, int level) {
    const Texel t = nearestTexel(dir, kSize >> level);
    return glm::vec4(float(int(t.face) + kFaceCount * layer), float(t.i), float(t.j), float(level));
  };
  glm::vec4 o = out(4, 2);
  EXPECT_EQ(judgeSample(s, in, &o, opt).verdict, Verdict::Exact);
  o = out(3, 2);
  EXPECT_EQ(judgeSample(s, in, &o, opt).failure, Failure::WrongLayer);
  o = out(4, 3);
  const SampleVerdict level = judgeSample(s, in, &o, opt);
  EXPECT_EQ(level.verdict, Verdict::Fail);
  EXPECT_NE(level.failure, Failure::WrongLayer);
}

}  // namespace
}  // namespace envmap
