#include "envmap/picture_layout.hpp"

#include "envmap/names.hpp"

#include <cmath>

#include <array>
#include <numbers>

#include <glm/common.hpp>

namespace envmap {
namespace {

constexpr std::array<std::string_view, kPictureLayoutCount> kNames = {"faces", "cross-h", "cross-v",
                                                                      "exr-cube", "latlong"};

// A cross's cells, (column, row) per face in layer order; cross-v turns -Z by 180 degrees.
struct Cell {
  int column, row;
};
constexpr std::array<Cell, kFaceCount> kCrossH = {{{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}}};
constexpr std::array<Cell, kFaceCount> kCrossV = {{{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {1, 3}}};
bool turned(PictureLayout cross, Face f) {
  return cross == PictureLayout::CrossV && f == Face::NegZ;
}
const std::array<Cell, kFaceCount>& cellsOf(PictureLayout cross) {
  return cross == PictureLayout::CrossH ? kCrossH : kCrossV;
}

// OpenEXR's cube faces (ImfEnvmap.h's diagram), in its order +X -X +Y -Y +Z -Z (= layer order):
// pixel (X, Y) of a face shows the direction with d[major] = majorSign and d[xAxis] = xSign a(X),
// d[yAxis] = ySign a(Y), a(p) = 2p / (n - 1) - 1. From the diagram's corners: +X's top-left is
// corner 3 (+x, +y, -z) and its top-right corner 7 (+x, +y, +z), so X runs along +z and Y along -y.
struct ExrFace {
  int major, majorSign, xAxis, xSign, yAxis, ySign;
};
constexpr std::array<ExrFace, kFaceCount> kExrFaces = {{{0, 1, 2, 1, 1, -1},
                                                        {0, -1, 2, -1, 1, -1},
                                                        {1, 1, 0, 1, 2, -1},
                                                        {1, -1, 0, 1, 2, 1},
                                                        {2, 1, 0, -1, 1, -1},
                                                        {2, -1, 0, 1, 1, -1}}};

double edgeSampled(double p, int n) {  // a(p): pixel 0 and n - 1 on the cube's edges
  return n > 1 ? 2.0 * p / (n - 1) - 1.0 : 0.0;
}

}  // namespace

std::string_view layoutName(PictureLayout l) {
  return kNames[int(l)];
}

std::optional<PictureLayout> layoutFromName(std::string_view name) {
  return fromName<PictureLayout>(kNames, name);
}

PictureSize layoutPictureSize(PictureLayout layout, int n) {
  switch (layout) {
    case PictureLayout::CrossH:
      return {4 * n, 3 * n};
    case PictureLayout::CrossV:
      return {3 * n, 4 * n};
    case PictureLayout::ExrCube:
      return {n, 6 * n};
    case PictureLayout::LatLong:
      return {2 * n, n};
    case PictureLayout::Faces:
      break;
  }
  return {n, n};
}

std::optional<int> layoutFaceSize(PictureLayout layout, int width, int height) {
  if (width <= 0 || height <= 0) return std::nullopt;
  const PictureSize unit = layoutPictureSize(layout, 1);
  if (width % unit.width != 0 || height % unit.height != 0) return std::nullopt;
  const int n = width / unit.width;
  if (height / unit.height != n) return std::nullopt;
  return n;
}

std::optional<PictureLayout> layoutFromShape(int width, int height) {
  for (PictureLayout l : {PictureLayout::CrossH, PictureLayout::CrossV, PictureLayout::ExrCube,
                          PictureLayout::LatLong})
    if (layoutFaceSize(l, width, height)) return l;
  return std::nullopt;
}

PicturePixel crossPixel(PictureLayout cross, const Texel& t, int n) {
  const Cell c = cellsOf(cross)[int(t.face)];
  const bool turn = turned(cross, t.face);
  return {c.column * n + (turn ? n - 1 - t.i : t.i), c.row * n + (turn ? n - 1 - t.j : t.j)};
}

std::optional<glm::dvec3> pictureDirection(PictureLayout layout, int x, int y, int width,
                                           int height, Face picture) {
  switch (layout) {
    case PictureLayout::Faces:
      return texelCentreDirection({picture, x, y}, width);
    case PictureLayout::CrossH:
    case PictureLayout::CrossV: {
      const int n = layoutFaceSize(layout, width, height).value_or(0);
      if (n == 0) return std::nullopt;
      for (int f = 0; f < kFaceCount; ++f) {
        const Cell c = cellsOf(layout)[f];
        if (x / n != c.column || y / n != c.row) continue;
        const bool turn = turned(layout, Face(f));
        const int i = x % n, j = y % n;
        return texelCentreDirection({Face(f), turn ? n - 1 - i : i, turn ? n - 1 - j : j}, n);
      }
      return std::nullopt;
    }
    case PictureLayout::ExrCube: {
      const int n = width;
      const ExrFace& e = kExrFaces[y / n];
      glm::dvec3 d(0.0);
      d[e.major] = e.majorSign;
      d[e.xAxis] = e.xSign * edgeSampled(x, n);
      d[e.yAxis] = e.ySign * edgeSampled(y % n, n);
      return d;
    }
    case PictureLayout::LatLong: {
      const double pi = std::numbers::pi;
      const double lat = height > 1 ? pi * (0.5 - double(y) / (height - 1)) : 0.0;
      const double lon = width > 1 ? pi * (1.0 - 2.0 * x / (width - 1)) : 0.0;
      return glm::dvec3(std::sin(lon) * std::cos(lat), std::sin(lat),
                        std::cos(lon) * std::cos(lat));
    }
  }
  return std::nullopt;
}

PicturePoint exrCubePoint(const glm::dvec3& d, int n) {
  const glm::dvec3 a = glm::abs(d);
  // OpenEXR's major axis: x where |x| is the largest or tied, then y over z.
  const int major = a.x >= a.y && a.x >= a.z ? 0 : a.y >= a.z ? 1 : 2;
  const int face = 2 * major + (d[major] > 0.0 ? 0 : 1);
  const ExrFace& e = kExrFaces[face];
  const double m = a[major] > 0.0 ? a[major] : 1.0;
  const double toPixel = 0.5 * (n - 1);
  return {(e.xSign * d[e.xAxis] / m + 1.0) * toPixel,
          face * n + (e.ySign * d[e.yAxis] / m + 1.0) * toPixel};
}

PicturePoint latLongPoint(const glm::dvec3& d, int width, int height) {
  const double pi = std::numbers::pi;
  const double lat = std::atan2(d.y, std::hypot(d.x, d.z));
  const double lon = d.x == 0.0 && d.z == 0.0 ? 0.0 : std::atan2(d.x, d.z);
  return {0.5 * (1.0 - lon / pi) * (width - 1), (0.5 - lat / pi) * (height - 1)};
}

}  // namespace envmap
