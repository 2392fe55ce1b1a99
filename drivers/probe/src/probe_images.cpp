// The cubes the probes upload (texel ids, the corner cube, mip chains, cube map arrays) and how
// a readback decodes to the texel it names (probe.hpp).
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

// The seed's colours, in layer order +X -X +Y -Y +Z -Z.
constexpr uint8_t kSeedColours[kFaceCount][3] = {{255, 0, 0},   {0, 255, 0},   {0, 0, 255},
                                                 {0, 255, 255}, {255, 0, 255}, {255, 255, 0}};

bool isIndex(float v, int size) {
  return v >= 0.0f && v < float(size) && v == float(int(v));  // a whole number in range
}

}  // namespace

std::optional<MapTexel> decodeMapTexel(const glm::vec4& v, const MapLayout& m) {
  if (!isIndex(v.x, m.layers) || !isIndex(v.y, m.width) || !isIndex(v.z, m.height) || v.w != 1.0f)
    return std::nullopt;
  return MapTexel{int(v.x), int(v.y), int(v.z)};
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
