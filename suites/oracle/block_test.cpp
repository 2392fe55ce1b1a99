// Block-compressed formats: the decoder (block.hpp) on blocks written here bit by bit, with
// values worked out by hand from the formats' definitions; the suite's blocks (encodeBlock)
// decoded to texels that name their place; and the judge of a compressed cube telling the right
// texel from its neighbours.
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "envmap/block.hpp"
#include "envmap/linear.hpp"
#include "envmap/probe.hpp"
#include "judge.hpp"

namespace envmap {
namespace {

// Bits appended least significant first (BC7's order).
struct BitWriter {
  std::array<uint8_t, 16> bytes{};
  int at = 0;
  void put(uint32_t v, int n) {
    for (int k = 0; k < n; ++k, ++at)
      if (v >> k & 1) bytes[size_t(at / 8)] |= uint8_t(1u << (at % 8));
  }
};

glm::dvec4 value(const DecodedBlock& d, int x, int y) {
  return d[size_t(4 * y + x)].value;
}

TEST(BlockDecode, Bc1InterpolatesThirdsOfBitReplicatedEndpoints) {
  // color0 pure red 0xF800, color1 pure blue 0x001F: color0 > color1, four colours. Texel 0
  // index 0, texel 1 index 1, texel 2 index 2, texel 3 index 3; the rest 0.
  const uint8_t block[8] = {0x00, 0xF8, 0x1F, 0x00, 0b11100100, 0, 0, 0};
  const DecodedBlock d = decodeBlock(BlockFormat::Bc1, block);
  EXPECT_EQ(value(d, 0, 0), glm::dvec4(255, 0, 0, 255));
  EXPECT_EQ(value(d, 1, 0), glm::dvec4(0, 0, 255, 255));
  EXPECT_EQ(value(d, 2, 0), glm::dvec4(170, 0, 85, 255));  // (2 c0 + c1) / 3
  EXPECT_EQ(value(d, 3, 0), glm::dvec4(85, 0, 170, 255));
  EXPECT_EQ(d[2].interpolated, 7);
  EXPECT_EQ(d[0].interpolated, 0);
  // Red 1 of 31 widens to 8 (00001 -> 00001000 | 000), green 1 of 63 to 4.
  const uint8_t small[8] = {0x20, 0x08, 0, 0, 0, 0, 0, 0};  // 0x0820: r 1, g 1, b 0
  EXPECT_EQ(value(decodeBlock(BlockFormat::Bc1, small), 0, 0), glm::dvec4(8, 4, 0, 255));
  // color0 <= color1: three colours and black.
  const uint8_t three[8] = {0x1F, 0x00, 0x00, 0xF8, 0b11100100, 0, 0, 0};
  const DecodedBlock t = decodeBlock(BlockFormat::Bc1, three);
  EXPECT_EQ(value(t, 2, 0), glm::dvec4(127.5, 0, 127.5, 255));
  EXPECT_EQ(value(t, 3, 0), glm::dvec4(0, 0, 0, 255));
}

TEST(BlockDecode, Bc3AlphaInSeventhsOrFifths) {
  // a0 255 > a1 0: eight alphas; texel 0 index 2 = 6/7 of 255, texel 1 index 7 = 1/7.
  uint8_t block[16] = {255, 0, 2 | 7 << 3, 0, 0, 0, 0, 0, 0x00, 0xF8, 0x00, 0xF8, 0, 0, 0, 0};
  DecodedBlock d = decodeBlock(BlockFormat::Bc3, block);
  EXPECT_DOUBLE_EQ(value(d, 0, 0).a, 6 * 255 / 7.0);
  EXPECT_DOUBLE_EQ(value(d, 1, 0).a, 255 / 7.0);
  EXPECT_EQ(d[0].interpolated, 8);  // the colour (both endpoints red) is an endpoint
  // a0 0 <= a1 255: index 2 = 1/5 of 255, 6 = 0, 7 = 255.
  block[0] = 0, block[1] = 255, block[2] = 2 | 6 << 3 | (7 & 3) << 6, block[3] = 7 >> 2;
  d = decodeBlock(BlockFormat::Bc3, block);
  EXPECT_DOUBLE_EQ(value(d, 0, 0).a, 51.0);
  EXPECT_EQ(value(d, 1, 0).a, 0.0);
  EXPECT_EQ(value(d, 2, 0).a, 255.0);
  EXPECT_EQ(d[2].interpolated, 0);
}

TEST(BlockDecode, Bc7Mode6WeighsInSixtyFourths) {
  BitWriter w;
  w.put(1u << 6, 7);  // mode 6
  // Endpoint 0's p-bit 1, endpoint 1's 0: R 127|1 = 255 and 0|0 = 0; G 0|1 = 1 and 127|0 = 254;
  // B 64|1 = 129 and 64|0 = 128; A 127|1 = 255 and 127|0 = 254.
  const uint32_t e0[4] = {127, 0, 64, 127}, e1[4] = {0, 127, 64, 127};
  for (int c = 0; c < 4; ++c) w.put(e0[c], 7), w.put(e1[c], 7);
  w.put(1, 1), w.put(0, 1);
  // Texel 0 index 0 (3 bits), texel 1 index 15 (weight 64), texel 2 index 8 (34), rest 0.
  w.put(0, 3), w.put(15, 4), w.put(8, 4);
  for (int t = 3; t < 16; ++t) w.put(0, 4);
  ASSERT_EQ(w.at, 128);
  const DecodedBlock d = decodeBlock(BlockFormat::Bc7, w.bytes.data());
  EXPECT_EQ(value(d, 0, 0), glm::dvec4(255, 1, 129, 255));
  EXPECT_EQ(value(d, 1, 0), glm::dvec4(0, 254, 128, 254));
  // ((64 - 34) 255 + 32) >> 6 = 120; (30 + 34 254 + 32) >> 6 = 135; (30 129 + 34 128 + 32) >> 6 =
  // 128.
  EXPECT_EQ(value(d, 2, 0), glm::dvec4(120, 135, 128, 254));  // (30 255 + 34 254 + 32) >> 6
  // Another mode is not decoded here.
  const uint8_t mode0[16] = {1};
  EXPECT_TRUE(std::isnan(decodeBlock(BlockFormat::Bc7, mode0)[0].value.r));
}

TEST(BlockDecode, Etc2IndividualModeAndEacAlpha) {
  // EAC: base 128, multiplier 8, table 13 {-1, -2, -3, -10, 0, 1, 2, 9}; pixel a (0, 0) index
  // 3 (-10 * 8 = -80), pixel b (0, 1) index 7 (+72), the rest 4 (0).
  uint64_t alpha = uint64_t(128) << 56 | uint64_t(8) << 52 | uint64_t(13) << 48;
  for (int k = 0; k < 16; ++k) alpha |= uint64_t(k == 0 ? 3 : k == 1 ? 7 : 4) << (45 - 3 * k);
  // Colour, individual mode, flip 0: sub-block 1 base (8, 8, 8) -> 136, table 7 (47, 183);
  // sub-block 2 base (15, 0, 1) -> (255, 0, 17), table 0 (2, 8). Pixel (0, 0) index 1 (+183),
  // pixel (1, 0) index 3 (-183), pixel (2, 0) index 2 (-2), pixel (3, 3) index 0 (+2).
  uint64_t colour = uint64_t(0x8F) << 56 | uint64_t(0x80) << 48 | uint64_t(0x81) << 40 |
                    uint64_t(7) << 37 | uint64_t(0) << 34;
  auto index = [&](int x, int y, int v) {
    const int bit = 4 * x + y;
    colour |= uint64_t(v >> 1) << (16 + bit) | uint64_t(v & 1) << bit;
  };
  index(0, 0, 1), index(1, 0, 3), index(2, 0, 2), index(3, 3, 0);
  uint8_t block[16];
  for (int k = 0; k < 8; ++k)
    block[k] = uint8_t(alpha >> (56 - 8 * k)), block[8 + k] = uint8_t(colour >> (56 - 8 * k));
  const DecodedBlock d = decodeBlock(BlockFormat::Etc2Rgba8, block);
  EXPECT_EQ(value(d, 0, 0), glm::dvec4(255, 255, 255, 48));  // 136 + 183 clamped; 128 - 80
  EXPECT_EQ(value(d, 0, 1), glm::dvec4(136 + 47, 136 + 47, 136 + 47, 200));  // index 0
  EXPECT_EQ(value(d, 1, 0), glm::dvec4(0, 0, 0, 128));                       // 136 - 183 clamped
  EXPECT_EQ(value(d, 2, 0), glm::dvec4(253, 0, 15, 128));                    // (255, 0, 17) - 2
  EXPECT_EQ(value(d, 3, 3), glm::dvec4(255, 2, 19, 128));                    // + 2, clamped at 255
  // Differential mode whose red overflows is the T mode: not decoded here.
  uint8_t t[16] = {};
  t[8] = 0xFB, t[11] = 0x02;  // R 31 + 3 > 31, diff bit set
  EXPECT_TRUE(std::isnan(decodeBlock(BlockFormat::Etc2Rgba8, t)[0].value.r));
}

// The suite's own cubes: every texel decodes (no mode outside the decoder), none is all zero,
// and its value names its texel: alone in the cube for BC3, BC7 and ETC2; for BC1 shared only
// by the texels of its block with its parity (2 bits a texel).
TEST(BlockDecode, TheSuitesBlocksNameTheirTexels) {
  const int n = 32;
  for (TexelFormat f :
       {TexelFormat::Bc1, TexelFormat::Bc3, TexelFormat::Bc7, TexelFormat::Etc2Rgba8}) {
    std::map<std::tuple<double, double, double, double>, std::vector<Texel>> byValue;
    for (int face = 0; face < kFaceCount; ++face)
      for (int by = 0; by < n / 4; ++by)
        for (int bx = 0; bx < n / 4; ++bx) {
          const DecodedBlock d = decodeBlock(*blockFormat(f), encodeBlock(f, face, bx, by).data());
          for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 4; ++x) {
              const glm::dvec4 v = value(d, x, y);
              ASSERT_FALSE(std::isnan(v.r)) << formatName(f);
              ASSERT_NE(v, glm::dvec4(0.0)) << formatName(f);
              byValue[{v.r, v.g, v.b, v.a}].push_back({Face(face), 4 * bx + x, 4 * by + y});
            }
        }
    for (const auto& [v, texels] : byValue) {
      if (f != TexelFormat::Bc1) {
        ASSERT_EQ(texels.size(), 1u) << formatName(f);
        continue;
      }
      ASSERT_EQ(texels.size(), 4u);
      for (const Texel& t : texels)
        ASSERT_TRUE(t.face == texels[0].face && t.i / 4 == texels[0].i / 4 &&
                    t.j / 4 == texels[0].j / 4 && t.i % 2 == texels[0].i % 2 &&
                    t.j % 2 == texels[0].j % 2);
    }
    EXPECT_EQ(byValue.size(), f == TexelFormat::Bc1 ? 6u * n * n / 4 : 6u * n * n);
  }
}

// The judge of a compressed cube: the texel the direction selects passes, its neighbours and a
// zero readback fail; an S3TC interpolant rounded in 64ths is a quality warning at worst.
TEST(BlockJudge, TheSelectedTexelPassesItsNeighboursFail) {
  const int n = 32;
  // The centre of texel (13, 22) of +Z: s = (13.5) / 32, t = 22.5 / 32 (Table 8.19: +Z sc = rx,
  // tc = -ry).
  const double s = 13.5 / n, t = 22.5 / n;
  const glm::vec3 dir(float(2 * s - 1), float(-(2 * t - 1)), 1.0f);
  const glm::vec4 in(dir, 0.0f);
  for (TexelFormat f :
       {TexelFormat::Bc1, TexelFormat::Bc3, TexelFormat::Bc7, TexelFormat::Etc2Rgba8}) {
    const ProbeSetup setup{ProbeKind::Lookup, Stage::Fragment, n, true, Method::Builtin, f};
    const JudgeOptions opt = JudgeOptions().forSetup(setup);
    auto texel = [&](int i, int j) {
      const DecodedBlock d =
          decodeBlock(*blockFormat(f), encodeBlock(f, int(Face::PosZ), i / 4, j / 4).data());
      return glm::vec4(value(d, i % 4, j % 4) / 255.0);
    };
    const glm::vec4 right = texel(13, 22);
    EXPECT_EQ(judgeSample(setup, &in, &right, opt).verdict, Verdict::Exact) << formatName(f);
    for (auto [i, j] : {std::pair{12, 22}, {14, 22}, {13, 21}, {13, 23}}) {
      const glm::vec4 wrong = texel(i, j);
      const SampleVerdict v = judgeSample(setup, &in, &wrong, opt);
      EXPECT_EQ(v.verdict, Verdict::Fail) << formatName(f) << " " << i << " " << j;
      EXPECT_EQ(v.failure, Failure::WrongTexel) << formatName(f);
    }
    const glm::vec4 zero(0.0f);
    EXPECT_EQ(judgeSample(setup, &in, &zero, opt).failure, Failure::NotATexel) << formatName(f);
  }
  // BC3's texel (13, 22): colour index 1 (red 0), alpha index 2: 6/7 of 255 = 218.57; a decoder
  // weighing in 64ths gives 255 * 55 / 64 = 219.1, rounded 219: within 1 code (strict); 221 is
  // beyond the strict tier but within the spec tier's 2; 222 within neither.
  const ProbeSetup bc3{ProbeKind::Lookup, Stage::Fragment, n, true,
                       Method::Builtin,   TexelFormat::Bc3};
  const JudgeOptions opt = JudgeOptions().forSetup(bc3);
  const DecodedBlock d =
      decodeBlock(BlockFormat::Bc3, encodeBlock(TexelFormat::Bc3, int(Face::PosZ), 3, 5).data());
  const glm::dvec4 exact = value(d, 1, 2);
  ASSERT_DOUBLE_EQ(exact.a, 6 * 255 / 7.0);
  auto withAlpha = [&](double a) {
    return glm::vec4(glm::dvec4(exact.r, exact.g, exact.b, a) / 255.0);
  };
  const glm::vec4 a219 = withAlpha(219), a220 = withAlpha(220.5), a222 = withAlpha(222);
  EXPECT_EQ(judgeSample(bc3, &in, &a219, opt).verdict, Verdict::Exact);
  EXPECT_EQ(judgeSample(bc3, &in, &a220, opt).verdict, Verdict::QualityWarning);
  EXPECT_EQ(judgeSample(bc3, &in, &a222, opt).verdict, Verdict::Fail);
}

// LINEAR of a compressed cube: the blend of the decoded taps passes; 20 codes off in alpha (one
// row's step of ETC2's alpha, no step of the others': no weight of the taps gives it) fails.
TEST(BlockJudge, LinearIsTheBlendOfDecodedTexels) {
  const int n = 32;
  const glm::vec3 dir(0.31f, -0.17f, 1.0f);
  const glm::vec4 in(dir, 0.0f);
  for (TexelFormat f : {TexelFormat::Bc1, TexelFormat::Bc7, TexelFormat::Etc2Rgba8}) {
    const ProbeSetup setup{ProbeKind::Linear, Stage::Fragment, n, true, Method::Builtin, f};
    const JudgeOptions opt = JudgeOptions().forSetup(setup);
    // The blend by hand: u = s n - 1/2 on +Z, the four taps' decoded values.
    const double s = (double(dir.x) + 1) / 2, t = (-double(dir.y) + 1) / 2;
    const double u = s * n - 0.5, v = t * n - 0.5;
    const int i0 = int(std::floor(u)), j0 = int(std::floor(v));
    const double a = u - i0, b = v - j0;
    auto tap = [&](int i, int j) {
      const DecodedBlock d =
          decodeBlock(*blockFormat(f), encodeBlock(f, int(Face::PosZ), i / 4, j / 4).data());
      return value(d, i % 4, j % 4) / 255.0;
    };
    const glm::dvec4 blend = (1 - a) * (1 - b) * tap(i0, j0) + a * (1 - b) * tap(i0 + 1, j0) +
                             (1 - a) * b * tap(i0, j0 + 1) + a * b * tap(i0 + 1, j0 + 1);
    const glm::vec4 right(blend), off(blend + glm::dvec4(0, 0, 0, 20.0 / 255.0));
    EXPECT_NE(judgeSample(setup, &in, &right, opt).verdict, Verdict::Fail) << formatName(f);
    EXPECT_EQ(judgeSample(setup, &in, &off, opt).verdict, Verdict::Fail) << formatName(f);
  }
}

}  // namespace
}  // namespace envmap
