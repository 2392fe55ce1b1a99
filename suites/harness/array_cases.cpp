// Cube map arrays' cases (probe.hpp's cubeLayers): the layer the fourth coordinate selects
// (layer.hpp) at and around every rounding boundary, beyond both ends and at the special
// values; and the lookup, LINEAR, gather and wrap-mode checks on a layer other than 0.
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "case_builder.hpp"
#include "envmap/float_bits.hpp"

namespace envmap {
namespace {

constexpr int kCubes = 6;  // the arrays' cubes: 36 layer-faces

// Every input's layer coordinate set to q.
CaseInputs onLayer(CaseInputs c, float q) {
  for (glm::vec4& v : c.inputs) v.w = q;
  return c;
}

// 16 random directions at each layer coordinate of qs.
CaseInputs atCoordinates(const std::vector<float>& qs, uint64_t seed) {
  Builder b(1);
  uint64_t r = seed;
  for (float q : qs)
    for (int n = 0; n < 16; ++n) b.add(vec(randomUnit(++r), q));
  return b.done();
}

// Layer coordinates at each tie k + 1/2 (k = -2 .. kCubes), 1 .. 4 ULPs either side, at each
// whole k and 1 ULP either side; -0 and +-denormals.
CaseInputs layerCoordinates(uint64_t seed) {
  std::vector<float> qs = {-0.0f, std::numeric_limits<float>::denorm_min(),
                           -std::numeric_limits<float>::denorm_min()};
  for (int k = -2; k <= kCubes; ++k) {
    for (int64_t u = -4; u <= 4; ++u) qs.push_back(stepUlps(float(k) + 0.5f, u));
    for (int64_t u = -1; u <= 1; ++u) qs.push_back(stepUlps(float(k), u));
  }
  return atCoordinates(qs, seed);
}

// Far beyond both ends, finite: clamp(RNE(a), 0, layers - 1) is the first or the last layer
// however far, where a conversion to an integer before the clamp would overflow.
CaseInputs hugeCoordinates(uint64_t seed) {
  return atCoordinates({1e9f, -1e9f, 0x1p31f, -0x1p31f, 0x1p32f, 1e30f, -1e30f, 3.4e38f, -3.4e38f},
                       seed);
}

CaseSpec arrayCase(std::string name, ProbeKind kind, std::string what,
                   std::function<CaseInputs()> inputs, Method method = Method::Builtin,
                   bool seamless = true, Wrap wrap = Wrap::ClampToEdge) {
  ProbeSetup setup{kind, Stage::Fragment, 64, seamless, method};
  setup.cubeLayers = kCubes;
  setup.wrap = wrap;
  return explicitCase(std::move(name), setup, std::move(what), std::move(inputs));
}

}  // namespace

std::vector<CaseSpec> arrayCases() {
  using K = ProbeKind;
  return {
      arrayCase("array/layer-rounding", K::Lookup,
                fmt::format("{} cubes: the layer coordinate at every tie k + 1/2 and 1 .. 4 ULPs "
                            "either side, whole and 1 ULP either side, beyond both ends, -0, "
                            "denormal",
                            kCubes),
                [] { return layerCoordinates(97000); }),
      arrayCase("array/layer-huge", K::Lookup,
                "layer coordinates +-1e9, +-2^31, 2^32, +-1e30, +-3.4e38: the first or the last "
                "layer",
                [] { return hugeCoordinates(97300); }),
      arrayCase("array/linear-layer-rounding", K::Linear,
                "the same coordinates, LINEAR: one layer's texels blended, never two layers'",
                [] { return layerCoordinates(97500); }),
      arrayCase("array/lookup-layer-3", K::Lookup,
                "NEAREST on layer 3 (coordinate 2.75): random directions, near the face edges",
                [] {
                  return onLayer(joined(randomDirections(98000, 4096), nearEdges(98500, 64, 4096)),
                                 2.75f);
                }),
      arrayCase("array/linear-face-edges", K::Linear,
                "LINEAR on the last layer (coordinate 5): within 1.5 texels of an edge or corner, "
                "seamless",
                [] { return onLayer(nearEdges(99000, 64), 5.0f); }),
      arrayCase(
          "array/linear-non-seamless", K::Linear,
          "LINEAR on layer 2, near the edges, without seamless filtering (desktop GL; Vulkan "
          "with VK_EXT_non_seamless_cube_map)",
          [] { return onLayer(nearEdges(99500, 64, 4096), 2.0f); }, Method::Builtin, false),
      arrayCase("array/gather-face-edges", K::Gather,
                "textureGather on layer 1 (coordinate 1.25), components 0 and 1, random and near "
                "the edges and corners",
                [] {
                  return onLayer(joined(randomDirections(99700, 2048), nearEdges(99800, 64, 4096)),
                                 1.25f);
                }),
      arrayCase(
          "array/gather-blue-alpha-rounding", K::Gather,
          "textureGather, components 2 and 3, at the layer coordinates of layer-rounding",
          [] { return layerCoordinates(99900); }, Method::BlueAlpha),
      // Wrap modes within the faces of a layer other than 0 (wrap.hpp; no CLAMP_TO_BORDER,
      // whose border colour names no layer).
      arrayCase(
          "array/wrap-repeat-linear-non-seamless", K::Linear,
          "LINEAR on layer 4 (coordinate 3.5), REPEAT within each face without seamless "
          "filtering, near the edges (GL 4.6 Table 8.20)",
          [] { return onLayer(nearEdges(99950, 64, 4096), 3.5f); }, Method::Builtin, false,
          Wrap::Repeat),
      arrayCase(
          "array/wrap-mirrored-repeat-nearest-non-seamless", K::Lookup,
          "NEAREST on layer 1 (coordinate 0.5000001), MIRRORED_REPEAT within each face without "
          "seamless filtering, near the edges",
          [] { return onLayer(nearEdges(99970, 64, 4096), 0.5000001f); }, Method::Builtin, false,
          Wrap::MirroredRepeat),
  };
}

}  // namespace envmap
