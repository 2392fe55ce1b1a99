#include "envmap/block.hpp"

#include <algorithm>
#include <cmath>

namespace envmap {
namespace {

constexpr double kNoValue = NAN;

uint64_t littleEndian(const uint8_t* p, int bytes) {
  uint64_t v = 0;
  for (int k = bytes - 1; k >= 0; --k) v = v << 8 | p[k];
  return v;
}
uint64_t bigEndian64(const uint8_t* p) {
  uint64_t v = 0;
  for (int k = 0; k < 8; ++k) v = v << 8 | p[k];
  return v;
}

// A 5:6:5 endpoint widened to 8 bits per channel by replicating the top bits.
glm::dvec3 rgb565(uint32_t c) {
  const uint32_t r = c >> 11 & 31, g = c >> 5 & 63, b = c & 31;
  return {double(r << 3 | r >> 2), double(g << 2 | g >> 4), double(b << 3 | b >> 2)};
}

// The S3TC colour block at `p` into `out` (alpha 255); `fourColours`: BC3's, whatever the order.
void colourBlock(const uint8_t* p, bool fourColours, DecodedBlock& out) {
  const uint32_t c0 = uint32_t(littleEndian(p, 2)), c1 = uint32_t(littleEndian(p + 2, 2));
  const glm::dvec3 e0 = rgb565(c0), e1 = rgb565(c1);
  glm::dvec3 palette[4] = {e0, e1, {}, {}};
  bool interpolated[4] = {false, false, true, true};
  if (fourColours || c0 > c1) {
    palette[2] = (2.0 * e0 + e1) / 3.0;
    palette[3] = (e0 + 2.0 * e1) / 3.0;
  } else {
    palette[2] = (e0 + e1) / 2.0;
    palette[3] = glm::dvec3(0.0);  // black (BC1 RGB: opaque)
    interpolated[3] = false;
  }
  const uint32_t indices = uint32_t(littleEndian(p + 4, 4));
  for (int t = 0; t < 16; ++t) {
    const uint32_t k = indices >> (2 * t) & 3;
    out[size_t(t)] = {glm::dvec4(palette[k], 255.0), uint8_t(interpolated[k] ? 7 : 0)};
  }
}

// BC3's alpha block at `p`: each texel's alpha, and whether it is an interpolant.
void alphaBlock(const uint8_t* p, DecodedBlock& out) {
  const double a0 = p[0], a1 = p[1];
  double palette[8] = {a0, a1};
  bool interpolated[8] = {false, false, true, true, true, true, true, true};
  if (p[0] > p[1]) {
    for (int k = 1; k <= 6; ++k) palette[k + 1] = ((7 - k) * a0 + k * a1) / 7.0;
  } else {
    for (int k = 1; k <= 4; ++k) palette[k + 1] = ((5 - k) * a0 + k * a1) / 5.0;
    palette[6] = 0.0, palette[7] = 255.0;
    interpolated[6] = interpolated[7] = false;
  }
  const uint64_t indices = littleEndian(p + 2, 6);
  for (int t = 0; t < 16; ++t) {
    const auto k = size_t(indices >> (3 * t) & 7);
    out[size_t(t)].value.a = palette[k];
    if (interpolated[k]) out[size_t(t)].interpolated |= 8;
  }
}

// Bits [at, at + n) of the 128-bit little-endian block.
uint32_t bits(const uint8_t* p, int at, int n) {
  uint32_t v = 0;
  for (int k = 0; k < n; ++k) v |= uint32_t(p[(at + k) / 8] >> ((at + k) % 8) & 1) << k;
  return v;
}

void bc7(const uint8_t* p, DecodedBlock& out) {
  static constexpr int kWeights[16] = {0, 4, 9, 13, 17, 21, 26, 30, 34, 38, 43, 47, 51, 55, 60, 64};
  if (bits(p, 0, 7) != 0x40) {  // mode 6 is six 0 bits, then a 1
    out.fill({glm::dvec4(kNoValue), 0});
    return;
  }
  uint32_t e[2][4];
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < 2; ++k) e[k][c] = bits(p, 7 + 14 * c + 7 * k, 7) << 1;
  for (int k = 0; k < 2; ++k)
    for (int c = 0; c < 4; ++c) e[k][c] |= bits(p, 63 + k, 1);  // each endpoint's p-bit
  int at = 65;
  for (int t = 0; t < 16; ++t) {
    const int n = t == 0 ? 3 : 4;  // the anchor's top bit is 0 and not stored
    const int w = kWeights[bits(p, at, n)];
    at += n;
    glm::dvec4 v;
    for (int c = 0; c < 4; ++c) v[c] = double(((64 - w) * e[0][c] + w * e[1][c] + 32) >> 6);
    out[size_t(t)] = {v, 0};
  }
}

int clamp255(int v) {
  return std::clamp(v, 0, 255);
}

void etc2Colour(const uint8_t* p, DecodedBlock& out) {
  static constexpr int kModifiers[8][4] = {
      {2, 8, -2, -8},     {5, 17, -5, -17},   {9, 29, -9, -29},     {13, 42, -13, -42},
      {18, 60, -18, -60}, {24, 80, -24, -80}, {33, 106, -33, -106}, {47, 183, -47, -183}};
  const uint64_t w = bigEndian64(p);
  const bool differential = w >> 33 & 1, flip = w >> 32 & 1;
  int base[2][3];
  for (int c = 0; c < 3; ++c) {
    const int shift = 56 - 8 * c;  // R at bits 63..56, G 55..48, B 47..40
    if (!differential) {
      const int a = int(w >> (shift + 4) & 15), b = int(w >> shift & 15);
      base[0][c] = a * 17, base[1][c] = b * 17;
    } else {
      const int a = int(w >> (shift + 3) & 31);
      int d = int(w >> shift & 7);
      if (d >= 4) d -= 8;
      if (a + d < 0 || a + d > 31) {  // T, H or planar mode: not decoded here
        out.fill({glm::dvec4(kNoValue), 0});
        return;
      }
      base[0][c] = a << 3 | a >> 2, base[1][c] = (a + d) << 3 | (a + d) >> 2;
    }
  }
  const int table[2] = {int(w >> 37 & 7), int(w >> 34 & 7)};
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 4; ++y) {
      const int bit = 4 * x + y;
      const int index = int((w >> (16 + bit) & 1) << 1 | (w >> bit & 1));
      const int sub = flip ? (y >= 2) : (x >= 2);
      const int m = kModifiers[table[sub]][index];
      BlockTexel& t = out[size_t(4 * y + x)];
      for (int c = 0; c < 3; ++c) t.value[c] = clamp255(base[sub][c] + m);
      t.interpolated = 0;
    }
}

