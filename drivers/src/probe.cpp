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

constexpr std::array<std::string_view, kProbeKindCount> kProbeNames = {
    "lookup",         "faces", "reflect", "refract", "envmap-reflect", "envmap-refract", "linear",
    "linear-corners", "mip",   "gather",  "compare", "compare-linear", "render"};
constexpr std::array<std::string_view, 2> kStageNames = {"fragment", "compute"};
// clang-format off
constexpr std::array<std::string_view, kMethodCount> kMethodNames = {
    "builtin",           "explicit",              "seed",              "explicit-precise",
    "seed-precise",      "heckbert",              "mediump",           "lod",
    "manual-face",       "float16",               "sphere-map",        "equirect",
    "dual-paraboloid",   "octahedral",            "grad",              "bias",
    "query-lod",         "blue-alpha",            "gather",            "texgen-normal-map",
    "texgen-reflection-map", "texgen-sphere-map"};
// clang-format on
static_assert(!kMethodNames.back().empty(), "a name for every Method");

constexpr std::array<std::string_view, kWrapCount> kWrapNames = {
    "clamp-to-edge", "repeat", "mirrored-repeat", "clamp-to-border"};

constexpr std::array<std::string_view, kRenderPathCount> kRenderPathNames = {"per-face", "layered",
                                                                             "copy"};
constexpr std::array<std::string_view, kUploadCount> kUploadNames = {"storage", "per-face",
                                                                     "pixel-buffer", "all-faces"};

constexpr std::array<std::string_view, kTexelFormatCount> kFormatNames = {
    "rgba32f", "rgba16f",  "rgb10a2", "rgba8",    "d32f",   "d16",        "rgba8-snorm",
    "rgb565",  "rgba4",    "rgb5a1",  "srgb8-a8", "rgb9e5", "r11g11b10f", "rgba8ui",
    "rgba8i",  "rgba32ui", "rgba32i", "bc1",      "bc3",    "bc7",        "etc2-rgba8"};
static_assert(!kFormatNames.back().empty(), "a name for every TexelFormat");

constexpr std::array<std::string_view, kCompareOpCount> kCompareOpNames = {
    "never", "less", "equal", "less-or-equal", "greater", "not-equal", "greater-or-equal",
    "always"};

// The seed's colours, in layer order +X -X +Y -Y +Z -Z.
constexpr uint8_t kSeedColours[kFaceCount][3] = {{255, 0, 0},   {0, 255, 0},   {0, 0, 255},
                                                 {0, 255, 255}, {255, 0, 255}, {255, 255, 0}};

bool isIndex(float v, int size) {
  return v >= 0.0f && v < float(size) && v == float(int(v));  // a whole number in range
}

}  // namespace

std::string_view probeName(ProbeKind k) {
  return kProbeNames[int(k)];
}
std::optional<ProbeKind> probeFromName(std::string_view name) {
  return fromName<ProbeKind>(kProbeNames, name);
}
std::string_view stageName(Stage s) {
  return kStageNames[int(s)];
}
std::optional<Stage> stageFromName(std::string_view name) {
  return fromName<Stage>(kStageNames, name);
}

std::string_view wrapName(Wrap w) {
  return kWrapNames[int(w)];
}
std::optional<Wrap> wrapFromName(std::string_view name) {
  return fromName<Wrap>(kWrapNames, name);
}

std::string_view uploadName(Upload u) {
  return kUploadNames[int(u)];
}
std::optional<Upload> uploadFromName(std::string_view name) {
  return fromName<Upload>(kUploadNames, name);
}
std::vector<std::string> uploadNames() {
  return {kUploadNames.begin(), kUploadNames.end()};
}

std::string_view renderPathName(RenderPath p) {
  return kRenderPathNames[int(p)];
}
std::optional<RenderPath> renderPathFromName(std::string_view name) {
  return fromName<RenderPath>(kRenderPathNames, name);
}
std::vector<std::string> renderPathNames() {
  return {kRenderPathNames.begin(), kRenderPathNames.end()};
}

