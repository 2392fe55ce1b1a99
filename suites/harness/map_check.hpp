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

// The labelled map: each face carries its name ("+X" .. "-Z") in a 5 x 7 pixel font, centred
// and half the face wide, upright where the face's picture has texel row j = 0 on top (faces,
// the crosses). The label's pixels are painted in the opposite direction's colour, so a person
// sees which face is which and which way is up, and a labelled texel still tells a direction,
// -d, checked like the others. The font's pixels are squares of the face's (s, t) plane, so the
// label is a function of the direction and lands the same in every layout.
glm::vec3 labelledOrientationColour(const glm::dvec3& d);
bool inFaceLabel(const glm::dvec3& d);  // whether d is one of a label's pixels
// Whether `map make` labels an orientation map (and `map check` expects the labels) in `format`
// with faces of n pixels (latlong: its height): not in JPEG, whose 8 x 8 blocks ring at a
// label's sharp edges far past the channel error it is held to (PicturePrecision), and not on
// faces under kLabelledFace pixels, where a label is unreadable and a resampled layout's blend
// reaches across most of the face.
constexpr int kLabelledFace = 32;
bool orientationLabelled(MapFormat format, int n);
MapPaint orientationPaint(MapFormat format, int n);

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
// A layout that resamples (exr-cube, latlong) blends a texel from the pixels around it, and
// where those straddle a label's edge the blend of d's and -d's colours tells neither: a texel
// (or a lookup's texel) whose centre lies within labelReach texels of a label's edge, along s
// or t, is not judged (counted apart). A bilinear blend reads pixels within one pixel's spacing
// of the point: exr-cube's are 2 / (W - 1) apart on the face's [-1, 1], n / 2 texels a unit;
// latlong's pi / (H - 1) radians in latitude and 2 pi / (W - 1) in longitude, and within the
// label box (|sc|, |tc| <= 1/2) a radian is at most 1.5 n / 2 texels (d sc / d angle <=
// 1 + sc^2 + tc^2). Reach is that, plus 1/16 texel. The layouts that hold the texels resample
// nothing: their reach is 0 (a centre on a label pixel's edge aside). A label's strokes are one
// font pixel (n / 22 texels) wide, so a resampled label is judged only where that exceeds
// twice the reach (exr-cube from about 46 texels a face, latlong from about 54).
struct PicturePrecision {
  double channel = 0.0;  // a channel's error
  static PicturePrecision of(MapFormat f);
  double texelRadians(PictureLayout layout, int pictureWidth, int pictureHeight) const;
  static double labelReach(PictureLayout layout, int faceSize, int pictureWidth, int pictureHeight);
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
  size_t labelTexels = 0, labelEdges = 0;  // texels judged as a label's; not judged, at its edge
  size_t lookupLabelEdges = 0;             // lookups not judged: their texel at a label's edge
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