void eacAlpha(const uint8_t* p, DecodedBlock& out) {
  static constexpr int kModifiers[16][8] = {
      {-3, -6, -9, -15, 2, 5, 8, 14}, {-3, -7, -10, -13, 2, 6, 9, 12},
      {-2, -5, -8, -13, 1, 4, 7, 12}, {-2, -4, -6, -13, 1, 3, 5, 12},
      {-3, -6, -8, -12, 2, 5, 7, 11}, {-3, -7, -9, -11, 2, 6, 8, 10},
      {-4, -7, -8, -11, 3, 6, 7, 10}, {-3, -5, -8, -11, 2, 4, 7, 10},
      {-2, -6, -8, -10, 1, 5, 7, 9},  {-2, -5, -8, -10, 1, 4, 7, 9},
      {-2, -4, -8, -10, 1, 3, 7, 9},  {-2, -5, -7, -10, 1, 4, 6, 9},
      {-3, -4, -7, -10, 2, 3, 6, 9},  {-1, -2, -3, -10, 0, 1, 2, 9},
      {-4, -6, -8, -9, 3, 5, 7, 8},   {-3, -5, -7, -9, 2, 4, 6, 8}};
  const uint64_t w = bigEndian64(p);
  const int base = int(w >> 56 & 255), multiplier = int(w >> 52 & 15), table = int(w >> 48 & 15);
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 4; ++y) {
      const int k = 4 * x + y;  // pixel a (x 0, y 0) in the top three index bits
      const int index = int(w >> (45 - 3 * k) & 7);
      out[size_t(4 * y + x)].value.a = clamp255(base + kModifiers[table][index] * multiplier);
    }
}

}  // namespace

int blockBytes(BlockFormat f) {
  return f == BlockFormat::Bc1 ? 8 : 16;
}

DecodedBlock decodeBlock(BlockFormat f, const uint8_t* block) {
  DecodedBlock out{};
  switch (f) {
    case BlockFormat::Bc1:
      colourBlock(block, false, out);
      break;
    case BlockFormat::Bc3:
      colourBlock(block + 8, true, out);
      alphaBlock(block, out);
      break;
    case BlockFormat::Bc7:
      bc7(block, out);
      break;
    case BlockFormat::Etc2Rgba8:
      etc2Colour(block + 8, out);
      if (!std::isnan(out[0].value.r)) eacAlpha(block, out);
      break;
  }
  return out;
}

BlockPrecision BlockPrecision::strict() {
  return {0x1p-10, 0.0, 1.0};
}
BlockPrecision BlockPrecision::spec() {
  return {0x1p-10, 0.5, 2.0};
}

bool hasOpenInterpolants(BlockFormat f) {
  return f == BlockFormat::Bc1 || f == BlockFormat::Bc3;
}

bool matchesBlockTexel(const glm::dvec4& got, const BlockTexel& t, BlockFormat f,
                       const BlockPrecision& p) {
  const bool s3tc = hasOpenInterpolants(f);
  for (int c = 0; c < 4; ++c) {
    const double e = p.exact + (!s3tc                     ? 0.0
                                : t.interpolated >> c & 1 ? p.interpolant
                                : c < 3                   ? p.endpoint
                                                          : 0.0);
    if (!(std::fabs(got[c] - t.value[c]) <= e)) return false;
  }
  return true;
}

}  // namespace envmap
