// A cube map in host memory as a picture holds it (a user's map, read by envmap-conform-maps),
// how it travels between the suite's two programs, and what the scene makes of it: the map
// resampled to a candidate's size, and looked up at the exact surface's direction.
#pragma once

#include <array>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "envmap/cube.hpp"
#include "envmap/probe.hpp"

namespace envmap {

// Six faces n x n of RGBA float in layer order, each row after row from texel row j = 0 (as
// uploaded).
struct CubePicture {
  int size = 0;
  std::array<std::vector<glm::vec4>, kFaceCount> faces;
  explicit CubePicture(int n = 0);
  glm::vec4& at(const Texel& t) { return faces[int(t.face)][size_t(t.j) * size + t.i]; }
  const glm::vec4& at(const Texel& t) const { return faces[int(t.face)][size_t(t.j) * size + t.i]; }
};

// The stream envmap-conform-maps writes (`map dump`) and envmap-conform reads: one line
// "envmap-cube 1 <n> <format> <layout>\n", then the six faces' RGBA float texels in the
// machine's byte order (the two programs run on one machine).
void writeCubeStream(std::FILE* out, const CubePicture& cube, const std::string& format,
                     const std::string& layout);
struct StreamedCube {
  std::shared_ptr<CubeImage> cube;  // RGBA32F colours (CubeImage::colours), face after face
  std::string format, layout;
};
// The stream's first line (without its newline) read: the cube made to its size, its texels
// to be read into cube->rgba32f; nothing (and `why`) for a line that is not the header.
std::optional<StreamedCube> cubeStreamHeader(const std::string& line, std::string& why);

// The colour at direction d, bilinear within d's face (texel centres at (i + 1/2) / n, clamped
// to the face): the reference a scene's colour frame is compared with.
glm::vec4 sampleCube(const CubeImage& cube, const glm::dvec3& d);
// The map with faces of n: the source itself at its own size; else each texel the mean of the
// source's texels it covers where n divides the source's size (a box filter, as a mip level
// is made), else of k x k bilinear samples across it (k = ceil(source / n)). RGBA32F colours
// for the driver (ProbeSetup::content).
std::shared_ptr<const CubeImage> resampleCube(const std::shared_ptr<const CubeImage>& cube, int n);

}  // namespace envmap
