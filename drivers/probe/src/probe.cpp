#include "envmap/probe.hpp"

#include "envmap/colour.hpp"
#include "envmap/names.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <deque>
#include <initializer_list>
#include <mutex>
#include <utility>

#include <glm/gtc/matrix_transform.hpp>

namespace envmap {
namespace {

// clang-format off
constexpr std::string_view kDirection = "x,y,z", kIN = "ix,iy,iz,nx,ny,nz",
    kINEta = "ix,iy,iz,nx,ny,nz,eta", kReflected = "rx,ry,rz", kRefr = "tx,ty,tz";
constexpr uint8_t kCubeLike =
    kTakesFormats | kTakesPicture | kTakesScene | kTakesWrap | kTakesArray;
constexpr std::array<ProbeKindRow, kProbeKindCount> kKinds = {{
//  name              vec4s in, out, columns, cube size, samples the cube, LINEAR, mip, compares,
//                    raw readback, layer column, CSV: inputs, vector, readback; what it takes;
//                    its shader define
    {"lookup",         1, 1, 3,  0, true,  false, false, false, false, true,  kDirection, "", "",
     kCubeLike, "PROBE_LOOKUP"},
    {"faces",          1, 1, 3,  1, true,  false, false, false, false, false, kDirection, "", "",
     kTakesScene, "PROBE_FACES"},
    {"reflect",        2, 1, 6,  0, false, false, false, false, false, false, kIN, kReflected, "",
     0, "PROBE_REFLECT"},
    {"refract",        2, 1, 7,  0, false, false, false, false, false, false, kINEta, kRefr, "",
     0, "PROBE_REFRACT"},
    {"envmap-reflect", 2, 2, 6,  0, true,  false, false, false, false, false, kIN, kReflected, "",
     0, "PROBE_ENVMAP_REFLECT"},
    {"envmap-refract", 2, 2, 7,  0, true,  false, false, false, false, false, kINEta, kRefr, "",
     0, "PROBE_ENVMAP_REFRACT"},
    {"linear",         1, 1, 3,  0, true,  true,  false, false, true,  true,  kDirection, "", "",
     kCubeLike, "PROBE_LOOKUP"},
    {"linear-corners", 1, 1, 3,  2, true,  true,  false, false, true,  false, kDirection, "", "",
     0, "PROBE_LOOKUP"},
    // mip: a picture's colours with every level (texel formats only as such a chain).
    {"mip",            3, 1, 10, 0, true,  false, true,  false, true,  false,
     "x,y,z,lod,dxx,dxy,dxz,dyx,dyy,dyz", "", "",
     kTakesPicture | kTakesScene | kTakesArray, "PROBE_MIP"},
    // gather: the four taps of the method's first component, then of its second (texel formats:
    // rgba32ui and rgba32i, unsupportedMethod's own rule).
    {"gather",         1, 2, 3,  0, true,  false, false, false, true,  true,  kDirection, "",
     "a0,a1,a2,a3,b0,b1,b2,b3", kTakesArray, "PROBE_GATHER"},
    {"compare",        1, 1, 4,  0, true,  false, false, true,  true,  false, "x,y,z,ref", "", "",
     kTakesArray, "PROBE_COMPARE"},
    {"compare-linear", 1, 1, 4,  0, true,  false, false, true,  true,  false, "x,y,z,ref", "", "",
     kTakesArray, "PROBE_COMPARE"},
    {"render",         1, 1, 3,  0, true,  false, false, false, false, false, kDirection, "", "",
     0, "PROBE_LOOKUP"},
}};
// clang-format on
constexpr std::array<std::string_view, kProbeKindCount> kProbeNames = [] {
  std::array<std::string_view, kProbeKindCount> names;
  for (int k = 0; k < kProbeKindCount; ++k) names[size_t(k)] = kKinds[size_t(k)].name;
  return names;
}();
constexpr std::array<std::string_view, 2> kStageNames = {"fragment", "compute"};
// One row per method, in Method's order: its name, the probes it is a way of writing, what its
// shader declares and where its derivatives come from, the parameterization it samples.
struct MethodRow {
  std::string_view name;
  uint16_t kinds;  // a bit per ProbeKind; every probe's for builtin
  bool precise;    // declaresPrecise
  bool fixed;      // fixedFunction
  bool implicit;   // the mip probe's level from the quad's derivatives (implicitDerivatives)
  std::optional<Parameterization> map;
};
constexpr uint16_t bitsOf(std::initializer_list<ProbeKind> kinds) {
  uint16_t b = 0;
  for (ProbeKind k : kinds) b = uint16_t(b | 1u << int(k));
  return b;
}
constexpr uint16_t kEvery = (1u << kProbeKindCount) - 1;
constexpr uint16_t kVectors = bitsOf({ProbeKind::Reflect, ProbeKind::Refract});
constexpr uint16_t kLookup = bitsOf({ProbeKind::Lookup}), kMip = bitsOf({ProbeKind::Mip});
using P = Parameterization;
// clang-format off
constexpr std::array<MethodRow, kMethodCount> kMethods = {{
    // name                   probes                    precise fixed  implicit map
    {"builtin",               kEvery,                   false, false, true,  {}},
    {"explicit",              kVectors,                 false, false, false, {}},
    {"seed",                  bitsOf({ProbeKind::Reflect}), false, false, false, {}},
    {"explicit-precise",      kVectors,                 true,  false, false, {}},
    {"seed-precise",          bitsOf({ProbeKind::Reflect}), true, false, false, {}},
    {"heckbert",              bitsOf({ProbeKind::Refract}), false, false, false, {}},
    {"mediump",               kVectors,                 false, false, false, {}},
    {"lod",                   kLookup | kMip,           false, false, false, {}},
    {"manual-face",           kLookup,                  false, false, false, {}},
    {"float16",               kVectors,                 false, false, false, {}},
    {"sphere-map",            kLookup,                  false, false, false, P::Sphere},
    {"equirect",              kLookup,                  false, false, false, P::Equirect},
    {"dual-paraboloid",       kLookup,                  false, false, false, P::DualParaboloid},
    {"octahedral",            kLookup,                  false, false, false, P::Octahedral},
    {"grad",                  kMip,                     false, false, false, {}},
    {"bias",                  kMip,                     false, false, true,  {}},
    {"query-lod",             kMip,                     false, false, true,  {}},
    {"blue-alpha",            bitsOf({ProbeKind::Gather}), false, false, false, {}},
    {"gather",                bitsOf({ProbeKind::Compare}), false, false, false, {}},
    {"texgen-normal-map",     kLookup,                  false, true,  false, {}},
    {"texgen-reflection-map", kLookup,                  false, true,  false, {}},
    {"texgen-sphere-map",     kLookup,                  false, true,  false, P::Sphere},
}};
// clang-format on
constexpr std::array<std::string_view, kMethodCount> kMethodNames = [] {
  std::array<std::string_view, kMethodCount> names;
  for (int m = 0; m < kMethodCount; ++m) names[size_t(m)] = kMethods[size_t(m)].name;
  return names;
}();

constexpr std::array<std::string_view, kWrapCount> kWrapNames = {
    "clamp-to-edge", "repeat", "mirrored-repeat", "clamp-to-border"};

constexpr std::array<std::string_view, kRenderPathCount> kRenderPathNames = {"per-face", "layered",
                                                                             "copy"};
constexpr std::array<std::string_view, kUploadCount> kUploadNames = {"storage", "per-face",
                                                                     "pixel-buffer", "all-faces"};

constexpr std::array<std::string_view, kCompareOpCount> kCompareOpNames = {
    "never", "less", "equal", "less-or-equal", "greater", "not-equal", "greater-or-equal",
    "always"};

}  // namespace

const ProbeKindRow& probeKindRow(ProbeKind k) {
  return kKinds[size_t(k)];
}
bool kindTakes(ProbeKind k, KindTakes what) {
  return (probeKindRow(k).takes & what) != 0;
}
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
  return (kMethods[size_t(m)].kinds >> int(k)) & 1u;
}

