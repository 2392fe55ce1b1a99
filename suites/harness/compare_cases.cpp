// The compare probes' cases: samplerCubeShadow on a depth cube (compare.hpp) with every compare
// function, D32F and D16, references at, one ULP and one D16 step either side of, and far from
// the depth of the texel the lookup fetches, and of its neighbour; references beyond [0, 1]
// (clamped for D16 alone); LINEAR's filtered comparisons at random, at face edges and corners,
// seamless and not; an odd face size.
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "case_builder.hpp"
#include "envmap/float_bits.hpp"

namespace envmap {
namespace {

// References near the depth of the texel direction d fetches (NEAREST's exact texel), in turn:
// at it, 1 ULP above and below, 1.5 D16 steps above and below (where D16 compares as exact
// arithmetic does, however it quantizes the reference), 2^-8 above, anywhere in [0, 1],
// and at the depth of the next texel along the face (where a lookup one texel off compares
// otherwise); of cube map array layer `layer`.
float referenceFor(const glm::vec3& d, int size, TexelFormat f, uint64_t k, int layer) {
  const Texel t = nearestTexel(d, size);
  const double depth = compareDepth(t, size, f, layer), step = 1.0 / 65535.0;
  const float at = float(depth);
  switch (k % 8) {
    case 0:
      return at;
    case 1:
      return std::nextafter(at, 2.0f);
    case 2:
      return std::nextafter(at, -1.0f);
    case 3:
      return float(depth + 1.5 * step);
    case 4:
      return float(depth - 1.5 * step);
    case 5:
      return float(depth + 0x1p-8);
    case 6:
      return float(uniform(k));
    default:
      return float(compareDepth({t.face, t.i + 1 < size ? t.i + 1 : t.i - 1, t.j}, size, f, layer));
  }
}

CaseInputs withReferences(const std::vector<glm::vec3>& dirs, int size, TexelFormat f,
                          int layer = 0) {
  Builder b(1);
  for (size_t k = 0; k < dirs.size(); ++k)
    b.add(glm::vec4(dirs[k], referenceFor(dirs[k], size, f, k, layer)));
  return b.done();
}

std::vector<glm::vec3> randomDirs(uint64_t seed, size_t n = 4096) {
  std::vector<glm::vec3> d;
  for (size_t k = 0; k < n; ++k) d.push_back(glm::vec3(vec(randomUnit(seed + k))));
  return d;
}
std::vector<glm::vec3> edgeDirs(uint64_t seed, int size, size_t n = 4096) {
  const CaseInputs c = nearEdges(seed, size, n);
  std::vector<glm::vec3> d;
  for (const glm::vec4& v : c.inputs) d.push_back(glm::vec3(v));
  return d;
}

// References beyond [0, 1] (and +-Inf) toward the texel of depth 0, +X (0, 0) (compareDepthCode
// of k = 0), and at random: GREATER_OR_EQUAL there tells a clamped reference (0 >= 0 holds)
// from an unclamped one (-0.5 >= 0 does not).
CaseInputs beyondRange(uint64_t seed, int size) {
  Builder b(1);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const float refs[] = {-0.5f, -kInf, -1e-30f, 1.5f, kInf, 2.0f};
  const glm::dvec3 zero = texelCentreDirection({Face::PosX, 0, 0}, size);
  for (size_t k = 0; k < 1024; ++k) {
    const glm::vec3 d = k % 2 ? glm::vec3(vec(randomUnit(seed + k))) : glm::vec3(vec(zero));
    b.add(glm::vec4(d, refs[k / 2 % 6]));
  }
  return b.done();
}

CaseSpec compareCase(std::string name, ProbeKind kind, CompareOp op, TexelFormat f,
                     std::string what, std::function<CaseInputs()> inputs, int size = 64,
                     bool seamless = true, Method method = Method::Builtin) {
  ProbeSetup setup{kind, Stage::Fragment, size, seamless, method, f};
  setup.compare = op;
  return explicitCase(std::move(name), setup, std::move(what), std::move(inputs));
}

}  // namespace

std::vector<CaseSpec> compareCases() {
  std::vector<CaseSpec> cases;
  const ProbeKind N = ProbeKind::Compare, L = ProbeKind::CompareLinear;
  const TexelFormat D32 = TexelFormat::D32f, D16 = TexelFormat::D16;
  for (int o = 0; o < kCompareOpCount; ++o)
    for (TexelFormat f : {D32, D16}) {
      const CompareOp op = CompareOp(o);
      const std::string name =
          fmt::format("compare/{}{}", compareOpName(op), f == D16 ? "-d16" : "");
      cases.push_back(compareCase(
          name, N, op, f,
          fmt::format("NEAREST {} of a {} cube at random: references at, 1 ULP and 1.5 D16 steps "
                      "from the fetched texel's depth, and at its neighbour's",
                      compareOpName(op), formatName(f)),
          [o, f] { return withReferences(randomDirs(96000 + 97 * o), 64, f); }));
    }
  const CompareOp LE = CompareOp::LessOrEqual, GE = CompareOp::GreaterOrEqual;
  cases.push_back(compareCase(
      "compare/face-edges", N, LE, D32,
      "NEAREST within 1.5 texels of an edge or corner, where faces tie: the texels either face "
      "may fetch",
      [] { return withReferences(edgeDirs(97000, 64), 64, D32); }));
  cases.push_back(compareCase("compare/clamp-d16", N, GE, D16,
                              "references beyond [0, 1] and +-Inf: D16 clamps them to [0, 1]",
                              [] { return beyondRange(98000, 64); }));
  cases.push_back(compareCase("compare/no-clamp-d32f", N, GE, D32,
                              "the same references: D32F compares them unclamped",
                              [] { return beyondRange(98000, 64); }));
  cases.push_back(compareCase(
      "compare/odd-size", N, LE, D32, "a 7 x 7 face: random directions and near its edges",
      [] {
        std::vector<glm::vec3> d = randomDirs(99000, 2048), e = edgeDirs(99500, 7, 2048);
        d.insert(d.end(), e.begin(), e.end());
        return withReferences(d, 7, D32);
      },
      7));
  for (CompareOp op : {LE, CompareOp::Greater})
    for (TexelFormat f : {D32, D16})
      cases.push_back(compareCase(
          fmt::format("compare/linear-{}{}", compareOpName(op), f == D16 ? "-d16" : ""), L, op, f,
          fmt::format("LINEAR {} of a {} cube at random: the footprint's four comparisons "
                      "filtered",
                      compareOpName(op), formatName(f)),
          [f, op] { return withReferences(randomDirs(100000 + 31 * int(op)), 64, f); }));
  cases.push_back(compareCase(
      "compare/linear-face-edges", L, LE, D32,
      "LINEAR within 1.5 texels of an edge or corner: taps from the adjacent faces, one missing "
      "at a corner",
      [] { return withReferences(edgeDirs(101000, 64), 64, D32); }));
  cases.push_back(compareCase(
      "compare/linear-non-seamless", L, LE, D32,
      "the same without seamless filtering: each face's own edge texels clamped",
      [] { return withReferences(edgeDirs(102000, 64), 64, D32); }, 64, false));
  // textureGather with a reference: the footprint's four comparisons.
  const Method G = Method::Gather;
  cases.push_back(compareCase(
      "compare/gather", N, LE, D32, "textureGather(cubeShadow, P, ref) of random directions",
      [] { return withReferences(randomDirs(103000), 64, D32); }, 64, true, G));
  cases.push_back(compareCase(
      "compare/gather-greater-d16", N, CompareOp::Greater, D16, "the same, GREATER on D16",
      [] { return withReferences(randomDirs(104000), 64, D16); }, 64, true, G));
  cases.push_back(compareCase(
      "compare/gather-face-edges", N, LE, D32,
      "within 1.5 texels of an edge or corner: taps from the adjacent faces, one missing at a "
      "corner",
      [] { return withReferences(edgeDirs(105000, 64), 64, D32); }, 64, true, G));
  cases.push_back(compareCase(
      "compare/gather-non-seamless", N, LE, D32,
      "the same without seamless filtering: each face's own edge texels clamped",
      [] { return withReferences(edgeDirs(106000, 64), 64, D32); }, 64, false, G));
  // samplerCubeArrayShadow: an array of 6 cubes of 32 x 32, every texel of every layer its own
  // depth, the layer the case's coordinate selects (probe.hpp's arrayLayer).
  auto array = [&](std::string name, ProbeKind kind, CompareOp op, TexelFormat f, float layer,
                   std::string what, std::function<CaseInputs()> inputs, Method m) {
    CaseSpec c =
        compareCase(std::move(name), kind, op, f, std::move(what), std::move(inputs), 32, true, m);
    c.setup.cubeLayers = 6, c.setup.arrayLayer = layer;
    cases.push_back(std::move(c));
  };
  const Method B = Method::Builtin;
  array(
      "compare/array-less-or-equal", N, LE, D32, 2.75f,
      "a shadow cube array, layer 3 (coordinate 2.75), NEAREST at random: references about that "
      "layer's depths",
      [] { return withReferences(randomDirs(107000), 32, D32, 3); }, B);
  array(
      "compare/array-greater-d16", N, CompareOp::Greater, D16, 4.375f,
      "the same, GREATER on D16, layer 4 (coordinate 4.375), near the edges too",
      [] {
        std::vector<glm::vec3> d = randomDirs(108000, 2048), e = edgeDirs(108500, 32, 2048);
        d.insert(d.end(), e.begin(), e.end());
        return withReferences(d, 32, D16, 4);
      },
      B);
  array(
      "compare/array-linear-face-edges", L, LE, D32, 5.0f,
      "LINEAR on the last layer within 1.5 texels of an edge or corner",
      [] { return withReferences(edgeDirs(109000, 32), 32, D32, 5); }, B);
  array(
      "compare/array-gather", N, LE, D32, 1.25f,
      "textureGather(cubeArrayShadow, P, ref) on layer 1, random and near the edges and corners",
      [] {
        std::vector<glm::vec3> d = randomDirs(110000, 2048), e = edgeDirs(110500, 32, 2048);
        d.insert(d.end(), e.begin(), e.end());
        return withReferences(d, 32, D32, 1);
      },
      G);
  return cases;
}

}  // namespace envmap
