// The ways a cube's texels get in (probe.hpp's Upload): the seed's TexImage2D a face, a pixel
// unpack buffer, all six faces in one TextureSubImage3D, Vulkan's copy region a face; each judged
// by the same exact NEAREST lookups as the storage path every other case takes. An upload path
// alone can break a driver (piglit's "cubemap pbo" crashes zink here), so each path runs on a
// power-of-two and an odd face, in RGBA32F and RGBA8, and on the seed's 1 x 1 RGB cube, whose
// three-byte rows the unpack alignment must not pad.
#include <fmt/format.h>

#include "case_builder.hpp"

namespace envmap {
namespace {

CaseSpec uploadCase(Upload path, ProbeKind kind, int size, TexelFormat format, uint64_t seed) {
  ProbeSetup setup{kind, Stage::Fragment, size, true, Method::Builtin};
  setup.format = format;
  setup.upload = path;
  const bool faces = kind == ProbeKind::Faces;
  const std::string name =
      faces ? fmt::format("upload/{}-faces", uploadName(path))
            : fmt::format("upload/{}-{}-{}", uploadName(path),
                          format == TexelFormat::Rgba32f ? "lookup" : formatName(format), size);
  const std::string what =
      faces ? fmt::format("the seed's 1 x 1 RGB cube uploaded by the {} path, random directions",
                          uploadName(path))
            : fmt::format(
                  "a {} x {} {} texel-id cube uploaded by the {} path, NEAREST lookups "
                  "near the edges and at random",
                  size, size, formatName(format), uploadName(path));
  return explicitCase(name, setup, what, [seed, size, faces] {
    return faces ? randomDirections(seed, 4096)
                 : joined(nearEdges(seed, size, 4096), randomDirections(seed + 50000, 4096));
  });
}

}  // namespace

std::vector<CaseSpec> uploadCases() {
  std::vector<CaseSpec> cases;
  uint64_t seed = 640000;
  for (Upload path : {Upload::PerFace, Upload::PixelBuffer, Upload::AllFaces}) {
    cases.push_back(uploadCase(path, ProbeKind::Lookup, 64, TexelFormat::Rgba32f, seed += 1000));
    cases.push_back(uploadCase(path, ProbeKind::Lookup, 63, TexelFormat::Rgba32f, seed += 1000));
    cases.push_back(uploadCase(path, ProbeKind::Lookup, 63, TexelFormat::Rgba8, seed += 1000));
    cases.push_back(uploadCase(path, ProbeKind::Faces, 1, TexelFormat::Rgba32f, seed += 1000));
  }
  return cases;
}

}  // namespace envmap