std::array<glm::mat4, kFaceCount> cubeCameras() {
  // Each face's axis and up, in layer order +X -X +Y -Y +Z -Z.
  static const std::array<std::pair<glm::vec3, glm::vec3>, kFaceCount> kViews = {{
      {{1, 0, 0}, {0, -1, 0}},
      {{-1, 0, 0}, {0, -1, 0}},
      {{0, 1, 0}, {0, 0, 1}},
      {{0, -1, 0}, {0, 0, -1}},
      {{0, 0, 1}, {0, -1, 0}},
      {{0, 0, -1}, {0, -1, 0}},
  }};
  const glm::mat4 projection = glm::perspective(glm::radians(90.0f), 1.0f, 0.5f, 2.0f);
  std::array<glm::mat4, kFaceCount> cameras;
  for (int f = 0; f < kFaceCount; ++f)
    cameras[f] =
        glm::inverse(projection * glm::lookAt(glm::vec3(0.0f), kViews[f].first, kViews[f].second));
  return cameras;
}

uint64_t sourceKey(const ProbeSetup& setup) {
  if (setup.content) return uint64_t(reinterpret_cast<uintptr_t>(setup.content.get())) | 1;
  if (!setup.cameras) return 0;
  uint64_t h = 1469598103934665603ull;
  const auto* bytes = reinterpret_cast<const uint8_t*>(setup.cameras->data());
  for (size_t k = 0; k < sizeof(*setup.cameras); ++k) h = (h ^ bytes[k]) * 1099511628211ull;
  return h | 1;
}

std::string_view compareOpName(CompareOp op) {
  return kCompareOpNames[int(op)];
}
std::optional<CompareOp> compareOpFromName(std::string_view name) {
  return fromName<CompareOp>(kCompareOpNames, name);
}

std::string_view methodName(Method m) {
  return kMethodNames[int(m)];
}
std::optional<Method> methodFromName(std::string_view name) {
  return fromName<Method>(kMethodNames, name);
}

bool methodApplies(ProbeKind k, Method m) {
  switch (m) {
    case Method::Builtin:
      return true;
    case Method::Explicit:
      return k == ProbeKind::Reflect || k == ProbeKind::Refract;
    case Method::Seed:
    case Method::SeedPrecise:
      return k == ProbeKind::Reflect;
    case Method::ExplicitPrecise:
      return k == ProbeKind::Reflect || k == ProbeKind::Refract;
    case Method::Heckbert:
      return k == ProbeKind::Refract;
    case Method::Mediump:
    case Method::Float16:
      return k == ProbeKind::Reflect || k == ProbeKind::Refract;
    case Method::Lod:
      return k == ProbeKind::Lookup || k == ProbeKind::Mip;
    case Method::Grad:
    case Method::Bias:
    case Method::QueryLod:
      return k == ProbeKind::Mip;
    case Method::BlueAlpha:
      return k == ProbeKind::Gather;
    case Method::Gather:
      return k == ProbeKind::Compare;
    case Method::ManualFace:
    case Method::TexgenNormalMap:
    case Method::TexgenReflectionMap:
    case Method::TexgenSphereMap:
    case Method::SphereMap:
    case Method::Equirect:
    case Method::DualParaboloid:
    case Method::Octahedral:
      return k == ProbeKind::Lookup;
  }
  return false;
}

bool fixedFunction(Method m) {
  return m == Method::TexgenNormalMap || m == Method::TexgenReflectionMap ||
         m == Method::TexgenSphereMap;
}

bool implicitDerivatives(ProbeKind k, Method m) {
  return k == ProbeKind::Mip &&
         (m == Method::Builtin || m == Method::Bias || m == Method::QueryLod);
}

std::optional<Parameterization> parameterizationOf(Method m) {
  // The methods that sample another parameterization than the cube, each joined to its map by
  // name, not by its place in either enum.
  static constexpr std::pair<Method, Parameterization> kMaps[] = {
      {Method::SphereMap, Parameterization::Sphere},
      {Method::TexgenSphereMap, Parameterization::Sphere},
      {Method::Equirect, Parameterization::Equirect},
      {Method::DualParaboloid, Parameterization::DualParaboloid},
      {Method::Octahedral, Parameterization::Octahedral}};
  for (const auto& [method, map] : kMaps)
    if (method == m) return map;
  return std::nullopt;
}

