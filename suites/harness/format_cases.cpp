// Texel formats (probe.hpp's TexelFormat): the lookup of a cube in each format the lookup
// takes, its texel ids decoded exactly (canonicalTexel), NEAREST at random and near the face
// edges and corners; and textureGather of integer cubes (RGBA32UI, RGBA32I), where the ids are
// whole numbers that no filter touches.
#include <algorithm>

#include <fmt/format.h>

#include "case_builder.hpp"

namespace envmap {
namespace {

CaseInputs randomAndEdges(uint64_t seed, int size) {
  return joined(randomDirections(seed, 4096), nearEdges(seed + 5000, size, 4096));
}

}  // namespace

std::vector<CaseSpec> formatCases() {
  std::vector<CaseSpec> cases;
  uint64_t seed = 120000;
  // The NEAREST lookup of every format but the depth ones; LINEAR of every colour format but
  // the integer ones, within the format's own resolution (FormatFilterPrecision, judge.cpp;
  // sRGB against its decoded texels). Each at the largest face up to 64 the format's ids fit.
  for (ProbeKind kind : {ProbeKind::Lookup, ProbeKind::Linear})
    for (int k = 0; k < kTexelFormatCount; ++k) {
      const TexelFormat f = TexelFormat(k);
      const bool linear = kind == ProbeKind::Linear;
      if (f == TexelFormat::Rgba32f || isDepthFormat(f) || (linear && isIntegerFormat(f)) ||
          isCompressedFormat(f))
        continue;
      const int size = std::min(64, formatMaxSize(f));
      const ProbeSetup setup{kind, Stage::Fragment, size, true, Method::Builtin, f};
      const uint64_t s = linear ? 320000 + 10000 * uint64_t(k) : seed += 10000;
      cases.push_back(explicitCase(
          fmt::format("format/{}{}", formatName(f), linear ? "-linear" : ""), setup,
          linear ? fmt::format("LINEAR (seamless) of a {} x {} {} cube: random directions and "
                               "near the edges and corners, the blend of texel ids within the "
                               "format's resolution",
                               size, size, formatName(f))
                 : fmt::format("NEAREST lookup of a {} x {} {} cube: random directions and near "
                               "the edges and corners, each texel id decoded exactly",
                               size, size, formatName(f)),
          [s, size] { return randomAndEdges(s, size); }));
    }
  for (TexelFormat f : {TexelFormat::Rgba32ui, TexelFormat::Rgba32i}) {
    ProbeSetup setup{ProbeKind::Gather, Stage::Fragment, 64, true, Method::Builtin, f};
    if (f == TexelFormat::Rgba32i) setup.method = Method::BlueAlpha;
    cases.push_back(explicitCase(
        fmt::format("format/gather-{}", formatName(f)), setup,
        fmt::format("textureGather of a {} cube ({}), random and near the edges and corners",
                    formatName(f),
                    f == TexelFormat::Rgba32i ? "components 2, 3" : "components 0, 1"),
        [s = seed += 10000] { return randomAndEdges(s, 64); }));
  }
  // The block-compressed formats (encodeBlock, block.hpp), NEAREST and LINEAR, on 32 x 32 faces
  // (8 x 8 blocks), random and near the edges and corners (where blocks of two faces meet).
  uint64_t blockSeed = 600000;
  for (TexelFormat f :
       {TexelFormat::Bc1, TexelFormat::Bc3, TexelFormat::Bc7, TexelFormat::Etc2Rgba8})
    for (ProbeKind kind : {ProbeKind::Lookup, ProbeKind::Linear}) {
      const bool linear = kind == ProbeKind::Linear;
      const ProbeSetup setup{kind, Stage::Fragment, 32, true, Method::Builtin, f};
      cases.push_back(explicitCase(
          fmt::format("format/{}{}", formatName(f), linear ? "-linear" : ""), setup,
          fmt::format("{} (seamless) of a 32 x 32 {} cube: random directions and near the edges "
                      "and corners, judged against its blocks as the format decodes them",
                      linear ? "LINEAR" : "NEAREST lookup", formatName(f)),
          [s = blockSeed += 10000] { return randomAndEdges(s, 32); }));
    }
  return cases;
}

}  // namespace envmap
