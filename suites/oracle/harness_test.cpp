// The harness without a GPU: generators, cube map encodings and the judging of readbacks,
// fed with readbacks built on the CPU so that every verdict class is reached on purpose.
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include "envmap/linear.hpp"

#include "envmap/reference.hpp"
#include "generators.hpp"
#include "judge.hpp"
#include "methods.hpp"

namespace envmap {
namespace {

glm::vec3 xyz(const glm::vec4& v) {
  return {v.x, v.y, v.z};
}
glm::vec4 texelId(const Texel& t) {
  return {float(t.face), float(t.i), float(t.j), 1.0f};
}

TEST(Generators, DeterministicUnitInputsWithEtaSweep) {
  const std::vector<float> etas = iorSweep(8);
  EXPECT_EQ(etas.size(), 7u * 6u + 8u);  // every ordered pair of presets, then the dense range
  EXPECT_EQ(etas.back(), 4.0f);
  const auto a = randomInputs(ProbeKind::Refract, 1000, 9, etas);
  EXPECT_EQ(a, randomInputs(ProbeKind::Refract, 1000, 9, etas));
  EXPECT_NE(a, randomInputs(ProbeKind::Refract, 1000, 10, etas));
  ASSERT_EQ(a.size(), 2000u);
  for (size_t s = 0; s < 1000; ++s) {
    EXPECT_NEAR(glm::length(xyz(a[2 * s])), 1.0f, 1e-6f);
    EXPECT_EQ(a[2 * s].w, etas[s % etas.size()]);
  }
  EXPECT_EQ(randomInputs(ProbeKind::Lookup, 10, 1).size(), 10u);
}

TEST(CubeImages, TexelIdsAndSeedColoursDecode) {
  const CubeImage ids = cubeImageFor(ProbeKind::Lookup, 4);
  ASSERT_EQ(ids.rgba32f.size(), 6u * 4 * 4 * 4);
  const size_t t = ((3 * 4 + 2) * 4 + 1) * 4;  // face -Y (3), row j = 2, column i = 1
  const glm::vec4 v(ids.rgba32f[t], ids.rgba32f[t + 1], ids.rgba32f[t + 2], ids.rgba32f[t + 3]);
  EXPECT_EQ(decodeTexelId(v, 4), (Texel{Face::NegY, 1, 2}));
  EXPECT_FALSE(decodeTexelId({3.0f, 4.0f, 0.0f, 1.0f}, 4));  // i out of range
  EXPECT_FALSE(decodeTexelId({0.5f, 0.0f, 0.0f, 1.0f}, 4));  // not a texel id
  // Other texel formats: UNORM ids as k / 255 (k / 1023, alpha 3 / 3) decode to k, anything
  // else to no texel.
  const glm::vec4 rgba8 =
      canonicalTexel({3 / 255.0f, 12 / 255.0f, 255 / 255.0f, 1.0f}, TexelFormat::Rgba8);
  EXPECT_EQ(rgba8, glm::vec4(3.0f, 12.0f, 255.0f, 1.0f));
  EXPECT_TRUE(std::isnan(canonicalTexel({12.4f / 255.0f, 0, 0, 1}, TexelFormat::Rgba8).x));
  EXPECT_EQ(canonicalTexel({5 / 1023.0f, 1023 / 1023.0f, 0.0f, 1.0f}, TexelFormat::Rgb10a2),
            glm::vec4(5.0f, 1023.0f, 0.0f, 1.0f));
  EXPECT_FALSE(decodeTexelId(canonicalTexel({0.5f, 0, 0, 1}, TexelFormat::Rgb10a2), 64));
  // Packed bytes: RGBA16F halves of whole numbers, RGB10A2 with R in the low bits.
  const std::vector<uint8_t> half =
      packTexels({1.0f, 2.0f, 1023.0f, 2047.0f}, TexelFormat::Rgba16f);
  const uint16_t h[4] = {uint16_t(half[0] | half[1] << 8), uint16_t(half[2] | half[3] << 8),
                         uint16_t(half[4] | half[5] << 8), uint16_t(half[6] | half[7] << 8)};
  EXPECT_EQ(h[0], 0x3c00);  // 1.0
  EXPECT_EQ(h[1], 0x4000);  // 2.0
  EXPECT_EQ(h[2], 0x63fe);  // 1023.0
  EXPECT_EQ(h[3], 0x67ff);  // 2047.0
  const std::vector<uint8_t> p = packTexels({5.0f, 6.0f, 7.0f, 1.0f}, TexelFormat::Rgb10a2);
  EXPECT_EQ(uint32_t(p[0] | p[1] << 8 | p[2] << 16 | uint32_t(p[3]) << 24),
            5u | 6u << 10 | 7u << 20 | 3u << 30);
  const CubeImage faces = cubeImageFor(ProbeKind::Faces, 64);
  EXPECT_EQ(faces.size, 1);
  EXPECT_EQ(faces.rgb8, (std::vector<uint8_t>{255, 0, 0, 0, 255, 0, 0, 0, 255, 0, 255, 255, 255, 0,
                                              255, 255, 255, 0}));
  EXPECT_EQ(decodeFaceColour({1.0f, 0.0f, 1.0f, 1.0f}), (Texel{Face::PosZ, 0, 0}));  // magenta
  EXPECT_FALSE(decodeFaceColour({1.0f, 0.5f, 1.0f, 1.0f}));
}

TEST(Judge, LookupReadbackWithPlantedErrors) {
  const ProbeSetup setup{ProbeKind::Lookup, Stage::Fragment, 16};
  const auto in = randomInputs(ProbeKind::Lookup, 10000, 3);
  std::vector<glm::vec4> out;
  for (const glm::vec4& d : in) out.push_back(texelId(nearestTexel(xyz(d), 16)));
  const CaseResult clean = judgeCase(setup, in, out, {});
  EXPECT_EQ(clean.count(Verdict::Exact), 10000u);
  EXPECT_TRUE(clean.worst.empty());

  out[1234].y = float((int(out[1234].y) + 5) % 16);  // five texels off
  out[99] = {0.5f, 0.0f, 0.0f, 1.0f};                // not a texel the cube holds
  const CaseResult bad = judgeCase(setup, in, out, {});
  EXPECT_EQ(bad.count(Verdict::Fail), 2u);
  ASSERT_EQ(bad.worst.size(), 2u);
  EXPECT_NE(bad.report().find("sample 1234 [fail"), std::string::npos) << bad.report();
  EXPECT_NE(bad.report().find("got=no texel: raw(0.5, 0, 0, 1)"), std::string::npos)
      << bad.report();
}

// LINEAR's failure classes read from the value: one texel's id where the filter blends
// (NEAREST's answer), and a seamless lookup answered as filtering within the face alone.
TEST(Judge, LinearFailuresSayWhatTheSamplerDid) {
  ProbeSetup setup{ProbeKind::Linear, Stage::Compute, 8};
  setup.seamless = true;
  const JudgeOptions opt;
  // Just inside +X, a quarter texel from its edge with +Z, off every texel centre: the
  // seamless footprint takes +Z's texels, the face-alone one clamps to +X's own.
  const glm::vec3 dir(1.0f, 0.2f, -0.97f);
  const glm::vec4 in(dir, 0.0f);
  const LinearAcceptance seamless = acceptLinear(dir, 8, true, texelIdValue, opt.linear.spec);
  const LinearAcceptance alone = acceptLinear(dir, 8, false, texelIdValue, opt.linear.spec);
  ASSERT_TRUE(seamless.defined && alone.defined);
  ASSERT_NE(seamless.exact, alone.exact) << "the footprint must cross the edge";
  const glm::vec4 clamped(alone.exact);
  EXPECT_EQ(judgeSample(setup, &in, &clamped, opt).failure, Failure::SeamsOff);
  const glm::vec4 nearest = texelId(nearestTexel(dir, 8));
  EXPECT_EQ(judgeSample(setup, &in, &nearest, opt).failure, Failure::Unfiltered);
  const glm::vec4 blend(seamless.exact);
  EXPECT_NE(judgeSample(setup, &in, &blend, opt).verdict, Verdict::Fail);
}

TEST(Judge, VectorReadbackWithPlantedErrors) {
  const ProbeSetup setup{ProbeKind::Refract, Stage::Compute, 64};
  const std::vector<float> etas = iorSweep();
  const auto in = randomInputs(ProbeKind::Refract, 5000, 4, etas);
  std::vector<glm::vec4> out;
  for (size_t s = 0; s < 5000; ++s)
    out.emplace_back(refract(xyz(in[2 * s]), xyz(in[2 * s + 1]), in[2 * s].w).t, 0.0f);
  const CaseResult clean = judgeCase(setup, in, out, {});
  EXPECT_EQ(clean.count(Verdict::Fail), 0u);
  EXPECT_GT(clean.count(Verdict::Exact), 0u);
  EXPECT_LE(clean.maxBoundUnits, 1.0);

  size_t refracted = 0;
  while (out[refracted] == glm::vec4(0.0f)) ++refracted;
  out[refracted] = glm::vec4(0.0f);  // claims total internal reflection where there is none
  out[refracted + 1].x = NAN;
  const CaseResult bad = judgeCase(setup, in, out, {});
  EXPECT_EQ(bad.count(Verdict::Fail), 2u) << bad.report();
  EXPECT_TRUE(std::isinf(bad.maxUlps));  // the NaN
}

// envmap-*: the vector is judged against the reflect oracle and the texel against the lookup
// of the driver's own vector, so a wrong texel fails even when the vector is right.
TEST(Judge, EnvmapKeepsTheTwoErrorsApart) {
  const ProbeSetup setup{ProbeKind::EnvmapReflect, Stage::Fragment, 64};
  const auto in = randomInputs(ProbeKind::EnvmapReflect, 1000, 5);
  std::vector<glm::vec4> out;
  for (size_t s = 0; s < 1000; ++s) {
    const glm::vec3 R = reflect(xyz(in[2 * s]), xyz(in[2 * s + 1]));
    out.emplace_back(R, 0.0f);
    out.push_back(texelId(nearestTexel(R, 64)));
  }
  EXPECT_EQ(judgeCase(setup, in, out, {}).count(Verdict::Fail), 0u);
  out[2 * 7 + 1].z = float((int(out[2 * 7 + 1].z) + 9) % 64);
  const CaseResult bad = judgeCase(setup, in, out, {});
  EXPECT_EQ(bad.count(Verdict::Fail), 1u);
  ASSERT_FALSE(bad.worst.empty());
  EXPECT_EQ(bad.worst[0].index, 7u);  // the failure ranks first
  EXPECT_EQ(bad.worst[0].verdict.verdict, Verdict::Fail);
  EXPECT_NE(bad.worst[0].detail.find("reflect I="), std::string::npos);
  EXPECT_NE(bad.worst[0].detail.find("; lookup dir="), std::string::npos);
}

TEST(OrderStats, NearestRankQuantilesWithNaNAsTheLargest) {
  std::mt19937 rng(7);
  for (size_t n : {1u, 2u, 3u, 999u, 1000u, 1001u, 20000u}) {
    std::vector<double> v(n);
    for (size_t k = 0; k < n; ++k)
      v[k] = k % 97 == 5 ? NAN : double(rng() % 1000) * (k % 3 ? 1.0 : 1e-3);
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end(),
              [](double a, double b) { return std::isnan(b) ? !std::isnan(a) : a < b; });
    auto rank = [&](double q) {  // the ceil(q n)-th smallest
      return sorted[std::min(n - 1, size_t(std::ceil(q * double(n))) - 1)];
    };
    const OrderStats o = orderStats(v);
    const double want[] = {rank(0.5), rank(0.99), rank(0.999), rank(1.0)};
    const double got[] = {o.p50, o.p99, o.p999, o.max};
    for (int q = 0; q < 4; ++q) {
      if (std::isnan(want[q])) {
        EXPECT_TRUE(std::isnan(got[q])) << n << " " << q;
      } else {
        EXPECT_EQ(got[q], want[q]) << n << " " << q;
      }
    }
  }
  std::vector<double> none;
  EXPECT_EQ(orderStats(none).max, 0.0);
}

}  // namespace
}  // namespace envmap
