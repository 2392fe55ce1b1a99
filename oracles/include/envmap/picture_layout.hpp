// How an environment map's picture files hold a cube: the layouts the suite reads and writes,
// each as the direction every pixel shows. Pixel (x, y) counts from the picture's top-left; the
// cube's own texels are the face table's (cube.hpp: GL 4.6 Table 8.19 = Vulkan "Cube Map Face
// Selection and Transformations"), texel row j = 0 the first row uploaded.
//
//   faces     six pictures n x n, one a face, +X -X +Y -Y +Z -Z: each picture is the face as
//             uploaded (its top row is texel row j = 0, its left column i = 0), the seed's "6
//             pictures of environment" and what glTexImage2D per face takes.
//   cross-h   one 4n x 3n picture: row 1 holds -X +Z +X -Z, +Y sits above +Z and -Y below it,
//             each face as uploaded; the other cells are empty. No standard fixes a cross; this
//             one is the faces as uploaded put where their edges meet (Table 8.19: +Z's right
//             edge is x = +1, +X's left edge z = +1, and so on round; +Y's bottom row z = +1
//             meets +Z's top row y = +1).
//   cross-v   one 3n x 4n picture: +Y over -X +Z +X over -Y over -Z, -Z turned 180 degrees so
//             that its top row (y = -1) meets -Y's bottom row (z = -1).
//   exr-cube  one n x 6n picture: OpenEXR's cube map (ImfEnvmap.h, "Cube Map"), faces stacked
//             +X -X +Y -Y +Z -Z from the top, each as seen from outside the cube, and sampled at
//             its edges: pixel p of a face is at 2p / (n - 1) - 1, so its first and last pixel
//             lie on the cube's edges (not half a pixel in, as a GL texel's centre does).
//   latlong   one 2n x n picture: OpenEXR's latitude-longitude map (ImfEnvmap.h,
//             "Latitude-Longitude Map"): pixel (0, 0) has latitude +pi/2 and longitude +pi, the
//             last pixel latitude -pi/2 and longitude -pi, linear between; latitude +-pi/2 is
//             +-y, latitude 0 longitude 0 is +z, longitude +pi/2 is +x.
// faces and the crosses hold the cube's texels as they are; exr-cube and latlong sample other
// points, so reading them into a cube resamples.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include <glm/vec3.hpp>

#include "envmap/cube.hpp"

namespace envmap {

enum class PictureLayout : uint8_t { Faces, CrossH, CrossV, ExrCube, LatLong };
constexpr int kPictureLayoutCount = 5;

std::string_view layoutName(
    PictureLayout l);  // "faces", "cross-h", "cross-v", "exr-cube", "latlong"
std::optional<PictureLayout> layoutFromName(std::string_view name);
// Whether the layout holds the cube's texels as they are (faces, crosses), or other points.
constexpr bool holdsTexels(PictureLayout l) {
  return l == PictureLayout::Faces || l == PictureLayout::CrossH || l == PictureLayout::CrossV;
}

struct PictureSize {
  int width, height;
};
// One picture of `layout` for faces of n x n (for faces, each of the six).
PictureSize layoutPictureSize(PictureLayout layout, int n);
// The face size n a picture of width x height holds in `layout`, or nothing when its shape is
// not the layout's (cross-h 4:3, cross-v 3:4, exr-cube 1:6, latlong 2:1, faces square).
std::optional<int> layoutFaceSize(PictureLayout layout, int width, int height);
// The one-picture layout a shape says, or nothing (square pictures are faces, named apart).
std::optional<PictureLayout> layoutFromShape(int width, int height);

// Where a cross holds texel (face, i, j) of faces n x n: the picture's pixel (x, y).
struct PicturePixel {
  int x, y;
};
PicturePixel crossPixel(PictureLayout cross, const Texel& t, int n);

// The direction pixel (x, y) of a one-picture layout shows, at the pixel's centre (not
// normalized); nothing for a cross's empty cells. width x height is the picture's size; for
// faces, `picture` says which of the six it is.
std::optional<glm::dvec3> pictureDirection(PictureLayout layout, int x, int y, int width,
                                           int height, Face picture = Face::PosX);

// Where direction d falls in an exr-cube picture of faces n x n, or a latlong picture of
// width x height: (x, y) in pixel units with pixel centres at whole numbers (ImfEnvmap.h's
// pixel positions), within the face for exr-cube.
struct PicturePoint {
  double x, y;
};
PicturePoint exrCubePoint(const glm::dvec3& d, int n);
PicturePoint latLongPoint(const glm::dvec3& d, int width, int height);

}  // namespace envmap
