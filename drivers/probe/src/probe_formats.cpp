// The texel formats: names, sizes, decoding (what a format stores of a texel id) and packing
// the RGBA32F texels into each (probe.hpp).
#include "envmap/probe.hpp"

#include "envmap/colour.hpp"
#include "envmap/names.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <deque>
#include <mutex>
#include <utility>

#include <glm/gtc/matrix_transform.hpp>

namespace envmap {
namespace {

constexpr std::array<std::string_view, kTexelFormatCount> kFormatNames = {
    "rgba32f", "rgba16f",  "rgb10a2", "rgba8",    "d32f",   "d16",        "rgba8-snorm",
    "rgb565",  "rgba4",    "rgb5a1",  "srgb8-a8", "rgb9e5", "r11g11b10f", "rgba8ui",
    "rgba8i",  "rgba32ui", "rgba32i", "bc1",      "bc3",    "bc7",        "etc2-rgba8"};
static_assert(!kFormatNames.back().empty(), "a name for every TexelFormat");

}  // namespace

std::vector<std::string> formatNames() {
  return {kFormatNames.begin(), kFormatNames.end()};
}

std::string_view formatName(TexelFormat f) {
  return kFormatNames[int(f)];
}
std::optional<TexelFormat> formatFromName(std::string_view name) {
  return fromName<TexelFormat>(kFormatNames, name);
}
int formatMaxSize(TexelFormat f) {
  // The largest i + 1 (and j + 1) every channel holds exactly: SNORM8 127, RGB565 B's 5 bits,
  // RGBA4 4 bits, RGB5A1 5 bits, RGB9E5 9 mantissa bits at exponent 0, R11G11B10F B's 6
  // significant bits (whole numbers to 64), RGBA8I 127; the compressed cubes 8 blocks a row
  // (encodeBlock).
  static constexpr int kMax[kTexelFormatCount] = {
      1 << 20, 2048, 1024, 256, kCompareMaxSize, kCompareMaxSize, 128, 32, 16, 32, 256,
      512,     64,   256,  128, 1 << 20,         1 << 20,         32,  32, 32, 32};
  return kMax[int(f)];
}
bool isDepthFormat(TexelFormat f) {
  return f == TexelFormat::D32f || f == TexelFormat::D16;
}
bool isIntegerFormat(TexelFormat f) {
  return f >= TexelFormat::Rgba8ui && f <= TexelFormat::Rgba32i;
}
bool isSignedInteger(TexelFormat f) {
  return f == TexelFormat::Rgba8i || f == TexelFormat::Rgba32i;
}
size_t formatBytes(TexelFormat f) {
  static constexpr size_t kBytes[kTexelFormatCount] = {16, 8, 4, 4, 4,  2,  4, 2, 2, 2, 4,
                                                       4,  4, 4, 4, 16, 16, 0, 0, 0, 0};
  return kBytes[int(f)];
}
TexelFormat defaultFormat(ProbeKind k) {
  return compares(k) ? TexelFormat::D32f : TexelFormat::Rgba32f;
}
DepthFormat depthFormat(TexelFormat f) {
  return {f == TexelFormat::D16 ? 16 : 0};
}

double srgbDecode(int k) {
  return srgbDecode(k / 255.0);
}

namespace {

// The code whose decode a readback channel stands for: the nearest, where the readback lies
// within a quarter of the gap to either neighbour's decode (`exact`), or nearer it than halfway
// (neither spec states the decode's precision: the quarter keeps room between codes, the half
// is the loosest rule that still names one code); NaN otherwise.
float srgbCode(float v, bool exact) {
  static const std::array<double, 256> decoded = [] {
    std::array<double, 256> d{};
    for (int k = 0; k < 256; ++k) d[size_t(k)] = srgbDecode(k);
    return d;
  }();
  const auto it = std::lower_bound(decoded.begin(), decoded.end(), double(v));
  int k = int(it - decoded.begin());
  if (k == 256 || (k > 0 && double(v) - decoded[size_t(k - 1)] < decoded[size_t(k)] - double(v)))
    --k;
  const double lo = k > 0 ? decoded[size_t(k - 1)] : -1.0,
               hi = k < 255 ? decoded[size_t(k + 1)] : 2.0;
  const double d = decoded[size_t(k)];
  const double part = exact ? 0.25 : 0.5;
  const bool near = double(v) >= d - (d - lo) * part && double(v) <= d + (hi - d) * part;
  return near ? float(k) : NAN;
}

}  // namespace

bool hasTieredDecode(TexelFormat f) {
  return f == TexelFormat::Rgb565 || f == TexelFormat::Rgba4 || f == TexelFormat::Rgb5a1 ||
         f == TexelFormat::Srgb8A8;
}

double channelScale(TexelFormat f, int c) {
  static constexpr double kScale[kTexelFormatCount][4] = {
      {0, 0, 0, 0},        {0, 0, 0, 0},         {1023, 1023, 1023, 3}, {255, 255, 255, 255},
      {0, 0, 0, 0},        {0, 0, 0, 0},         {127, 127, 127, 127},  {31, 63, 31, 0},
      {15, 15, 15, 15},    {31, 31, 31, 1},      {0, 0, 0, 255},        {0, 0, 0, 0},
      {0, 0, 0, 0},        {0, 0, 0, 0},         {0, 0, 0, 0},          {0, 0, 0, 0},
      {0, 0, 0, 0},        {255, 255, 255, 255}, {255, 255, 255, 255},  {255, 255, 255, 255},
      {255, 255, 255, 255}};
  return kScale[int(f)][c];
}

glm::vec4 filteredIds(const glm::vec4& v, TexelFormat f) {
  glm::vec4 out = v;
  for (int c = 0; c < 3; ++c)
    if (const double scale = channelScale(f, c); scale > 0.0) out[c] = float(double(v[c]) * scale);
  return out;
}

bool filtersAsIds(TexelFormat f) {
  return f != TexelFormat::Srgb8A8 && !isIntegerFormat(f) && !isDepthFormat(f) &&
         !isCompressedFormat(f);
}

glm::vec4 canonicalTexel(const glm::vec4& v, TexelFormat f, bool exact) {
  glm::vec4 out;
  for (int c = 0; c < 4; ++c) {
    const double scale = channelScale(f, c);  // 0: the channel holds the number as is
    if (f == TexelFormat::Srgb8A8 && c < 3) {
      out[c] = srgbCode(v[c], exact);
    } else if (scale == 0.0) {
      out[c] = v[c];
    } else {
      // A UNORM channel of fewer than 8 bits may come back through 8 bits (k bit-replicated,
      // over 255): GL 4.6 §8.5.1 lets the GL store a sized internal format at another
      // resolution, so the readback may lie up to one 8-bit step from k / (2^b - 1); `exact`,
      // the conversion's own c / (2^b - 1) (GL 4.6 §2.3.5.1, Vulkan's "Conversion from
      // Normalized Fixed-Point to Floating-Point").
      const double slack =
          0x1p-10 +
          (hasTieredDecode(f) && !exact && scale > 1.0 && scale < 255.0 ? scale / 255.0 : 0.0);
      const double k = std::round(double(v[c]) * scale);
      out[c] = std::fabs(double(v[c]) * scale - k) <= slack ? float(c < 3 ? k : k / scale) : NAN;
    }
  }
  return out;
}

namespace {

// An unsigned float of `mantissa` bits and a 5-bit exponent (bias 15) holding whole number n
// exactly (n < 2^(mantissa + 1)): R11G11B10F's channels.
uint32_t smallFloat(uint32_t n, int mantissa) {
  if (n == 0) return 0;
  const int e = 31 - __builtin_clz(n);  // n = 1.m * 2^e
  return uint32_t(e + 15) << mantissa | ((n << (mantissa - e)) & ((1u << mantissa) - 1));
}

// Texel id (r, g, b, 1) as format f's bytes, for the formats after D16: each channel the whole
// number itself (canonicalTexel's inverse), alpha the format's 1.
void packId(const float* id, TexelFormat f, uint8_t* out) {
  const uint32_t r = uint32_t(id[0]), g = uint32_t(id[1]), b = uint32_t(id[2]);
  auto put16 = [&](uint32_t v) {
    const auto h = uint16_t(v);
    std::memcpy(out, &h, 2);
  };
  auto put32 = [&](uint32_t v) { std::memcpy(out, &v, 4); };
  switch (f) {
    case TexelFormat::Rgba8Snorm:  // k / 127, alpha 127
      out[0] = uint8_t(r), out[1] = uint8_t(g), out[2] = uint8_t(b), out[3] = 127;
      break;
    case TexelFormat::Rgb565:  // R5 G6 B5, R in the high bits
      put16(r << 11 | g << 5 | b);
      break;
    case TexelFormat::Rgba4:  // R4 G4 B4 A4, alpha 15
      put16(r << 12 | g << 8 | b << 4 | 15u);
      break;
    case TexelFormat::Rgb5a1:  // R5 G5 B5 A1, alpha 1
      put16(r << 11 | g << 6 | b << 1 | 1u);
      break;
    case TexelFormat::Srgb8A8:  // the codes; alpha 255 (linear)
    case TexelFormat::Rgba8ui:
    case TexelFormat::Rgba8i:  // alpha the number 1 for the integer formats
      out[0] = uint8_t(r), out[1] = uint8_t(g), out[2] = uint8_t(b);
      out[3] = f == TexelFormat::Srgb8A8 ? 255 : 1;
      break;
    case TexelFormat::Rgb9e5:  // mantissas of 9 bits at exponent 24 - 15 - 9 = 0: n itself
      put32(r | g << 9 | b << 18 | 24u << 27);
      break;
    case TexelFormat::R11g11b10f:  // R in the low bits
      put32(smallFloat(r, 6) | smallFloat(g, 6) << 11 | smallFloat(b, 5) << 22);
      break;
    default: {  // RGBA32UI, RGBA32I: the numbers, alpha 1
      const uint32_t v[4] = {r, g, b, uint32_t(id[3])};
      std::memcpy(out, v, 16);
      break;
    }
  }
}

}  // namespace

std::vector<uint8_t> packTexels(const std::vector<float>& rgba32f, TexelFormat f) {
  std::vector<uint8_t> out;
  const size_t texels = rgba32f.size() / 4;
  // The nearest whole number (lround's, for ids >= 0 without its library call), masked.
  auto unorm = [](float id, double scale) {
    return uint32_t(id >= 0.0f ? int64_t(double(id) + 0.5) : std::lround(id)) & uint32_t(scale);
  };
  switch (f) {
    case TexelFormat::Rgba32f:
      out.resize(rgba32f.size() * 4);
      std::memcpy(out.data(), rgba32f.data(), out.size());
      break;
    case TexelFormat::Rgba16f:  // whole numbers below 2048: exact in binary16
      out.resize(texels * 8);
      for (size_t k = 0; k < rgba32f.size(); ++k) {
        const uint32_t n = uint32_t(rgba32f[k]);
        uint16_t h = 0;
        if (n > 0) {
          const int e = 31 - __builtin_clz(n);  // n = 1.m * 2^e, e < 11
          h = uint16_t((e + 15) << 10 | ((n << (10 - e)) & 0x3ff));
        }
        std::memcpy(&out[k * 2], &h, 2);
      }
      break;
    case TexelFormat::Rgb10a2:  // R in the low bits, alpha 3 (1.0)
      out.resize(texels * 4);
      for (size_t t = 0; t < texels; ++t) {
        const float* id = &rgba32f[t * 4];
        const uint32_t p =
            unorm(id[0], 1023) | unorm(id[1], 1023) << 10 | unorm(id[2], 1023) << 20 | 3u << 30;
        std::memcpy(&out[t * 4], &p, 4);
      }
      break;
    case TexelFormat::Rgba8:
      out.resize(texels * 4);
      for (size_t t = 0; t < texels; ++t)
        for (int c = 0; c < 4; ++c)
          out[t * 4 + c] = c < 3 ? uint8_t(unorm(rgba32f[t * 4 + c], 255)) : 255;
      break;
    case TexelFormat::D32f:
      out.resize(texels * 4);
      for (size_t t = 0; t < texels; ++t) std::memcpy(&out[t * 4], &rgba32f[t * 4], 4);
      break;
    case TexelFormat::D16:  // m / 65535 back to m
      out.resize(texels * 2);
      for (size_t t = 0; t < texels; ++t) {
        const auto m = uint16_t(std::lround(double(rgba32f[t * 4]) * 65535.0));
        std::memcpy(&out[t * 2], &m, 2);
      }
      break;
    case TexelFormat::Bc1:
    case TexelFormat::Bc3:
    case TexelFormat::Bc7:
    case TexelFormat::Etc2Rgba8: {  // the faces' blocks; the size from the ids' count
      const int n = int(std::lround(std::sqrt(double(texels / kFaceCount))));
      for (int face = 0; face < kFaceCount; ++face)
        for (int by = 0; by < n / 4; ++by)
          for (int bx = 0; bx < n / 4; ++bx) {
            const std::vector<uint8_t> block = encodeBlock(f, face, bx, by);
            out.insert(out.end(), block.begin(), block.end());
          }
      break;
    }
    default:
      out.resize(texels * formatBytes(f));
      for (size_t t = 0; t < texels; ++t) packId(&rgba32f[t * 4], f, &out[t * formatBytes(f)]);
      break;
  }
  return out;
}

std::optional<BlockFormat> blockFormat(TexelFormat f) {
  switch (f) {
    case TexelFormat::Bc1:
      return BlockFormat::Bc1;
    case TexelFormat::Bc3:
      return BlockFormat::Bc3;
    case TexelFormat::Bc7:
      return BlockFormat::Bc7;
    case TexelFormat::Etc2Rgba8:
      return BlockFormat::Etc2Rgba8;
    default:
      return std::nullopt;
  }
}
bool isCompressedFormat(TexelFormat f) {
  return blockFormat(f).has_value();
}

std::span<const uint8_t> texelBytes(const std::vector<float>& rgba32f, TexelFormat f,
                                    std::vector<uint8_t>& packed) {
  if (f == TexelFormat::Rgba32f)
    return {reinterpret_cast<const uint8_t*>(rgba32f.data()), rgba32f.size() * sizeof(float)};
  packed = packTexels(rgba32f, f);
  return packed;
}

namespace {

// The binary16 nearest to f, ties to even (IEEE 754 roundTiesToEven, what the APIs' float to
// half conversion does).
uint16_t nearestHalf(float f) {
  uint32_t x;
  std::memcpy(&x, &f, 4);
  const auto sign = uint16_t((x >> 16) & 0x8000);
  x &= 0x7fffffff;
  if (x >= 0x7f800000) return sign | (x > 0x7f800000 ? 0x7e00 : 0x7c00);  // NaN, infinity
  if (x >= 0x477ff000) return sign | 0x7c00;  // 65520 and above round to infinity
  if (x < 0x38800000) {                       // below 2^-14: a subnormal, m 2^-24
    float v;
    std::memcpy(&v, &x, 4);
    return sign | uint16_t(std::nearbyint(v * 16777216.0f));  // exact scaling, ties to even
  }
  // Rebias the exponent (127 to 15) and round 23 bits of mantissa to 10, ties to even.
  return sign | uint16_t((x + 0xc8000fffu + ((x >> 13) & 1)) >> 13);
}

}  // namespace

bool packsColours(TexelFormat f) {
  return f == TexelFormat::Rgba32f || f == TexelFormat::Rgba16f || f == TexelFormat::Rgba8 ||
         f == TexelFormat::Rgb10a2;
}

std::vector<uint8_t> packColours(const std::vector<float>& rgba32f, TexelFormat f) {
  auto unorm = [](float c, double max) {
    return uint32_t(std::lround(std::clamp(double(c), 0.0, 1.0) * max));  // NaN: clamp gives 0
  };
  std::vector<uint8_t> out;
  const size_t texels = rgba32f.size() / 4;
  switch (f) {
    case TexelFormat::Rgba32f:
      out.resize(rgba32f.size() * 4);
      std::memcpy(out.data(), rgba32f.data(), out.size());
      break;
    case TexelFormat::Rgba16f:
      out.resize(texels * 8);
      for (size_t k = 0; k < rgba32f.size(); ++k) {
        const uint16_t h = nearestHalf(rgba32f[k]);
        std::memcpy(&out[k * 2], &h, 2);
      }
      break;
    case TexelFormat::Rgb10a2:
      out.resize(texels * 4);
      for (size_t t = 0; t < texels; ++t) {
        const float* c = &rgba32f[t * 4];
        const uint32_t p = unorm(c[0], 1023) | unorm(c[1], 1023) << 10 | unorm(c[2], 1023) << 20 |
                           unorm(c[3], 3) << 30;
        std::memcpy(&out[t * 4], &p, 4);
      }
      break;
    case TexelFormat::Rgba8:
      out.resize(texels * 4);
      for (size_t k = 0; k < rgba32f.size(); ++k) out[k] = uint8_t(unorm(rgba32f[k], 255));
      break;
    default:
      throw std::invalid_argument("a picture's colours are not uploaded as " +
                                  std::string(formatName(f)));
  }
  return out;
}

std::span<const uint8_t> cubeBytes(const CubeImage& img, TexelFormat f,
                                   std::vector<uint8_t>& packed) {
  if (!img.colours) return texelBytes(img.rgba32f, f, packed);
  packed = packColours(img.rgba32f, f);
  return packed;
}

}  // namespace envmap
