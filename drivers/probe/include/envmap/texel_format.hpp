// The texel formats of the probes' cubes: what each holds of a texel id, how a readback in it
// decodes, and how the cube's texels are packed into it for upload (probe_formats.cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <glm/vec4.hpp>

#include "envmap/block.hpp"
#include "envmap/compare.hpp"

namespace envmap {

// The texel format of the lookup probe's cube map. Its texels hold the id (face, i, j, 1) as
// the format can: RGBA32F and RGBA16F the whole numbers themselves (exact up to 2^24 and 2048),
// RGB10A2 and RGBA8 (UNORM) the numbers over 1023 and 255 (alpha 1), so sizes up to 1024 and
// 256. Only the lookup probe's builtin, lod and manual-face methods take another format than
// RGBA32F. The depth formats D32F (DEPTH_COMPONENT32F, D32_SFLOAT) and D16 (DEPTH_COMPONENT16,
// D16_UNORM) are the compare probes' own, and they take no other.
// The rest, for the lookup's builtin and lod methods (NEAREST), each id as the format holds a
// whole number: RGBA8_SNORM k / 127; RGB565, RGBA4 and RGB5A1 (packed UNORM, R in the high
// bits) k over 31, 63 or 15 per channel, alpha 1 where there is none; SRGB8_ALPHA8 the code k,
// decoded by the sRGB curve; RGB9E5 (one shared exponent) and R11G11B10F (unsigned floats of
// 6, 6 and 5 mantissa bits) the numbers exactly; and the integer formats RGBA8UI, RGBA8I,
// RGBA32UI, RGBA32I (usamplerCube, isamplerCube) the numbers themselves, the 32-bit ones for
// the gather probe's packed ids too.
// The block-compressed formats BC1 (RGB), BC3, BC7 and ETC2 RGBA8 (EAC alpha) cannot hold a
// texel id per texel: their cubes are written block by block (encodeBlock) so that every texel's
// decoded value (block.hpp) names its block by its constant channels and its place in the block
// by the interpolated ones, and the judge finds the texel whose decoded value the readback is.
enum class TexelFormat : uint8_t {
  Rgba32f,
  Rgba16f,
  Rgb10a2,
  Rgba8,
  D32f,
  D16,
  Rgba8Snorm,
  Rgb565,
  Rgba4,
  Rgb5a1,
  Srgb8A8,
  Rgb9e5,
  R11g11b10f,
  Rgba8ui,
  Rgba8i,
  Rgba32ui,
  Rgba32i,
  Bc1,
  Bc3,
  Bc7,
  Etc2Rgba8,
};
constexpr int kTexelFormatCount = 21;
std::string_view formatName(TexelFormat f);  // "rgba32f", "rgba16f", "rgb10a2", "rgba8", ...
std::optional<TexelFormat> formatFromName(std::string_view name);
// The largest face size whose texel ids the format holds (depth formats: compareDepthCode's).
int formatMaxSize(TexelFormat f);
bool isDepthFormat(TexelFormat f);    // d32f, d16
bool isIntegerFormat(TexelFormat f);  // rgba8ui, rgba8i, rgba32ui, rgba32i (NEAREST only)
bool isSignedInteger(TexelFormat f);  // rgba8i, rgba32i
size_t formatBytes(TexelFormat f);    // bytes a texel; 0 for the block-compressed formats
// The block-compressed formats' own: BC1, BC3, BC7, ETC2 RGBA8 (block.hpp), else nothing.
std::optional<BlockFormat> blockFormat(TexelFormat f);
bool isCompressedFormat(TexelFormat f);
// Block (bx, by) of face `face` of a compressed cube, its blockBytes written field by field
// from the format's definition (independently of block.hpp's decoder). The texels of a block
// name it and their place in it, every block of a face of up to 32 x 32 (formatMaxSize) apart:
//   BC1:  color0 (31, 8 face + bx + 1, 4 by), color1 (0, 8 face + bx + 1, 4 by) in 5:6:5, four
//         colours; texel (x, y) index (x mod 2) + 2 (y mod 2): red 255, 0, 170 or 85 (2 x 2
//         apart).
//   BC3:  that colour block with index x; alpha a0 255, a1 0 (eight values), index y.
//   BC7:  mode 6, endpoints (0, 30 bx, 30 by, 40 face + 40) and (254, 30 bx, 30 by, 40 face +
//         40), p-bits 0; texel (x, y) index 4 y + x: sixteen reds 0 .. 254 at the table's
//         weights.
//   ETC2: individual mode, both sub-blocks of base colour (3 + face, 3 + bx, 3 + by) (4 bits,
//         times 17) and table 3 (+-13, +-42), texel (x, y) index x; EAC alpha base 128,
//         multiplier 8, table 0, index y. Each channel 17 k + m names k and m (no two of 13,
//         42, -13, -42 differ by a multiple of 17).
// No texel of any is (0, 0, 0, 0), so that a tap read as zero is no texel.
std::vector<uint8_t> encodeBlock(TexelFormat f, int face, int bx, int by);
// How the depth format compares (compare.hpp): D16 fixed point of 16 bits, D32F float.
DepthFormat depthFormat(TexelFormat f);
// A readback of a cube in format f as the RGBA32F id it stands for: each channel within 2^-10
// of k / scale (scale 255, 1023 or 3 for 2-bit alpha; 127 SNORM; 31, 63, 15 and 1 for the
// 16-bit packed formats, within one 8-bit step more unless `exact`, as an 8-bit store gives
// them) becomes k; an sRGB channel the code whose decode it stands nearest, within a quarter
// of the gap to either neighbour's if `exact`, else within half; anything else NaN, so that it
// decodes as no texel. The `exact` decode is the strict tier's, the other the spec tier's.
glm::vec4 canonicalTexel(const glm::vec4& v, TexelFormat f, bool exact = false);
// Whether the `exact` decode of format f differs from the other (the 16-bit packed UNORM
// formats and sRGB): the strict and spec tiers of its decode.
bool hasTieredDecode(TexelFormat f);
// Channel c's UNORM or SNORM scale in format f (2^b - 1, or 2^(b-1) - 1), 0 where the channel
// holds its number as is (the float and integer formats, RGBA32F).
double channelScale(TexelFormat f, int c);
// A LINEAR readback of a cube in format f as the blend of RGBA32F ids it stands for: each
// UNORM or SNORM colour channel times its scale, unrounded (the blend of k / scale is the
// blend of k over scale); float channels and alpha as they are. Not for sRGB, whose blend is
// of decoded codes, nor for integer formats, which do not filter.
glm::vec4 filteredIds(const glm::vec4& v, TexelFormat f);
// Whether LINEAR filtering of format f is judged as the blend of ids (filteredIds): every
// colour format but sRGB (whose blend is of decoded codes: sRGB LINEAR is judged against the
// decoded texels instead), integer and depth ones (the compare probes' own) and the compressed
// ones (judged against their decoded blocks).
bool filtersAsIds(TexelFormat f);
// The sRGB EOTF of code k, 0 .. 255 (GL 4.6 §8.24, Vulkan's "sRGB EOTF").
double srgbDecode(int k);
// The cube's RGBA32F ids packed as format f's bytes (a compressed format's: its blocks,
// encodeBlock's, face after face, row of blocks after row; RGBA8, RGB10A2 as
// A2B10G10R10_UNORM_PACK32 / GL_UNSIGNED_INT_2_10_10_10_REV, RGBA16F as binary16 halves; the
// depth formats the red channel alone, D32F as float, D16 as the 16-bit whole number m of
// m / 65535).
std::vector<uint8_t> packTexels(const std::vector<float>& rgba32f, TexelFormat f);
// The bytes to upload for format f: RGBA32F's own, uncopied (up to 96 MiB at 1024 x 1024), or
// packTexels' into `packed`.
std::span<const uint8_t> texelBytes(const std::vector<float>& rgba32f, TexelFormat f,
                                    std::vector<uint8_t>& packed);
// A picture's colours (CubeImage::colours) as format f's bytes, converted as the APIs convert
// floats for upload: UNORM by round(clamp(c, 0, 1) (2^b - 1)) (GL 4.6 §2.3.5.1, Vulkan
// "Conversion from Floating-Point to Normalized Fixed-Point"), RGBA16F to the nearest binary16;
// RGBA32F, RGBA16F, RGBA8 and RGB10A2 only (Driver::unsupported refuses the others).
std::vector<uint8_t> packColours(const std::vector<float>& rgba32f, TexelFormat f);
bool packsColours(TexelFormat f);  // the formats packColours converts to

}  // namespace envmap
