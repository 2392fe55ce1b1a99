// The compressed cubes' blocks (probe.hpp's encodeBlock): each field written where the format's
// definition puts it (Khronos Data Format Specification 1.3: S3TC, BPTC, ETC2), by hand, so
// that the decoder the judge uses (block.hpp) checks the layout instead of sharing it.
#include <stdexcept>

#include "envmap/probe.hpp"

namespace envmap {
namespace {

// Little-endian bit stream of a 128-bit BC7 block: `n` bits of v at the next position.
struct Bits {
  std::vector<uint8_t>& out;
  int at = 0;
  void put(uint32_t v, int n) {
    for (int k = 0; k < n; ++k, ++at) out[size_t(at / 8)] |= uint8_t((v >> k & 1) << (at % 8));
  }
};

void putLittle(std::vector<uint8_t>& out, size_t at, uint64_t v, int bytes) {
  for (int k = 0; k < bytes; ++k) out[at + size_t(k)] = uint8_t(v >> (8 * k));
}
void putBig(std::vector<uint8_t>& out, size_t at, uint64_t v) {
  for (int k = 0; k < 8; ++k) out[at + size_t(k)] = uint8_t(v >> (56 - 8 * k));
}

// An S3TC colour block at `at`: color0 (31, g, b), color1 (0, g, b) in 5:6:5 (R in the top
// bits, so color0 > color1: four colours), index(x, y) for texel (x, y) at bits 2 (4 y + x).
template <typename Index>
void s3tcColours(std::vector<uint8_t>& out, size_t at, uint32_t g, uint32_t b, Index index) {
  putLittle(out, at, 31u << 11 | g << 5 | b, 2);
  putLittle(out, at + 2, g << 5 | b, 2);
  uint32_t indices = 0;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) indices |= uint32_t(index(x, y)) << (2 * (4 * y + x));
  putLittle(out, at + 4, indices, 4);
}

}  // namespace

std::vector<uint8_t> encodeBlock(TexelFormat f, int face, int bx, int by) {
  const auto format = blockFormat(f);
  if (!format) throw std::invalid_argument("encodeBlock: not a block-compressed format");
  std::vector<uint8_t> out(size_t(blockBytes(*format)), 0);
  const auto g6 = uint32_t(8 * face + bx + 1), b5 = uint32_t(4 * by);  // no texel all 0
  switch (*format) {
    case BlockFormat::Bc1:
      s3tcColours(out, 0, g6, b5, [](int x, int y) { return (x & 1) | (y & 1) << 1; });
      break;
    case BlockFormat::Bc3: {
      out[0] = 255, out[1] = 0;  // a0 > a1: eight alphas
      uint64_t indices = 0;
      for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) indices |= uint64_t(y) << (3 * (4 * y + x));
      putLittle(out, 2, indices, 6);
      s3tcColours(out, 8, g6, b5, [](int x, int) { return x; });
      break;
    }
    case BlockFormat::Bc7: {
      Bits bits{out};
      bits.put(1u << 6, 7);  // mode 6
      const uint32_t e0[4] = {0, uint32_t(30 * bx), uint32_t(30 * by), uint32_t(40 * face + 40)};
      const uint32_t e1[4] = {254, e0[1], e0[2], e0[3]};
      for (int c = 0; c < 4; ++c) bits.put(e0[c] >> 1, 7), bits.put(e1[c] >> 1, 7);
      bits.put(0, 1), bits.put(0, 1);                                 // p-bits
      for (int t = 0; t < 16; ++t) bits.put(uint32_t(t), t ? 4 : 3);  // texel 4 y + x: index t
      break;
    }
    case BlockFormat::Etc2Rgba8: {
      // EAC alpha: base 128, multiplier 8, table 0; pixel (x, y) the (4 x + y)-th index from
      // the top, index y.
      uint64_t alpha = uint64_t(128) << 56 | uint64_t(8) << 52 | uint64_t(0) << 48;
      for (int x = 0; x < 4; ++x)
        for (int y = 0; y < 4; ++y) alpha |= uint64_t(y) << (45 - 3 * (4 * x + y));
      putBig(out, 0, alpha);
      // Individual mode (diff bit 0), flip 0; both sub-blocks' base colours equal, table 3.
      const uint64_t r = uint64_t(3 + face), g = uint64_t(3 + bx), b = uint64_t(3 + by);
      uint64_t colour = (r << 4 | r) << 56 | (g << 4 | g) << 48 | (b << 4 | b) << 40 |
                        uint64_t(3) << 37 | uint64_t(3) << 34;
      for (int x = 0; x < 4; ++x)
        for (int y = 0; y < 4; ++y) {  // index x: its high bit in the upper half
          const int bit = 4 * x + y;
          colour |= uint64_t(x >> 1) << (16 + bit) | uint64_t(x & 1) << bit;
        }
      putBig(out, 8, colour);
      break;
    }
  }
  return out;
}

}  // namespace envmap
