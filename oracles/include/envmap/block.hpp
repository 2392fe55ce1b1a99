// Block-compressed texels: what a 4 x 4 block of a compressed format decodes to, written from
// the formats' own definitions (the Khronos Data Format Specification 1.3, "S3TC Compressed
// Texture Image Formats", "BPTC Compressed Texture Image Formats", "ETC2 Compressed Texture
// Image Formats"; GL 4.6 Appendix C and Vulkan's "Compressed Image Formats" refer to it), not
// from any encoder. Texel (x, y) of a block is index 4 y + x here; values are 8-bit codes
// (0 .. 255, fractional where the format interpolates in thirds or sevenths), alpha too.
//
//   BC1 (RGB): two RGB 5:6:5 endpoints, each channel widened to 8 bits by replicating its top
//       bits; color0 > color1: four colours c0, c1, (2 c0 + c1) / 3, (c0 + 2 c1) / 3, else three
//       and black; 2-bit indices, texel 4 y + x at bits 2 (4 y + x) of the little-endian word.
//   BC3: an alpha block (a0, a1, 3-bit indices: a0 > a1 gives a0, a1 and six interpolants
//       ((7 - k) a0 + k a1) / 7, else four interpolants in fifths, 0 and 255), then a BC1
//       colour block that always takes four colours.
//   BC7: mode 6 (one subset, RGBA endpoints of 7 bits and a p-bit each, 4-bit indices, the
//       anchor's 3), interpolated exactly: ((64 - w) e0 + w e1 + 32) >> 6 with the 16 weights
//       of the 4-bit table. The suite writes mode 6 only: other modes decode as no value (NaN).
//   ETC2 RGBA8 (EAC alpha): the alpha block clamp(base + modifier multiplier) to 0 .. 255, then
//       an ETC2 colour block: individual mode (two 4-bit base colours widened by 17, a table per
//       sub-block, clamp(base + modifier)) and differential mode without overflow; T, H and
//       planar modes, which the suite does not write, decode as no value. ETC indices are
//       column-major: texel (x, y) is bit 4 x + y of each half of the index word, both words
//       big-endian.
//
// The S3TC interpolants are the exact thirds, fifths and sevenths: the format leaves their
// rounding open (decoders divide and truncate, round, or weigh in 64ths, as BC7 does), so each
// decoded texel says which of its channels are (BlockTexel::interpolated) and BlockPrecision says
// how far a conformant decoder may land from it. BC7 and ETC2 are exact integer formulas.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace envmap {

enum class BlockFormat : uint8_t { Bc1, Bc3, Bc7, Etc2Rgba8 };
constexpr int kBlockFormatCount = 4;
// Bytes of one 4 x 4 block: 8 for BC1, 16 for the others.
int blockBytes(BlockFormat f);

struct BlockTexel {
  glm::dvec4 value;      // RGBA in 8-bit codes; NaN where the block uses a mode not decoded here
  uint8_t interpolated;  // bit c: channel c is an S3TC interpolant, whose rounding is open
};
using DecodedBlock = std::array<BlockTexel, 16>;
DecodedBlock decodeBlock(BlockFormat f, const uint8_t* block);

// How far a conformant decoder's texel may be from decodeBlock's, in 8-bit codes, each channel.
//   strict: an interpolant rounded either way to 8 bits (within 1 code); endpoints and the
//           exact formats as decoded, up to the readback's own float conversion.
//   spec:   an interpolant within 2 codes (weights in 64ths, 21/64 and 43/64 for the thirds,
//           are up to 1.33 codes off the exact third over the full 0 .. 255 range, 1.83 once
//           rounded);
//           endpoints within half a code (a 5- or 6-bit channel converted as c / 31 or c / 63
//           instead of by bit replication).
struct BlockPrecision {
  double exact;        // every texel: the readback's float conversion (2^-10 of a code)
  double endpoint;     // S3TC endpoints, beyond `exact`
  double interpolant;  // S3TC interpolants, beyond `exact`
  static BlockPrecision strict();
  static BlockPrecision spec();
};
// Whether the format interpolates with a rounding it leaves open (S3TC: BC1, BC3), so that
// BlockPrecision's endpoint and interpolant terms apply; BC7 and ETC2 decode exactly.
bool hasOpenInterpolants(BlockFormat f);
// Whether `got` (8-bit codes) is a decoder's value of texel t under precision p.
bool matchesBlockTexel(const glm::dvec4& got, const BlockTexel& t, BlockFormat f,
                       const BlockPrecision& p);

}  // namespace envmap