MapImage mapImageFor(Parameterization p, int faceSize) {
  MapImage img{mapLayout(p, faceSize), {}};
  const MapLayout& m = img.layout;
  img.rgba32f.resize(size_t(m.texels()) * 4);
  float* out = img.rgba32f.data();
  for (int l = 0; l < m.layers; ++l)
    for (int j = 0; j < m.height; ++j)
      for (int i = 0; i < m.width; ++i, out += 4)
        out[0] = float(l), out[1] = float(i), out[2] = float(j), out[3] = 1.0f;
  return img;
}

std::optional<MapTexel> decodeMapTexel(const glm::vec4& v, const MapLayout& m) {
  if (!isIndex(v.x, m.layers) || !isIndex(v.y, m.width) || !isIndex(v.z, m.height) || v.w != 1.0f)
    return std::nullopt;
  return MapTexel{int(v.x), int(v.y), int(v.z)};
}

bool declaresPrecise(Method m) {
  return m == Method::ExplicitPrecise || m == Method::SeedPrecise;
}

std::vector<std::string> probeNames() {
  return {kProbeNames.begin(), kProbeNames.end()};
}
std::vector<std::string> stageNames() {
  return {kStageNames.begin(), kStageNames.end()};
}
std::vector<std::string> methodNames() {
  return {kMethodNames.begin(), kMethodNames.end()};
}
std::vector<std::string> formatNames() {
  return {kFormatNames.begin(), kFormatNames.end()};
}
std::vector<std::string> wrapNames() {
  return {kWrapNames.begin(), kWrapNames.end()};
}
std::vector<std::string> compareOpNames() {
  return {kCompareOpNames.begin(), kCompareOpNames.end()};
}

int inputVec4s(ProbeKind k) {
  if (k == ProbeKind::Mip) return 3;
  return k == ProbeKind::Lookup || k == ProbeKind::Faces || filtersLinear(k) ||
                 k == ProbeKind::Gather || compares(k) || k == ProbeKind::Render
             ? 1
             : 2;
}
bool mipmapped(ProbeKind k) {
  return k == ProbeKind::Mip;
}
bool compares(ProbeKind k) {
  return k == ProbeKind::Compare || k == ProbeKind::CompareLinear;
}
int fullChain(int faceSize) {
  int levels = 1;
  while ((faceSize >> levels) > 0) ++levels;
  return levels;
}
size_t CubeImage::levelOffset(int l) const {
  size_t n = 0;
  for (int k = 0; k < l; ++k) n += size_t(kFaceCount) * levelSize(k) * levelSize(k) * 4;
  return n;
}
bool filtersLinear(const ProbeSetup& setup) {
  return filtersLinear(setup.kind) || setup.kind == ProbeKind::CompareLinear ||
         (mipmapped(setup.kind) && setup.mip.bilinear);
}

bool seamlessMatters(const ProbeSetup& setup) {
  return filtersLinear(setup) || setup.kind == ProbeKind::Gather ||
         (compares(setup.kind) && setup.method == Method::Gather) ||
         setup.wrap != Wrap::ClampToEdge;
}

Wrap faceWrap(const ProbeSetup& setup) {
  return setup.seamless ? Wrap::ClampToEdge : setup.wrap;
}

bool filtersLinear(ProbeKind k) {
  return k == ProbeKind::Linear || k == ProbeKind::LinearCorners;
}
int outputVec4s(ProbeKind k) {
  return k == ProbeKind::EnvmapReflect || k == ProbeKind::EnvmapRefract || k == ProbeKind::Gather
             ? 2
             : 1;
}
bool samplesCube(ProbeKind k) {
  return k != ProbeKind::Reflect && k != ProbeKind::Refract;
}
int cubeSize(ProbeKind k, int requested) {
  return k == ProbeKind::Faces ? 1 : k == ProbeKind::LinearCorners ? 2 : requested;
}
int inputColumns(ProbeKind k) {
  if (compares(k)) return 4;
  if (inputVec4s(k) == 1) return 3;
  if (k == ProbeKind::Mip) return 10;
  return k == ProbeKind::Refract || k == ProbeKind::EnvmapRefract ? 7 : 6;
}

