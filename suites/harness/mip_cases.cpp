// The mip probe's cases: where a mipmapped cube's level is chosen (lod.hpp). Each is a
// deterministic list; a sweep approaches a level switch or a clamp geometrically.
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>
#include <glm/geometric.hpp>

#include "case_builder.hpp"

namespace envmap {
namespace {

constexpr int kSize = 64;  // 7 levels, 64 .. 1
constexpr int kLevels = 7;

// Two unit vectors perpendicular to d and to each other.
std::pair<glm::dvec3, glm::dvec3> tangents(const glm::dvec3& d) {
  const glm::dvec3 a = std::fabs(d.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 u = glm::normalize(glm::cross(d, a));
  return {u, glm::cross(d, u)};
}

// Gradients of length g / 32 across d, at angle phi in its tangent plane, the second one r
// times as long at angle phi + theta: for a 64-texel face near its centre, rho ~ g.
void addGrad(Builder& b, const glm::dvec3& d, double g, double phi, double theta, double r) {
  const auto [u, v] = tangents(d);
  const double len = g * 2.0 / kSize;
  const glm::dvec3 x = len * (std::cos(phi) * u + std::sin(phi) * v);
  const glm::dvec3 y = r * len * (std::cos(phi + theta) * u + std::sin(phi + theta) * v);
  b.add(vec(d), vec(x), vec(y));
}

CaseInputs randomLods(uint64_t seed, double lo, double hi, size_t n = 8192) {
  Builder b(3);
  for (size_t k = 0; k < n; ++k) {
    const double lambda = lo + (hi - lo) * uniform(seed + 3 * k);
    b.add(vec(randomUnit(seed + 3 * k + 1), float(lambda)), glm::vec4(0.0f), glm::vec4(0.0f));
  }
  return b.done();
}

// lambda = k + 1/2 -/+ d (NEAREST between levels switches there) for every level k.
CaseInputs levelSwitchSweep() {
  Builder b(3);
  sweep(b, 24, [&](double d) {
    for (int k = 0; k + 1 < kLevels; ++k)
      for (double side : {-1.0, 1.0})
        for (uint64_t j = 0; j < 8; ++j)
          b.add(vec(randomUnit(j * 97 + k), float(k + 0.5 + side * d)), glm::vec4(0.0f),
                glm::vec4(0.0f));
  });
  return b.done();
}

// lambda = -/+ d around 0 (the magnification threshold) and q -/+ d around the last level.
CaseInputs thresholdSweep() {
  Builder b(3);
  sweep(b, 24, [&](double d) {
    for (double at : {0.0, double(kLevels - 1)})
      for (double side : {-1.0, 1.0})
        for (uint64_t j = 0; j < 8; ++j)
          b.add(vec(randomUnit(j * 31 + 7), float(at + side * d)), glm::vec4(0.0f),
                glm::vec4(0.0f));
  });
  return b.done();
}

// textureLod past either end of the chain, to the largest floats and infinities (clamped to
// the chain: defined), and NaN (undefined, characterized only).
CaseInputs pastChain() {
  Builder b(3);
  const float inf = std::numeric_limits<float>::infinity();
  for (float lambda : {-inf, -1e30f, -1000.0f, -1.0f, 5.75f, 6.0f, 6.5f, 7.0f, 20.0f, 1000.0f, 1e9f,
                       std::numeric_limits<float>::quiet_NaN()})
    for (uint64_t j = 0; j < 64; ++j)
      b.add(vec(randomUnit(j + 500), lambda), glm::vec4(0.0f), glm::vec4(0.0f));
  return b.done();
}

// lambda at and past 2^31, to the largest floats and +inf: clamped to the last level.
CaseInputs hugeLods() {
  Builder b(3);
  for (float lambda :
       {0x1p31f, 3e9f, 1e20f, 1e30f, 3.4e38f, std::numeric_limits<float>::infinity()})
    for (uint64_t j = 0; j < 64; ++j)
      b.add(vec(randomUnit(j + 600), lambda), glm::vec4(0.0f), glm::vec4(0.0f));
  return b.done();
}

// Directions within 1.5 texels of a face edge (a quarter of them of a corner too) of the level
// lambda selects, where LINEAR's taps cross the edge, for lambda -1 .. 7.
CaseInputs edgeLods(uint64_t seed, size_t n = 8192) {
  Builder b(3);
  for (size_t k = 0; k < n; ++k) {
    const uint64_t r = seed + 8 * k;
    const double lambda = -1.0 + 8.0 * uniform(r);
    const int level = std::clamp(int(std::floor(lambda + 0.5)), 0, kLevels - 1);
    const double texel = 2.0 / std::max(1, kSize >> level);  // one texel in [-1, 1]
    auto nearEdge = [&](uint64_t u) {
      return (uniform(u) < 0.5 ? -1.0 : 1.0) * (1.0 - 1.5 * texel * uniform(u + 1));
    };
    const int a = int(uniform(r + 1) * 3), c = (a + 1) % 3, e = (a + 2) % 3;
    glm::dvec3 d(0.0);
    d[a] = uniform(r + 2) < 0.5 ? -1.0 : 1.0;
    d[c] = nearEdge(r + 3);
    d[e] = uniform(r + 5) < 0.25 ? nearEdge(r + 6) : 2.0 * uniform(r + 7) - 1.0;
    b.add(vec(d, float(lambda)), glm::vec4(0.0f), glm::vec4(0.0f));
  }
  return b.done();
}

CaseInputs randomGrads(uint64_t seed, size_t n = 8192) {
  Builder b(3);
  for (size_t k = 0; k < n; ++k) {
    const uint64_t s = seed + 5 * k;
    addGrad(b, randomUnit(s), std::exp2(-2.0 + 10.0 * uniform(s + 1)),
            2.0 * std::numbers::pi * uniform(s + 2), 2.0 * std::numbers::pi * uniform(s + 3),
            std::exp2(4.0 * uniform(s + 4) - 2.0));
  }
  return b.done();
}

// Directions within 2^-4 .. 2^-20 (relative) of the 12 edges and the 8 corners, where the
// derivatives of two or three faces differ: the level must follow the face the sample took.
CaseInputs gradFaceEdges() {
  Builder b(3);
  uint64_t j = 0;
  for (int a = 0; a < 3; ++a)
    for (int c = a + 1; c < 3; ++c)
      for (double sa : {-1.0, 1.0})
        for (double sc : {-1.0, 1.0})
          for (int e = 4; e <= 20; e += 4) {
            const double off = std::ldexp(1.0, -e);
            for (double third : {0.0, 0.3, 1.0 - off}) {  // along the edge, and at the corner
              glm::dvec3 d(0.0);
              d[a] = sa, d[c] = sc * (1.0 - off), d[3 - a - c] = third;
              for (double g : {0.5, 3.0, 20.0}) {
                addGrad(b, d, g, uniform(++j) * 6.28, 1.3, 1.0);
                glm::dvec3 e2 = d;
                e2[c] = sc * (1.0 + off);  // the other side of the edge
                addGrad(b, e2, g, uniform(++j) * 6.28, 1.3, 1.0);
              }
            }
          }
  return b.done();
}

// Zero, denormal, large, infinite and NaN gradients; one of the two zero (a line footprint);
// both equal. Zero and denormal ones select the base level (a GPU may flush denormals to
// zero: the same level); large ones the last; infinite or NaN ones are undefined.
// Gradients of 1e18 .. 1e30 (finite, rho's square past float's range): the last level.
CaseInputs hugeGrads() {
  Builder b(3);
  for (uint64_t j = 0; j < 64; ++j)
    for (float g : {1e18f, 1e20f, 1e25f, 1e30f})
      b.add(vec(randomUnit(j + 700)), vec(double(g) * randomUnit(j + 750)), glm::vec4(0.0f));
  return b.done();
}

CaseInputs gradDegenerate() {
  Builder b(3);
  const float inf = std::numeric_limits<float>::infinity(), nan = std::nanf("");
  const float values[] = {0.0f, -0.0f, 1e-40f, 1e-38f, 1e-20f, 1e6f, inf, nan};
  for (uint64_t j = 0; j < 16; ++j) {
    const glm::vec4 d = vec(randomUnit(j + 900));
    for (float x : values)
      for (float y : values) b.add(d, glm::vec4(x, x, 0.0f, 0.0f), glm::vec4(0.0f, y, y, 0.0f));
    const glm::vec4 g = vec(0.05 * randomUnit(j + 950));
    b.add(d, g, glm::vec4(0.0f));
    b.add(d, glm::vec4(0.0f), g);
    b.add(d, g, g);
  }
  return b.done();
}

// texture() with implicit derivatives: each 2 x 2 quad of fragments (pixels 2x, 2x + 1 of rows
// 2y, 2y + 1; sample s is pixel (s % width, s / width): probe.frag.glsl) reads P0 + a dx + b dy
// for its corner (a, b), every value a multiple of 2^-20 below 8 in magnitude, so each is a
// float and every difference the shader takes is exact: coarse and fine derivatives are both
// dx and dy. Inputs [1] and [2] hold dx and dy for the oracle, their w the pixel's corner a and
// b, so that the oracle knows the quad's other pixels (one lambda per quad is allowed). Rows come
// in pairs, so the count is a multiple of two rows, and the reversed order of the repetition check
// keeps quads. AcrossEdge: every quad straddles a face edge (its corners select two faces);
// AtCorner: it is centred on a cube corner and its pixels select three faces; OnFace: all four
// select one face, its major axis ahead of the others by 2% at least.
// `bias`: each pixel's own shader bias (w of [0]), uniform in [bias.first, bias.second].
constexpr int kQuadSize = 512;
constexpr double kLambdaLo = -2.0, kLambdaHi = 6.0;
enum class QuadPlace { OnFace, AcrossEdge, AtCorner };
CaseInputs implicitQuads(QuadPlace place, std::pair<double, double> bias = {0.0, 0.0}) {
  const bool edges = place != QuadPlace::OnFace;
  const int kWidth = int(kTargetWidth), kRows = edges ? 4 : 16;
  auto grid = [](double v) { return float(std::round(v * 0x1p20) * 0x1p-20); };
  auto gridded = [&](const glm::dvec3& v) { return glm::vec4(grid(v.x), grid(v.y), grid(v.z), 0); };
  std::vector<glm::vec4> in(size_t(kWidth) * kRows * 3);
  uint64_t s = place == QuadPlace::AtCorner ? 65000 : edges ? 60000 : 40000;
  for (int qy = 0; qy < kRows / 2; ++qy)
    for (int qx = 0; qx < kWidth / 2; ++qx) {
      glm::vec4 corner[4], fx, fy;
      for (bool fits = false; !fits; s += 7) {
        glm::dvec3 d = randomUnit(s);
        if (place == QuadPlace::AcrossEdge) {  // a point of a random edge, the quad centred on it
          const int a = int(uniform(s + 4) * 3), c = (a + 1 + int(uniform(s + 5) * 2)) % 3;
          d[a] = d[a] < 0 ? -1.0 : 1.0, d[c] = d[c] < 0 ? -1.0 : 1.0;
          d[3 - a - c] = 1.8 * uniform(s + 6) - 0.9;
          d = glm::normalize(d);
        }
        if (place == QuadPlace::AtCorner)  // a random corner, the quad centred on it
          d = glm::normalize(glm::dvec3(d.x < 0 ? -1 : 1, d.y < 0 ? -1 : 1, d.z < 0 ? -1 : 1));
        const auto [u, v] = tangents(d);
        const double len =
            std::exp2(kLambdaLo + (kLambdaHi - kLambdaLo) * uniform(s + 1)) * 2.0 / kQuadSize;
        const double phi = 6.283185307179586 * uniform(s + 2);
        const double r = std::exp2(2.0 * uniform(s + 3) - 1.0);
        fx = gridded(len * (std::cos(phi) * u + std::sin(phi) * v));
        fy = gridded(r * len * (-std::sin(phi) * u + std::cos(phi) * v));
        const glm::vec4 p0 = gridded(d) - (edges ? 0.5f * (fx + fy) : glm::vec4(0.0f));
        FaceSet faces;
        bool clear = true;
        for (int k = 0; k < 4; ++k) {
          corner[k] = gridded(glm::dvec3(p0 + float(k & 1) * fx + float(k >> 1) * fy));
          const glm::vec3 c(corner[k]);
          faces.add(selectFace(c));
          const glm::vec3 m = glm::abs(c);
          const float major = std::max({m.x, m.y, m.z});
          clear = clear && (m.x + m.y + m.z - major) < 1.98f * major &&
                  std::min({m.x == major ? 9.0f : major - m.x, m.y == major ? 9.0f : major - m.y,
                            m.z == major ? 9.0f : major - m.z}) > 0.02f * major;
        }
        fits = place == QuadPlace::AtCorner     ? faces.size() == 3
               : place == QuadPlace::AcrossEdge ? faces.size() == 2
                                                : faces.size() == 1 && clear;
      }
      for (int k = 0; k < 4; ++k) {
        const size_t px = size_t(2 * qy + (k >> 1)) * kWidth + size_t(2 * qx + (k & 1));
        in[px * 3] = corner[k];
        in[px * 3].w = float(bias.first + (bias.second - bias.first) * uniform(s + 11 * k));
        in[px * 3 + 1] = glm::vec4(glm::vec3(fx), float(k & 1));  // w: the corner (a, b)
        in[px * 3 + 2] = glm::vec4(glm::vec3(fy), float(k >> 1));
      }
    }
  return {std::move(in), {}};
}

MipChain biased(MipChain m, float bias) {
  m.bias = bias;
  return m;
}
MipChain bilinear(MipChain m) {  // LINEAR within each level
  m.bilinear = true;
  return m;
}

CaseSpec mipCase(std::string name, Method method, std::string what, MipChain mip,
                 std::function<CaseInputs()> inputs, std::string distanceUnit = "",
                 int size = kSize, bool seamless = true) {
  ProbeSetup setup{ProbeKind::Mip, Stage::Fragment, size, seamless, method};
  setup.mip = mip;
  return explicitCase(std::move(name), setup, std::move(what), std::move(inputs),
                      std::move(distanceUnit));
}
// The same on a cube map array of 6 cubes, its layer coordinate the case's (probe.hpp): every
// layer holds the chain, its face channel naming the layer (cubeArrayTexels).
CaseSpec arrayMipCase(std::string name, Method method, std::string what, MipChain mip, float layer,
                      std::function<CaseInputs()> inputs) {
  CaseSpec c = mipCase(std::move(name), method, std::move(what), mip, std::move(inputs));
  c.setup.cubeLayers = 6, c.setup.arrayLayer = layer;
  return c;
}

}  // namespace

std::vector<CaseSpec> mipCases() {
  const MipChain nearest{kLevels}, linear{kLevels, 0, 1000, -1000.0f, 1000.0f, true};
  MipChain window = linear;  // levels 2 .. 4 of 7
  window.base = 2, window.max = 4;
  MipChain clamps = linear;  // lambda clamped to [1.25, 3.5]
  clamps.minLod = 1.25f, clamps.maxLod = 3.5f;
  const MipChain partial{3};  // 64, 32, 16 made; the sampler's last level is 2
  const MipChain large{fullChain(512), 0, 1000, -1000.0f, 1000.0f, true};
  MipChain largeNearest = large;
  largeNearest.linear = false;
  MipChain queryWindow = large;  // levels 1 .. 6 of 10, lambda biased by 1 then clamped
  queryWindow.base = 1, queryWindow.max = 6, queryWindow.minLod = 0.5f, queryWindow.maxLod = 4.0f;
  queryWindow.bias = 1.0f;
  MipChain biasClamps = clamps;
  biasClamps.bias = 2.0f;
  const Method L = Method::Lod, G = Method::Grad, B = Method::Bias, Q = Method::QueryLod;
  std::vector<CaseSpec> cases = {
      mipCase("lod/nearest-random", L, "random directions, textureLod -2 .. 9, NEAREST levels",
              nearest, [] { return randomLods(70000, -2.0, 9.0); }),
      mipCase("lod/linear-random", L, "random directions, textureLod -2 .. 9, LINEAR levels",
              linear, [] { return randomLods(71000, -2.0, 9.0); }),
      mipCase("lod/level-switch-sweep", L,
              "lambda 2^-1 .. 2^-24 either side of k + 1/2, where NEAREST levels switch", nearest,
              levelSwitchSweep, "lambda from k + 1/2"),
      mipCase("lod/threshold-sweep", L,
              "lambda 2^-1 .. 2^-24 either side of 0 (magnification) and of the last level", linear,
              thresholdSweep, "lambda from 0 or from q"),
      mipCase("lod/past-chain", L, "lambda -inf, -1e30 .. 1e30, +inf: clamped to the chain; NaN",
              linear, pastChain),
      mipCase("lod/huge", L, "lambda 2^31 .. 3.4e38 and +inf: clamped to the last level", linear,
              hugeLods),
      mipCase("lod/base-max-level", L, "levels 2 .. 4 of 7 (base and max level), LINEAR", window,
              [] { return randomLods(72000, -2.0, 7.0); }),
      mipCase("lod/min-max-lod", L, "lambda clamped to [1.25, 3.5] by the sampler, LINEAR", clamps,
              [] { return randomLods(73000, -2.0, 8.0); }),
      mipCase("lod/partial-chain", L, "3 of 7 levels made: the last one clamps, NEAREST", partial,
              [] { return randomLods(74000, -1.0, 8.0); }),
      mipCase(
          "lod/size-512", L, "a 512 x 512 chain of 10 levels, LINEAR", large,
          [] { return randomLods(75000, -1.0, 11.0, 4096); }, "", 512),
      mipCase("grad/linear-random", G,
              "textureGrad: random directions and gradients (rho 2^-2 .. 2^8, anisotropy to 4)",
              linear, [] { return randomGrads(80000); }),
      mipCase("grad/nearest-random", G, "textureGrad, random, NEAREST levels", nearest,
              [] { return randomGrads(81000); }),
      mipCase("grad/face-edges", G,
              "textureGrad 2^-4 .. 2^-20 from the 12 edges and 8 corners, both sides", linear,
              gradFaceEdges),
      mipCase("grad/degenerate", G,
              "zero, denormal, large, infinite and NaN gradients; line and equal footprints",
              linear, gradDegenerate),
      mipCase("grad/huge", G, "gradients 1e18 .. 1e30: rho past float's range, the last level",
              linear, hugeGrads),
      mipCase(
          "mip/implicit-quads", Method::Builtin,
          "texture(): 2 x 2 quads of exact planar directions on one face (rho 2^-2 .. 2^6)", large,
          [] { return implicitQuads(QuadPlace::OnFace); }, "", kQuadSize),
      mipCase(
          "mip/implicit-face-edges", Method::Builtin,
          "texture(): 2 x 2 quads straddling a face edge, each pixel's own face judged", large,
          [] { return implicitQuads(QuadPlace::AcrossEdge); }, "", kQuadSize),
      mipCase(
          "mip/implicit-corners", Method::Builtin,
          "texture(): 2 x 2 quads centred on a cube corner, their pixels on three faces", large,
          [] { return implicitQuads(QuadPlace::AtCorner); }, "", kQuadSize),
      mipCase("lod/bilinear-random", L,
              "LINEAR within a level, NEAREST between (LINEAR_MIPMAP_NEAREST), textureLod -2 .. 9",
              bilinear(nearest), [] { return randomLods(78000, -2.0, 9.0); }),
      mipCase("lod/trilinear-random", L,
              "LINEAR within and between levels (LINEAR_MIPMAP_LINEAR), textureLod -2 .. 9",
              bilinear(linear), [] { return randomLods(79000, -2.0, 9.0); }),
      mipCase("lod/trilinear-face-edges", L,
              "trilinear within 1.5 texels of an edge or corner of the level lambda selects: "
              "seamless taps from the adjacent faces on both levels",
              bilinear(linear), [] { return edgeLods(83000); }),
      mipCase(
          "lod/trilinear-non-seamless", L,
          "the same without seamless filtering: each level's taps clamped to their own face",
          bilinear(linear), [] { return edgeLods(83000); }, "", kSize, false),
      mipCase("grad/trilinear-random", G, "textureGrad, random gradients, LINEAR_MIPMAP_LINEAR",
              bilinear(linear), [] { return randomGrads(84000); }),
      mipCase(
          "mip/implicit-trilinear", Method::Builtin,
          "texture() on quads within one face, LINEAR_MIPMAP_LINEAR", bilinear(large),
          [] { return implicitQuads(QuadPlace::OnFace); }, "", kQuadSize),
      mipCase(
          "bias/shader-implicit", B,
          "texture(cube, P, bias): quads on one face, each pixel's bias -2 .. 2, LINEAR", large,
          [] {
            return implicitQuads(QuadPlace::OnFace, {-2.0, 2.0});
          },
          "", kQuadSize),
      mipCase(
          "bias/shader-face-edges", B,
          "texture(cube, P, bias): quads straddling a face edge, bias -2 .. 2", large,
          [] {
            return implicitQuads(QuadPlace::AcrossEdge, {-2.0, 2.0});
          },
          "", kQuadSize),
      mipCase(
          "bias/shader-and-sampler", B,
          "texture(cube, P, bias -3 .. 1) with a sampler LOD bias of 1: the two add",
          biased(large, 1.0f),
          [] {
            return implicitQuads(QuadPlace::OnFace, {-3.0, 1.0});
          },
          "", kQuadSize),
      mipCase("bias/sampler-lod", L, "textureLod with a sampler LOD bias of 1.5, LINEAR",
              biased(linear, 1.5f), [] { return randomLods(76000, -3.0, 8.0); }),
      mipCase("bias/sampler-grad", G, "textureGrad with a sampler LOD bias of -1.75, NEAREST",
              biased(nearest, -1.75f), [] { return randomGrads(82000); }),
      mipCase("bias/before-clamps", L,
              "sampler LOD bias 2, then min and max LOD 1.25 .. 3.5: the bias comes first",
              biasClamps, [] { return randomLods(77000, -3.0, 6.0); }),
      mipCase(
          "query-lod/implicit-quads", Q,
          "textureQueryLod of quads on one face: the level accessed and lambda', LINEAR", large,
          [] { return implicitQuads(QuadPlace::OnFace); }, "", kQuadSize),
      mipCase(
          "query-lod/nearest", Q, "textureQueryLod, NEAREST between levels: x a whole level",
          largeNearest, [] { return implicitQuads(QuadPlace::OnFace); }, "", kQuadSize),
      mipCase(
          "query-lod/face-edges", Q, "textureQueryLod of quads straddling a face edge", large,
          [] { return implicitQuads(QuadPlace::AcrossEdge); }, "", kQuadSize),
      mipCase(
          "query-lod/bias-and-clamps", Q,
          "textureQueryLod, levels 1 .. 6, sampler bias 1, LOD clamps 0.5 .. 4: x clamped and "
          "relative to the base, y not clamped",
          queryWindow, [] { return implicitQuads(QuadPlace::OnFace); }, "", kQuadSize),
      // Mip chains on a cube map array's layer other than 0: the level and the layer together.
      arrayMipCase("array/mip-lod-trilinear-layer-4", L,
                   "textureLod -2 .. 9 on layer 4 (coordinate 3.6) of 6 mipmapped cubes, "
                   "LINEAR_MIPMAP_LINEAR",
                   bilinear(linear), 3.6f, [] { return randomLods(610000, -2.0, 9.0); }),
      arrayMipCase("array/mip-lod-face-edges-layer-1", L,
                   "textureLod within 1.5 texels of a level's edges on layer 1 (coordinate 1), "
                   "LINEAR_MIPMAP_LINEAR",
                   bilinear(linear), 1.0f, [] { return edgeLods(620000); }),
      arrayMipCase("array/mip-grad-layer-2", G,
                   "textureGrad, random gradients, on layer 2 (coordinate 2.25), LINEAR between "
                   "levels",
                   linear, 2.25f, [] { return randomGrads(630000); }),
  };
  // The upload paths (upload_cases.cpp) with a whole chain: every level from its own offset.
  uint64_t seed = 660000;
  for (Upload path : {Upload::PerFace, Upload::PixelBuffer, Upload::AllFaces}) {
    cases.push_back(
        mipCase(fmt::format("upload/{}-mip-trilinear", uploadName(path)), L,
                fmt::format("a chain of {} levels uploaded by the {} path, textureLod -2 .. 9, "
                            "LINEAR_MIPMAP_LINEAR",
                            kLevels, uploadName(path)),
                bilinear(linear), [s = seed += 1000] { return randomLods(s, -2.0, 9.0); }));
    cases.back().setup.upload = path;
  }
  return cases;
}

}  // namespace envmap
