// The suite's own orientation maps, and the check that a map read from a file lands on the
// right faces the right way up: every texel, and lookups through the face table.
//
// The orientation map paints each direction d as the colour (d / |d| + 1) / 2: +X is red, +Y
// green, +Z blue, the negative axes their absence, and every texel tells the direction it was
// painted for. Read back through a layout, a texel's colour decodes to a direction that must lie
// within PicturePrecision of the direction through the texel's centre (Table 8.19); a face read
// from the wrong place, mirrored or turned decodes to directions tens of degrees off.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "envmap/cube.hpp"
#include "map_file.hpp"

namespace envmap {

glm::vec3 orientationColour(const glm::dvec3& d);
glm::dvec3 orientationDirection(const glm::vec4& colour);  // the direction a colour paints

// How far a texel read back from an orientation map may decode from its centre's direction,
// in radians: a channel's error e (the format's, for channels in [0, 1]) moves the decoded
// vector by at most 2 sqrt(3) e; a layout that samples other points than the texels (exr-cube,
// latlong) is read by bilinear blends of its pixels, which miss the unit direction D by at most
// hx^2 / 8 max|D_xx| + hy^2 / 8 max|D_yy| (linear interpolation's error, per axis of the cell
// hx x hy): on a cube face D = (u, v, 1) / |(u, v, 1)| has |D_uu| <= 1 (at the centre) and
// h = 2 / (n - 1), so 1 / (n - 1)^2; in latitude-longitude |D_lat lat| = 1, |D_lon lon| =
// cos(lat) <= 1, hx = 2 pi / (W - 1), hy = pi / (H - 1). A vector within m of the unit D is within
// asin(m) of it in angle. Channels:
//   exr  half float:  2^-12 (half an ULP of 11 significant bits below 1)
//   hdr  RGBE:        2^-8  (an 8-bit mantissa on the largest channel's exponent, up to 1)
//   png  8-bit codes: 0.5 / 255 (rounded to the nearest code)
//   jpeg 8-bit DCT:   10 / 255. JPEG bounds no error; this is the suite's own writer's (quality
//                     95, no chroma subsampling) on its own smooth pictures: measured at most 8
//                     codes from the same picture written as PNG (faces of 8 to 256, every
//                     layout), allowed 10.
// A lookup through the face table adds the texel's own reach: a direction meets its NEAREST
// texel within half the texel's diagonal, sqrt(2) / n on the face plane, and no more in angle.
struct PicturePrecision {
  double channel = 0.0;  // a channel's error
  static PicturePrecision of(MapFormat f);
  double texelRadians(PictureLayout layout, int pictureWidth, int pictureHeight) const;
};

// One face's finding: which face's picture it holds and how it is turned (from its corners).
struct FaceFinding {
  Face shows = Face::PosX;
  std::string how;  // "as is", "mirrored left to right", "turned 180 degrees", ...
  double worstDegrees = 0.0;
};

struct MapCheck {
  int size = 0;
  double texelBoundDegrees = 0.0, lookupBoundDegrees = 0.0;
  size_t texels = 0, texelFails = 0;
  double worstTexelDegrees = 0.0;
  Texel worstTexel{};
  size_t lookups = 0, lookupFails = 0;
  double worstLookupDegrees = 0.0;
  glm::vec3 worstLookup{0.0f};
  std::array<FaceFinding, kFaceCount> faces{};
  bool pass() const { return texelFails == 0 && lookupFails == 0; }
  // One line: the verdict, the worst errors against their bounds, and each wrong face.
  std::string summary() const;
};

// Checks an orientation map read back: every texel, then `lookups` seeded directions (the face
// centres, edges and corners first) through the oracle's NEAREST texel.
MapCheck checkOrientation(const LoadedMap& map, size_t lookups = 20000);

}  // namespace envmap