// The corner cube's value of texel (i, j) of `face`: the signs of the direction through its
// centre, each -1 or 1. Written here from GL 4.6 Table 8.19 (Vulkan's "Cube Map Face
// Selection"), apart from the oracle's face table (oracles/src/cube.cpp), so that a mistake in
// either shows as a failure instead of cancelling between what is uploaded and what is expected.
glm::vec4 cornerId(int face, int i, int j, int size) {
  const double sc = 2.0 * (i + 0.5) / size - 1.0, tc = 2.0 * (j + 0.5) / size - 1.0;
  // Table 8.19 solved for the direction, up to its scale |ma|: e.g. +X has sc = -rz / |rx| and
  // tc = -ry / |rx|, so (rx, ry, rz) ~ (1, -tc, -sc).
  static constexpr int kTable[6][3][3] = {
      // x, y, z each as (constant, sc factor, tc factor)
      {{1, 0, 0}, {0, 0, -1}, {0, -1, 0}},   // +X
      {{-1, 0, 0}, {0, 0, -1}, {0, 1, 0}},   // -X
      {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}},     // +Y
      {{0, 1, 0}, {-1, 0, 0}, {0, 0, -1}},   // -Y
      {{0, 1, 0}, {0, 0, -1}, {1, 0, 0}},    // +Z
      {{0, -1, 0}, {0, 0, -1}, {-1, 0, 0}},  // -Z
  };
  glm::vec4 v(1.0f);
  for (int c = 0; c < 3; ++c) {
    const auto& row = kTable[face][c];
    const double d = row[0] + row[1] * sc + row[2] * tc;
    v[c] = d < 0 ? -1.0f : 1.0f;
  }
  return v;
}

CubeImage cubeImageFor(ProbeKind k, int faceSize) {
  const int size = cubeSize(k, faceSize);
  if (k == ProbeKind::Faces) {
    CubeImage img{CubeImage::Format::Rgb8, 1, {}, {}};
    for (const auto& c : kSeedColours) img.rgb8.insert(img.rgb8.end(), c, c + 3);
    return img;
  }
  CubeImage img{CubeImage::Format::Rgba32f, size, {}, {}};
  if (k == ProbeKind::Mip) {  // every level: (face, i, j, level)
    img.levels = fullChain(size);
    img.rgba32f.resize(img.levelOffset(img.levels));
    float* out = img.rgba32f.data();
    for (int l = 0; l < img.levels; ++l)
      for (int f = 0, n = img.levelSize(l); f < kFaceCount; ++f)
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i, out += 4)
            out[0] = float(f), out[1] = float(i), out[2] = float(j), out[3] = float(l);
    return img;
  }
  img.rgba32f.resize(size_t(6) * size * size * 4);
  float* out = img.rgba32f.data();
  if (compares(k)) {  // each texel's depth in red
    for (int f = 0; f < kFaceCount; ++f)
      for (int j = 0; j < size; ++j)
        for (int i = 0; i < size; ++i, out += 4)
          out[0] = float(compareDepthCode({Face(f), i, j}, size) / 65535.0), out[3] = 1.0f;
    return img;
  }
  if (k == ProbeKind::Gather) {  // four packed ids
    for (int f = 0; f < kFaceCount; ++f)
      for (int j = 0; j < size; ++j)
        for (int i = 0; i < size; ++i, out += 4)
          for (int c = 0; c < 4; ++c) out[c] = gatherId({Face(f), i, j}, c, size);
    return img;
  }
  if (k != ProbeKind::LinearCorners) {  // texel ids: (face, i, j, 1)
    for (int f = 0; f < kFaceCount; ++f)
      for (int j = 0; j < size; ++j)
        for (int i = 0; i < size; ++i, out += 4)
          out[0] = float(f), out[1] = float(i), out[2] = float(j), out[3] = 1.0f;
    return img;
  }
  for (int f = 0; f < kFaceCount; ++f)
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i, out += 4) {
        const glm::vec4 v = cornerId(f, i, j, size);
        out[0] = v.x, out[1] = v.y, out[2] = v.z, out[3] = v.w;
      }
  return img;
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