bool fixedFunction(Method m) {
  return kMethods[size_t(m)].fixed;
}

bool implicitDerivatives(ProbeKind k, Method m) {
  return k == ProbeKind::Mip && kMethods[size_t(m)].implicit;
}

std::optional<Parameterization> parameterizationOf(Method m) {
  // The methods that sample another parameterization than the cube, each joined to its map in
  // the table, not by its place in either enum.
  return kMethods[size_t(m)].map;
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

bool declaresPrecise(Method m) {
  return kMethods[size_t(m)].precise;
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
std::vector<std::string> wrapNames() {
  return {kWrapNames.begin(), kWrapNames.end()};
}
std::vector<std::string> compareOpNames() {
  return {kCompareOpNames.begin(), kCompareOpNames.end()};
}

int inputVec4s(ProbeKind k) {
  return probeKindRow(k).inputVec4s;
}
bool mipmapped(ProbeKind k) {
  return probeKindRow(k).mipmapped;
}
bool compares(ProbeKind k) {
  return probeKindRow(k).compares;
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
  return probeKindRow(k).filtersLinear;
}
int outputVec4s(ProbeKind k) {
  return probeKindRow(k).outputVec4s;
}
bool samplesCube(ProbeKind k) {
  return probeKindRow(k).samplesCube;
}
int cubeSize(ProbeKind k, int requested) {
  const int fixed = probeKindRow(k).cubeSize;
  return fixed ? fixed : requested;
}
int inputColumns(ProbeKind k) {
  return probeKindRow(k).inputColumns;
}

SamplerType samplerType(const ProbeSetup& setup) {
  if (setup.cubeLayers > 0) return SamplerType::CubeArray;
  if (!isIntegerFormat(setup.format)) return SamplerType::Cube;
  return isSignedInteger(setup.format) ? SamplerType::IntCube : SamplerType::UintCube;
}

}  // namespace envmap
