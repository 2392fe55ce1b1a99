// The layouts of map pictures (picture_layout.hpp), against their sources: OpenEXR's
// ImfEnvmap.h (its cube diagram's corners, its latitude-longitude anchors) and the face table.
#include <cmath>

#include <array>
#include <numbers>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "envmap/picture_layout.hpp"

namespace envmap {
namespace {

double angle(const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// ImfEnvmap.h's cube: corner k is (x, y, z) with bit 0 of k for +x, bit 1 for +y, bit 2 for +z
// (0 is (-1, -1, -1), 7 is (+1, +1, +1)); each face's picture lists its corners top-left,
// top-right, bottom-left, bottom-right.
constexpr std::array<std::array<int, 4>, kFaceCount> kExrCorners = {
    {{3, 7, 1, 5}, {6, 2, 4, 0}, {6, 7, 2, 3}, {0, 1, 4, 5}, {7, 6, 5, 4}, {2, 3, 0, 1}}};

TEST(PictureLayout, ExrCubeCornersAreTheDiagramOfImfEnvmap) {
  const int n = 8;
  for (int f = 0; f < kFaceCount; ++f) {
    const std::array<std::array<int, 2>, 4> at = {{{0, 0}, {n - 1, 0}, {0, n - 1}, {n - 1, n - 1}}};
    for (int c = 0; c < 4; ++c) {
      const int k = kExrCorners[f][c];
      const glm::dvec3 want(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
      const auto d = pictureDirection(PictureLayout::ExrCube, at[c][0], f * n + at[c][1], n, 6 * n);
      ASSERT_TRUE(d);
      EXPECT_EQ(*d, want) << faceName(Face(f)) << " corner " << c;
    }
  }
}

TEST(PictureLayout, ExrCubePointInvertsEveryPixel) {
  const int n = 9;
  for (int y = 0; y < 6 * n; ++y)
    for (int x = 0; x < n; ++x) {
      const glm::dvec3 d = *pictureDirection(PictureLayout::ExrCube, x, y, n, 6 * n);
      const PicturePoint p = exrCubePoint(d, n);
      // Pixels on a cube edge lie on two faces: OpenEXR's tie rule may pick the other one.
      if (std::fabs(std::fabs(d.x) - std::fabs(d.y)) < 1e-12 ||
          std::fabs(std::fabs(d.y) - std::fabs(d.z)) < 1e-12 ||
          std::fabs(std::fabs(d.x) - std::fabs(d.z)) < 1e-12) {
        EXPECT_LT(angle(*pictureDirection(PictureLayout::ExrCube, int(std::lround(p.x)),
                                          int(std::lround(p.y)), n, 6 * n),
                        d),
                  1e-9);
        continue;
      }
      EXPECT_NEAR(p.x, x, 1e-9);
      EXPECT_NEAR(p.y, y, 1e-9);
    }
}

TEST(PictureLayout, LatLongAnchorsAreImfEnvmaps) {
  const int w = 17, h = 9;  // odd, so that the centre and quarter columns are pixels
  auto dir = [&](int x, int y) { return *pictureDirection(PictureLayout::LatLong, x, y, w, h); };
  // "Pixel (dataWindow.min.x, dataWindow.min.y) has latitude +pi/2 and longitude +pi" and
  // "latitudes -pi/2 and +pi/2 correspond to the negative and positive y direction".
  EXPECT_LT(angle(dir(0, 0), {0, 1, 0}), 1e-12);
  EXPECT_LT(angle(dir(w - 1, h - 1), {0, -1, 0}), 1e-12);
  // "Latitude 0, longitude 0 points into positive z direction".
  EXPECT_LT(angle(dir((w - 1) / 2, (h - 1) / 2), {0, 0, 1}), 1e-12);
  // "latitude 0, longitude pi/2 points into positive x direction": longitude falls from +pi
  // at the left to -pi at the right, so +pi/2 is a quarter of the way.
  EXPECT_LT(angle(dir((w - 1) / 4, (h - 1) / 2), {1, 0, 0}), 1e-12);
  EXPECT_LT(angle(dir(3 * (w - 1) / 4, (h - 1) / 2), {-1, 0, 0}), 1e-12);
  EXPECT_LT(angle(dir(0, (h - 1) / 2), {0, 0, -1}), 1e-12);
  for (int y = 1; y < h - 1; ++y)  // off the poles, where longitude is undefined
    for (int x = 1; x < w - 1; ++x) {
      const PicturePoint p = latLongPoint(dir(x, y), w, h);
      EXPECT_NEAR(p.x, x, 1e-9);
      EXPECT_NEAR(p.y, y, 1e-9);
    }
}

// A cross is the faces as uploaded where their edges meet: wherever two pixels side by side lie
// in different faces, their directions are about a texel apart (tens of degrees if a face were
// placed, mirrored or turned wrong).
TEST(PictureLayout, CrossesAreContinuousAcrossEveryEdge) {
  const int n = 16;
  for (PictureLayout cross : {PictureLayout::CrossH, PictureLayout::CrossV}) {
    const PictureSize size = layoutPictureSize(cross, n);
    int edges = 0;
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x)
        for (auto [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
          if (x + dx >= size.width || y + dy >= size.height) continue;
          const auto a = pictureDirection(cross, x, y, size.width, size.height);
          const auto b = pictureDirection(cross, x + dx, y + dy, size.width, size.height);
          if (!a || !b) continue;
          EXPECT_LT(angle(*a, *b), 2.0 / n) << layoutName(cross) << " at " << x << ", " << y;
          edges += (x + dx) / n != x / n || (y + dy) / n != y / n;
        }
    // The cube's edges a cross shows whole: 5 of its 12, n pixels each.
    EXPECT_EQ(edges, 5 * n) << layoutName(cross);
  }
}

TEST(PictureLayout, CrossPixelsHoldTheirTexels) {
  const int n = 5;
  for (PictureLayout cross : {PictureLayout::CrossH, PictureLayout::CrossV}) {
    const PictureSize size = layoutPictureSize(cross, n);
    int empty = 0;
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x)
        empty += !pictureDirection(cross, x, y, size.width, size.height);
    EXPECT_EQ(empty, 6 * n * n);  // half the 12 cells
    for (int f = 0; f < kFaceCount; ++f)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const Texel t{Face(f), i, j};
          const PicturePixel p = crossPixel(cross, t, n);
          EXPECT_EQ(*pictureDirection(cross, p.x, p.y, size.width, size.height),
                    texelCentreDirection(t, n));
        }
  }
}

TEST(PictureLayout, ShapesNameTheirLayouts) {
  EXPECT_EQ(layoutFromShape(256, 192), PictureLayout::CrossH);
  EXPECT_EQ(layoutFromShape(192, 256), PictureLayout::CrossV);
  EXPECT_EQ(layoutFromShape(64, 384), PictureLayout::ExrCube);
  EXPECT_EQ(layoutFromShape(128, 64), PictureLayout::LatLong);
  EXPECT_EQ(layoutFromShape(64, 64), std::nullopt);  // faces come six, named apart
  EXPECT_EQ(layoutFromShape(100, 70), std::nullopt);
  EXPECT_EQ(layoutFaceSize(PictureLayout::CrossH, 256, 192), 64);
  EXPECT_EQ(layoutFaceSize(PictureLayout::CrossH, 258, 192), std::nullopt);
  EXPECT_EQ(layoutFaceSize(PictureLayout::LatLong, 128, 64), 64);
  EXPECT_EQ(layoutFaceSize(PictureLayout::Faces, 32, 31), std::nullopt);
  for (int l = 0; l < kPictureLayoutCount; ++l)
    EXPECT_EQ(layoutFromName(layoutName(PictureLayout(l))), PictureLayout(l));
  EXPECT_EQ(layoutFromName("cross"), std::nullopt);
}

}  // namespace
}  // namespace envmap
