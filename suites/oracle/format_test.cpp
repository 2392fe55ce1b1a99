// Texel formats: every format's bytes (packTexels) decoded here as each format's definition
// reads them (independently of canonicalTexel) give back the id, and canonicalTexel names the
// id from the decoded value, exactly or through an 8-bit store, and no other.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "envmap/linear.hpp"
#include "envmap/probe.hpp"
#include "judge.hpp"

namespace envmap {
namespace {

// The first `bytes` bytes (at most the texel's) as a little-endian word.
uint32_t word(const std::vector<uint8_t>& b, size_t bytes) {
  uint32_t v = 0;
  std::memcpy(&v, b.data(), std::min(bytes, b.size()));
  return v;
}

// An unsigned float of e exponent bits (bias 15) and m mantissa bits.
double unsignedFloat(uint32_t bits, int m) {
  const uint32_t e = bits >> m, f = bits & ((1u << m) - 1);
  if (e == 0) return std::ldexp(double(f), -14 - m);
  return std::ldexp(1.0 + double(f) / double(1u << m), int(e) - 15);
}

double srgb(double c) {  // the sRGB EOTF
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// The value a sampler returns for format f's bytes: each format as its definition reads it.
glm::vec4 decode(const std::vector<uint8_t>& b, TexelFormat f) {
  const uint32_t w16 = word(b, 2), w32 = word(b, 4);
  auto u = [](uint32_t v, int bits) { return float(double(v) / double((1u << bits) - 1)); };
  switch (f) {
    case TexelFormat::Rgba8Snorm:
      return {std::max(int8_t(b[0]) / 127.0f, -1.0f), std::max(int8_t(b[1]) / 127.0f, -1.0f),
              std::max(int8_t(b[2]) / 127.0f, -1.0f), std::max(int8_t(b[3]) / 127.0f, -1.0f)};
    case TexelFormat::Rgb565:
      return {u(w16 >> 11, 5), u(w16 >> 5 & 63, 6), u(w16 & 31, 5), 1.0f};
    case TexelFormat::Rgba4:
      return {u(w16 >> 12, 4), u(w16 >> 8 & 15, 4), u(w16 >> 4 & 15, 4), u(w16 & 15, 4)};
    case TexelFormat::Rgb5a1:
      return {u(w16 >> 11, 5), u(w16 >> 6 & 31, 5), u(w16 >> 1 & 31, 5), float(w16 & 1)};
    case TexelFormat::Srgb8A8:
      return {float(srgb(b[0] / 255.0)), float(srgb(b[1] / 255.0)), float(srgb(b[2] / 255.0)),
              b[3] / 255.0f};
    case TexelFormat::Rgb9e5: {
      const double scale = std::ldexp(1.0, int(w32 >> 27) - 15 - 9);
      return {float((w32 & 511) * scale), float((w32 >> 9 & 511) * scale),
              float((w32 >> 18 & 511) * scale), 1.0f};
    }
    case TexelFormat::R11g11b10f:
      return {float(unsignedFloat(w32 & 2047, 6)), float(unsignedFloat(w32 >> 11 & 2047, 6)),
              float(unsignedFloat(w32 >> 22, 5)), 1.0f};
    case TexelFormat::Rgba8ui:
      return {float(b[0]), float(b[1]), float(b[2]), float(b[3])};
    case TexelFormat::Rgba8i:
      return {float(int8_t(b[0])), float(int8_t(b[1])), float(int8_t(b[2])), float(int8_t(b[3]))};
    default: {  // RGBA32UI, RGBA32I
      uint32_t v[4];
      std::memcpy(v, b.data(), 16);
      return {float(v[0]), float(v[1]), float(v[2]), float(v[3])};
    }
  }
}

TEST(TexelFormats, EveryFormatsBytesDecodeToTheId) {
  for (int k = int(TexelFormat::D16) + 1; k < kTexelFormatCount; ++k) {
    const TexelFormat f = TexelFormat(k);
    if (isCompressedFormat(f)) continue;  // no texel on its own: block_test.cpp
    const int n = std::min(64, formatMaxSize(f));
    for (int face = 0; face < kFaceCount; ++face)
      for (int j = 0; j < n; j += 3)
        for (int i = 0; i < n; i += 5) {
          const std::vector<float> id = {float(face), float(i), float(j), 1.0f};
          const std::vector<uint8_t> bytes = packTexels(id, f);
          ASSERT_EQ(bytes.size(), formatBytes(f)) << formatName(f);
          const glm::vec4 got = canonicalTexel(decode(bytes, f), f, true);
          ASSERT_EQ(got, glm::vec4(id[0], id[1], id[2], id[3]))
              << formatName(f) << " " << face << " " << i << " " << j;
        }
  }
}

// RGB565's 6-bit channel through 8 bits by bit replication: one 8-bit step off the exact
// conversion, named by the relaxed decode alone.
TEST(TexelFormats, ANarrowChannelThroughEightBitsIsItsIdOnlyWhenRelaxed) {
  const int k = 15;                        // 15 / 63 = 0.238
  const float stored = float(60 / 255.0);  // (15 << 2 | 15 >> 4) / 255
  const glm::vec4 v(5 / 31.0f, stored, 7 / 31.0f, 1.0f);
  EXPECT_EQ(canonicalTexel(v, TexelFormat::Rgb565).y, float(k));
  EXPECT_TRUE(std::isnan(canonicalTexel(v, TexelFormat::Rgb565, true).y));
  // Half way to the next code is no code at all.
  EXPECT_TRUE(std::isnan(canonicalTexel({5.5f / 31, 0, 0, 1}, TexelFormat::Rgb565).x));
  // An sRGB readback a third of the way to the next code's decode is its code only when
  // relaxed; half way, neither strictly.
  const double lo = srgb(100 / 255.0), hi = srgb(101 / 255.0);
  const glm::vec4 third(float(lo + (hi - lo) / 3), 0, 0, 1), mid(float((lo + hi) / 2), 0, 0, 1);
  EXPECT_EQ(canonicalTexel(third, TexelFormat::Srgb8A8).x, 100.0f);
  EXPECT_TRUE(std::isnan(canonicalTexel(third, TexelFormat::Srgb8A8, true).x));
  EXPECT_TRUE(std::isnan(canonicalTexel(mid, TexelFormat::Srgb8A8, true).x));
  EXPECT_EQ(canonicalTexel({float(srgb(100 / 255.0)), 0, 0, 1}, TexelFormat::Srgb8A8).x, 100.0f);
}

// LINEAR of an RGBA8 cube: the readback is the blend of k / 255, so filteredIds gives the blend
// of the ids; the spec tier allows one code more (FormatFilterPrecision), the strict tier none.
TEST(TexelFormats, ALinearBlendOfCodesIsJudgedWithinOneCode) {
  ProbeSetup setup{ProbeKind::Linear, Stage::Fragment,   64, true,
                   Method::Builtin,   TexelFormat::Rgba8};
  const JudgeOptions opt = JudgeOptions().forSetup(setup);
  // Inside +Z, off every texel centre: taps on one face.
  const glm::vec3 dir(0.3f, -0.2f, 1.0f);
  const glm::vec4 in(dir, 0.0f);
  const LinearAcceptance a = acceptLinear(dir, 64, true, texelIdValue, LinearPrecision::strict());
  ASSERT_TRUE(a.defined);
  auto asCodes = [](const glm::dvec4& ids, double shiftI) {
    return glm::vec4(float(ids.x / 255.0), float((ids.y + shiftI) / 255.0), float(ids.z / 255.0),
                     1.0f);
  };
  EXPECT_NE(judgeSample(setup, &in, std::array{asCodes(a.exact, 0.0)}.data(), opt).verdict,
            Verdict::Fail);
  // Rounded to the code: the spec tier's resolution, not the strict tier's.
  const glm::vec4 rounded(a.exact.x / 255.0, std::round(a.exact.y) / 255.0,
                          std::round(a.exact.z) / 255.0, 1.0);
  const Verdict r = judgeSample(setup, &in, &rounded, opt).verdict;
  EXPECT_TRUE(r == Verdict::QualityWarning || r == Verdict::Exact) << verdictName(r);
  // Two codes off in i: beyond the format's resolution.
  EXPECT_EQ(judgeSample(setup, &in, std::array{asCodes(a.exact, 2.0)}.data(), opt).verdict,
            Verdict::Fail);
  // The same readback is judged as RGBA32F ids without the format's resolution.
  EXPECT_EQ(filteredIds(asCodes(a.exact, 0.0), TexelFormat::Rgba8).y,
            float(float(a.exact.y / 255.0) * 255.0));
}

// LINEAR of an sRGB cube filters the decoded texels (GL 4.6 §8.24). Across a face edge the taps'
// codes differ widely, so filtering the codes and decoding the blend is far from it.
TEST(TexelFormats, SrgbFiltersTheDecodedTexelsNotTheCodes) {
  ProbeSetup setup{ProbeKind::Linear, Stage::Fragment,     64, true,
                   Method::Builtin,   TexelFormat::Srgb8A8};
  const JudgeOptions opt = JudgeOptions().forSetup(setup);
  // A quarter texel inside +X's edge with +Z (sc = -rz near 1): the footprint takes +Z's texels.
  const glm::vec3 dir(1.0f, 0.3f, -(1.0f - 0.25f / 32.0f));
  const glm::vec4 in(dir, 0.0f);
  auto decoded = [](const Texel& t, int) {
    return glm::dvec4(srgbDecode(int(t.face)), srgbDecode(t.i), srgbDecode(t.j), 1.0);
  };
  const LinearAcceptance a = acceptLinear(dir, 64, true, decoded, LinearPrecision::strict());
  const LinearAcceptance codes =
      acceptLinear(dir, 64, true, texelIdValue, LinearPrecision::strict());
  ASSERT_TRUE(a.defined && codes.defined);
  const glm::vec4 right(a.exact);
  EXPECT_NE(judgeSample(setup, &in, &right, opt).verdict, Verdict::Fail);
  // The codes blended, then decoded (alpha stays linear).
  auto decode = [](double code) {
    const double c = code / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
  };
  const glm::vec4 codesFirst(decode(codes.exact.x), decode(codes.exact.y), decode(codes.exact.z),
                             1.0);
  EXPECT_EQ(judgeSample(setup, &in, &codesFirst, opt).verdict, Verdict::Fail);
}

// binary16 h's value, from its definition (IEEE 754: sign, 5 exponent bits of bias 15, 10
// fraction bits; exponent 0 subnormal, 31 infinity or NaN).
double halfValue(uint16_t h) {
  const int e = (h >> 10) & 31, m = h & 1023;
  const double v = e == 0    ? std::ldexp(m, -24)
                   : e == 31 ? (m ? NAN : INFINITY)
                             : std::ldexp(1024 + m, e - 25);
  return h & 0x8000 ? -v : v;
}

// The binary16 nearest to f, ties to the even code, by search over every finite code: the
// independent reference for packColours' bit arithmetic.
uint16_t nearestHalfBySearch(float f) {
  const uint16_t sign = std::signbit(f) ? 0x8000 : 0;
  const double a = std::fabs(double(f));
  if (std::isinf(f) || a >= 65520.0) return sign | 0x7c00;  // 65520: the tie, to even, is 2^16
  uint16_t lo = 0, hi = 0x7bff;                             // the largest code whose value is <= a
  while (lo < hi) {
    const uint16_t mid = uint16_t((lo + hi + 1) / 2);
    if (halfValue(mid) <= a)
      lo = mid;
    else
      hi = uint16_t(mid - 1);
  }
  if (lo == 0x7bff) return sign | lo;
  const double below = a - halfValue(lo), above = halfValue(uint16_t(lo + 1)) - a;
  const uint16_t h = below < above ? lo : above < below ? uint16_t(lo + 1) : (lo & 1 ? lo + 1 : lo);
  return sign | h;
}

// A picture's colours (packColours) as the APIs convert floats: binary16 against a search over
// every code (ties to even) across every exponent, subnormals, the overflow edge and
// infinities, NaN kept NaN; UNORM rounded and clamped.
TEST(PictureColours, HalvesAreTheNearestAndUnormCodesRoundAndClamp) {
  std::vector<float> in = {
      0.0f,     -0.0f,   1.0f,     65504.0f,           65519.99f,         65520.0f,
      1e9f,     -1e9f,   INFINITY, -INFINITY,          5.96e-8f,          2.98e-8f,
      2.99e-8f, 6.1e-5f, 1e-10f,   1.0f + 1.0f / 2048, 1.0f + 3.0f / 2048};
  uint32_t x = 12345;
  for (int k = 0; k < 200000; ++k) {  // bit patterns over the whole range, NaNs excluded
    x = x * 1664525u + 1013904223u;
    float f;
    std::memcpy(&f, &x, 4);
    if (!std::isnan(f)) in.push_back(f);
  }
  while (in.size() % 4) in.push_back(0.5f);
  const std::vector<uint8_t> h = packColours(in, TexelFormat::Rgba16f);
  ASSERT_EQ(h.size(), in.size() * 2);
  for (size_t k = 0; k < in.size(); ++k) {
    const uint16_t w = nearestHalfBySearch(in[k]);
    uint16_t got;
    std::memcpy(&got, &h[k * 2], 2);
    ASSERT_EQ(got, w) << "float " << in[k];
  }
  const std::vector<uint8_t> nan = packColours({NAN, 0, 0, 0}, TexelFormat::Rgba16f);
  EXPECT_EQ((nan[1] & 0x7c), 0x7c);
  EXPECT_NE(nan[0] | (nan[1] & 0x03), 0);
  const std::vector<uint8_t> u8 = packColours(
      {0.5f / 255, 1.5f / 255, -1.0f, 2.0f, NAN, 0.998f, 0.0f, 1.0f}, TexelFormat::Rgba8);
  EXPECT_EQ(u8, (std::vector<uint8_t>{1, 2, 0, 255, 0, 254, 0, 255}));
  const std::vector<uint8_t> p = packColours({1.0f, 0.5f, 0.0f, 1.0f}, TexelFormat::Rgb10a2);
  EXPECT_EQ(word(p, 4), 1023u | 512u << 10 | 0u << 20 | 3u << 30);
  EXPECT_THROW(packColours({0, 0, 0, 0}, TexelFormat::D16), std::invalid_argument);
}

}  // namespace
}  // namespace envmap