std::shared_ptr<const CubeImage> hostCubeImage(ProbeKind k, int faceSize) {
  using Key = std::pair<ProbeKind, int>;
  static std::mutex mutex;
  static std::deque<std::pair<Key, std::shared_ptr<const CubeImage>>> kept;  // newest first
  const Key key{k, cubeSize(k, faceSize)};
  const std::lock_guard lock(mutex);
  for (auto it = kept.begin(); it != kept.end(); ++it)
    if (it->first == key) {
      auto found = *it;
      kept.erase(it);
      kept.push_front(found);
      return found.second;
    }
  kept.emplace_front(key, std::make_shared<const CubeImage>(cubeImageFor(k, faceSize)));
  if (kept.size() > 2) kept.pop_back();
  return kept.front().second;
}

std::shared_ptr<const CubeImage> cubeTexels(const ProbeSetup& setup) {
  return setup.content ? setup.content : hostCubeImage(setup.kind, setup.faceSize);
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

SamplerType samplerType(const ProbeSetup& setup) {
  if (setup.cubeLayers > 0) return SamplerType::CubeArray;
  if (!isIntegerFormat(setup.format)) return SamplerType::Cube;
  return isSignedInteger(setup.format) ? SamplerType::IntCube : SamplerType::UintCube;
}

std::vector<float> cubeArrayTexels(const CubeImage& cube, ProbeKind k, int layers) {
  if (mipmapped(k)) {  // level after level, each level's layer-faces: (face + 6 l, i, j, level)
    std::vector<float> out;
    out.reserve(cube.rgba32f.size() * size_t(layers));
    for (int m = 0; m < cube.levels; ++m) {
      const size_t from = cube.levelOffset(m), to = cube.levelOffset(m + 1);
      for (int l = 0; l < layers; ++l)
        for (size_t c = from; c < to; ++c)
          out.push_back(c % 4 == 0 ? cube.rgba32f[c] + float(kFaceCount * l) : cube.rgba32f[c]);
    }
    return out;
  }
  const size_t perLayer = size_t(kFaceCount) * cube.size * cube.size * 4;
  const double ids = double(kFaceCount) * cube.size * cube.size;  // gather's ids per layer
  std::vector<float> out;
  out.reserve(perLayer * size_t(layers));
  for (int l = 0; l < layers; ++l)
    for (size_t c = 0; c < perLayer; ++c) {
      const float v = cube.rgba32f[c];
      const int n = cube.size, t = int(c / 4);
      if (compares(k))  // each texel's own depth, counted on through the layers
        out.push_back(
            c % 4 == 0
                ? float(compareDepthCode({Face(t / (n * n)), t % n, t / n % n}, n, l) / 65535.0)
                : v);
      else if (k == ProbeKind::Gather)  // every component names the layer too
        out.push_back(float(double(v) + l * ids));
      else  // (face, i, j, 1 + l)
        out.push_back(c % 4 == 3 ? float(1 + l) : v);
    }
  return out;
}

int maxCubeLayers(ProbeKind k, int faceSize) {
  if (compares(k))  // distinct depths
    return int((int64_t(1) << 16) / (int64_t(kFaceCount) * faceSize * faceSize));
  if (k != ProbeKind::Gather) return 2048;  // whole numbers in alpha, far past any device's
  return int(
      std::min<int64_t>(2048, (int64_t(1) << 24) / (int64_t(kFaceCount) * faceSize * faceSize)));
}

std::optional<Texel> decodeTexelId(const glm::vec4& v, int size) {
  if (!isIndex(v.x, kFaceCount) || !isIndex(v.y, size) || !isIndex(v.z, size) || v.w != 1.0f)
    return std::nullopt;
  return Texel{Face(int(v.x)), int(v.y), int(v.z)};
}

std::optional<Texel> decodeFaceColour(const glm::vec4& v) {
  // Each seed colour is a distinct pattern of full channels: red 100, green 010, blue 001,
  // cyan 011, magenta 101, yellow 110 (face = the pattern's position in this table).
  static constexpr int kFaceOfPattern[8] = {-1, 2, 1, 3, 0, 4, 5, -1};
  const int pattern = 4 * (v.x == 1.0f) + 2 * (v.y == 1.0f) + (v.z == 1.0f);
  const int f = kFaceOfPattern[pattern];
  if (f < 0 || v.w != 1.0f) return std::nullopt;
  for (int c = 0; c < 3; ++c)
    if (v[c] != kSeedColours[f][c] / 255.0f) return std::nullopt;  // the others exactly 0
  return Texel{Face(f), 0, 0};
}

float gatherId(const Texel& t, int component, int size) {
  const int f = int(t.face), n = size;
  switch (component) {
    case 0:
      return float((f * n + t.j) * n + t.i + 1);
    case 1:
      return float((f * n + t.i) * n + t.j + 1);
    case 2:
      return float((t.j * n + t.i) * kFaceCount + f + 1);
    default:
      return float((t.i * n + t.j) * kFaceCount + f + 1);
  }
}

std::optional<Texel> decodeGatherId(float v, int component, int size) {
  const double total = double(kFaceCount) * size * size;
  if (!(v >= 1.0f && double(v) <= total && v == std::floor(v))) return std::nullopt;
  const int64_t k = int64_t(v) - 1, n = size, six = kFaceCount;
  int64_t f, i, j;
  if (component == 0)
    f = k / (n * n), j = k / n % n, i = k % n;
  else if (component == 1)
    f = k / (n * n), i = k / n % n, j = k % n;
  else if (component == 2)
    f = k % six, i = k / six % n, j = k / six / n;
  else
    f = k % six, j = k / six % n, i = k / six / n;
  return Texel{Face(int(f)), int(i), int(j)};
}

std::pair<int, int> gatherComponents(Method m) {
  return m == Method::BlueAlpha ? std::pair{2, 3} : std::pair{0, 1};
}

uint16_t compareDepthCode(const Texel& t, int size, int layer) {
  const uint32_t k = uint32_t(((layer * kFaceCount + int(t.face)) * size + t.j) * size + t.i);
  return uint16_t(k * 40503u);
}

double compareDepth(const Texel& t, int size, TexelFormat f, int layer) {
  const double d = compareDepthCode(t, size, layer) / 65535.0;
  return f == TexelFormat::D16 ? d : double(float(d));
}

std::optional<MipTexel> decodeMipTexel(const glm::vec4& v, int size) {
  if (!isIndex(v.w, fullChain(size))) return std::nullopt;
  const int level = int(v.w), n = std::max(1, size >> level);
  if (!isIndex(v.x, kFaceCount) || !isIndex(v.y, n) || !isIndex(v.z, n)) return std::nullopt;
  return MipTexel{Texel{Face(int(v.x)), int(v.y), int(v.z)}, level};
}

glm::vec4 encodeTexel(ProbeKind k, const Texel& t, int /*size*/) {
  if (k != ProbeKind::Faces)
    return {float(t.face), float(t.i), float(t.j), 1.0f};  // (face, i, j, 1)
  const auto& c = kSeedColours[int(t.face)];
  return {c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f, 1.0f};
}

std::optional<Texel> decodeRenderedTexel(const glm::vec4& v, int size) {
  const glm::vec3 d(v);
  if (v.w != 1.0f || !isDefinedDirection(d)) return std::nullopt;
  const Face f = selectFace(d);
  const FaceCoord st = faceCoord(d, f);
  const double u = st.s * size - 0.5, w = st.t * size - 0.5;  // texel centres at whole numbers
  const double i = std::round(u), j = std::round(w);
  if (std::fabs(u - i) > kRenderTexelPrecision || std::fabs(w - j) > kRenderTexelPrecision ||
      i < 0 || j < 0 || i >= size || j >= size)
    return std::nullopt;
  return Texel{f, int(i), int(j)};
}

std::optional<Texel> decodeTexel(ProbeKind k, const glm::vec4& v, int size) {
  if (k == ProbeKind::Render) return decodeRenderedTexel(v, size);
  if (k == ProbeKind::Mip) {
    const auto t = decodeMipTexel(v, size);
    return t ? std::optional<Texel>(t->texel) : std::nullopt;
  }
  return k == ProbeKind::Faces ? decodeFaceColour(v) : decodeTexelId(v, size);
}

}  // namespace envmap
