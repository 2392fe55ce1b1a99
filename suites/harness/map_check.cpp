#include "map_check.hpp"

#include <cmath>

#include <algorithm>
#include <numbers>
#include <optional>

#include <fmt/format.h>
#include <glm/geometric.hpp>

#include "generators.hpp"

namespace envmap {
namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

double angleBetween(const glm::dvec3& a, const glm::dvec3& b) {
  const double la = glm::length(a), lb = glm::length(b);
  if (!(la > 0.0) || !(lb > 0.0)) return std::numbers::pi;
  // atan2 of |a x b| and a . b: accurate at small angles, where acos is not.
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// The square's eight symmetries, as where stored texel (i, j) came from in the face's own
// picture: stored(i, j) = original(from(i, j)).
struct Symmetry {
  const char* name;
  bool swap, flipI, flipJ;  // (i, j) -> swap ? (j, i) : (i, j), then each flipped
};
constexpr std::array<Symmetry, 8> kSymmetries = {
    {{"as is", false, false, false},
     {"mirrored left to right", false, true, false},
     {"mirrored top to bottom", false, false, true},
     {"turned 180 degrees", false, true, true},
     {"transposed", true, false, false},
     {"turned 90 degrees clockwise", true, false, true},
     {"turned 90 degrees counter-clockwise", true, true, false},
     {"transposed across the other diagonal", true, true, true}}};
Texel from(const Symmetry& s, Face f, int i, int j, int n) {
  int a = s.swap ? j : i, b = s.swap ? i : j;
  if (s.flipI) a = n - 1 - a;
  if (s.flipJ) b = n - 1 - b;
  return {f, a, b};
}

// Which face's picture face f holds, and how it is turned: the (face, symmetry) whose corner
// directions its decoded corners are nearest to.
FaceFinding findFace(const CubePicture& cube, Face f) {
  const int n = cube.size;
  const std::array<std::array<int, 2>, 4> corners = {
      {{0, 0}, {n - 1, 0}, {0, n - 1}, {n - 1, n - 1}}};
  FaceFinding best;
  double bestError = 1e9;
  for (int g = 0; g < kFaceCount; ++g)
    for (const Symmetry& s : kSymmetries) {
      double worst = 0.0;
      for (const auto& c : corners) {
        const glm::dvec3 got = orientationDirection(cube.at({f, c[0], c[1]}));
        worst = std::max(
            worst, angleBetween(got, texelCentreDirection(from(s, Face(g), c[0], c[1], n), n)));
      }
      if (worst < bestError) bestError = worst, best.shows = Face(g), best.how = s.name;
    }
  return best;
}

// The directions the lookups start with: each face's centre, its edges' midpoints and its
// corners, nudged onto the face (the texels there are the ones a misplaced layout moves).
std::vector<glm::vec3> landmarkDirections() {
  std::vector<glm::vec3> out;
  const double in = 1.0 - 1e-6;
  for (int f = 0; f < kFaceCount; ++f)
    for (double sc : {-in, 0.0, in})
      for (double tc : {-in, 0.0, in}) out.push_back(glm::vec3(directionOnFace(Face(f), sc, tc)));
  return out;
}

// The labels' font: 5 x 7 pixels a glyph, rows from the top, bit 4 the leftmost pixel.
using Glyph = std::array<uint8_t, 7>;
constexpr Glyph kPlus = {0b00000, 0b00100, 0b00100, 0b11111, 0b00100, 0b00100, 0b00000};
constexpr Glyph kMinus = {0b00000, 0b00000, 0b00000, 0b11111, 0b00000, 0b00000, 0b00000};
constexpr std::array<Glyph, 3> kAxes = {{
    {0b10001, 0b10001, 0b01010, 0b00100, 0b01010, 0b10001, 0b10001},  // X
    {0b10001, 0b10001, 0b01010, 0b00100, 0b00100, 0b00100, 0b00100},  // Y
    {0b11111, 0b00001, 0b00010, 0b00100, 0b01000, 0b10000, 0b11111},  // Z
}};
// The label "+X" .. "-Z": two glyphs and a pixel between, 11 x 7 cells of kCell face units
// from (kLeft, kTop), s to the right and t down.
constexpr int kLabelW = 11, kLabelH = 7;
constexpr double kCell = 0.5 / kLabelW, kLeft = 0.25, kTop = 0.5 - 0.5 * kLabelH * kCell;

bool labelCell(Face f, int cx, int cy) {
  if (cx < 0 || cy < 0 || cx >= kLabelW || cy >= kLabelH || cx == 5) return false;
  const Glyph& g = cx < 5 ? (int(f) % 2 ? kMinus : kPlus) : kAxes[int(f) / 2];
  return (g[cy] >> (4 - (cx < 5 ? cx : cx - 6))) & 1;
}
int cellOf(double x, double origin) {
  return int(std::floor((x - origin) / kCell));
}

// Whether a label's edge passes within r face units of (s, t) on face f: the cells the square
// (s, t) +- r touches are not all alike.
bool nearLabelEdge(Face f, double s, double t, double r) {
  const bool here = labelCell(f, cellOf(s, kLeft), cellOf(t, kTop));
  for (int cy = cellOf(t - r, kTop); cy <= cellOf(t + r, kTop); ++cy)
    for (int cx = cellOf(s - r, kLeft); cx <= cellOf(s + r, kLeft); ++cx)
      if (labelCell(f, cx, cy) != here) return true;
  return false;
}

// What texel t must tell: whether it is a label's pixel (then its direction's opposite), or
// nothing where a label's edge is within `reach` texels.
struct Expected {
  bool label;
};
std::optional<Expected> expectedAt(const Texel& t, int n, bool labels, double reach) {
  if (!labels) return Expected{false};
  // A centre on a cell's edge may be painted either way: at least 2^-20 of a face apart.
  if (nearLabelEdge(t.face, (t.i + 0.5) / n, (t.j + 0.5) / n, std::max(reach / n, 0x1p-20)))
    return std::nullopt;
  return Expected{inFaceLabel(texelCentreDirection(t, n))};
}

}  // namespace

bool inFaceLabel(const glm::dvec3& d) {
  const glm::vec3 r(d);
  if (!isDefinedDirection(r)) return false;
  const Face f = selectFace(r);
  const FaceCoord st = faceCoord(r, f);
  return labelCell(f, cellOf(st.s, kLeft), cellOf(st.t, kTop));
}

glm::vec3 orientationColour(const glm::dvec3& d) {
  return glm::vec3(0.5 * (glm::normalize(d) + 1.0));
}

glm::vec3 labelledOrientationColour(const glm::dvec3& d) {
  return orientationColour(inFaceLabel(d) ? -d : d);
}

bool orientationLabelled(MapFormat format, int n) {
  return format != MapFormat::Jpeg && n >= kLabelledFace;
}

MapPaint orientationPaint(MapFormat format, int n) {
  return orientationLabelled(format, n) ? labelledOrientationColour : orientationColour;
}

glm::dvec3 orientationDirection(const glm::vec4& colour) {
  return 2.0 * glm::dvec3(colour) - 1.0;
}

PicturePrecision PicturePrecision::of(MapFormat f) {
  switch (f) {
    case MapFormat::Exr:
      return {0x1p-12};
    case MapFormat::Hdr:
      return {0x1p-8};
    case MapFormat::Png:
      return {0.5 / 255.0};
    case MapFormat::Jpeg:
      return {10.0 / 255.0};
  }
  return {};
}

double PicturePrecision::texelRadians(PictureLayout layout, int w, int h) const {
  const double pi = std::numbers::pi;
  double m = 2.0 * std::sqrt(3.0) * channel;
  if (layout == PictureLayout::ExrCube) m += w > 1 ? 1.0 / ((w - 1.0) * (w - 1.0)) : 2.0;
  if (layout == PictureLayout::LatLong) {
    const double hx = w > 1 ? 2.0 * pi / (w - 1) : 4.0, hy = h > 1 ? pi / (h - 1) : 4.0;
    m += (hx * hx + hy * hy) / 8.0;
  }
  return m < 1.0 ? std::asin(m) : pi;
}

double PicturePrecision::labelReach(PictureLayout layout, int n, int w, int h) {
  const double pi = std::numbers::pi;
  if (layout == PictureLayout::ExrCube)  // 2 / (w - 1) of the face's [-1, 1], n / 2 texels
    return (w > 1 ? 2.0 / (w - 1.0) : 2.0) * n / 2.0 + 1.0 / 16.0;
  if (layout == PictureLayout::LatLong)  // radians, at most 1.5 n / 2 texels each
    return std::max(h > 1 ? pi / (h - 1.0) : pi, w > 1 ? 2.0 * pi / (w - 1.0) : 2.0 * pi) * 1.5 *
               n / 2.0 +
           1.0 / 16.0;
  return 0.0;
}

std::string MapCheck::summary() const {
  std::string s = fmt::format(
      "{}: faces of {}, {} of {} texels off (worst {:.3f} deg at {} ({}, {}), bound {:.3f}), "
      "{} of {} lookups off (worst {:.3f} deg at ({:g}, {:g}, {:g}), bound {:.3f}); {} label "
      "texels judged, {} texels and {} lookups at a label's edge not",
      pass() ? "PASS" : "FAIL", size, texelFails, texels, worstTexelDegrees,
      faceName(worstTexel.face), worstTexel.i, worstTexel.j, texelBoundDegrees, lookupFails,
      lookups, worstLookupDegrees, worstLookup.x, worstLookup.y, worstLookup.z, lookupBoundDegrees,
      labelTexels, labelEdges, lookupLabelEdges);
  for (int f = 0; f < kFaceCount; ++f) {
    const FaceFinding& x = faces[f];
    if (x.shows == Face(f) && x.how == kSymmetries[0].name) continue;
    s += fmt::format("; {} holds {}", faceName(Face(f)),
                     x.shows == Face(f) ? std::string("its own picture")
                                        : fmt::format("{}'s picture", faceName(x.shows)));
    if (x.how != kSymmetries[0].name) s += ", " + x.how;
  }
  return s;
}

MapCheck checkOrientation(const LoadedMap& map, size_t lookups) {
  const CubePicture& cube = map.cube;
  const int n = cube.size;
  MapCheck c;
  c.size = n;
  const double texelBound = PicturePrecision::of(map.format)
                                .texelRadians(map.layout, map.pictureWidth, map.pictureHeight);
  const double lookupBound = texelBound + std::sqrt(2.0) / n;
  c.texelBoundDegrees = texelBound * kDegrees, c.lookupBoundDegrees = lookupBound * kDegrees;
  const bool labels = orientationLabelled(
      map.format, layoutFaceSize(map.layout, map.pictureWidth, map.pictureHeight).value_or(0));
  const double reach =
      PicturePrecision::labelReach(map.layout, n, map.pictureWidth, map.pictureHeight);
  for (int f = 0; f < kFaceCount; ++f) {
    double faceWorst = 0.0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Texel t{Face(f), i, j};
        const std::optional<Expected> want = expectedAt(t, n, labels, reach);
        if (!want) {
          ++c.labelEdges;
          continue;
        }
        c.labelTexels += want->label;
        const glm::dvec3 centre = texelCentreDirection(t, n);
        const double a =
            angleBetween(orientationDirection(cube.at(t)), want->label ? -centre : centre);
        ++c.texels;
        if (!(a <= texelBound)) ++c.texelFails;
        if (!(a <= c.worstTexelDegrees / kDegrees))
          c.worstTexelDegrees = a * kDegrees, c.worstTexel = t;
        faceWorst = std::max(faceWorst, a);
      }
    c.faces[f] = findFace(cube, Face(f));
    c.faces[f].worstDegrees = faceWorst * kDegrees;
  }
  std::vector<glm::vec3> dirs = landmarkDirections();
  const size_t random = lookups > dirs.size() ? lookups - dirs.size() : 0;
  for (const glm::vec4& v : randomInputs(ProbeKind::Lookup, random, 0x6d6170u))
    dirs.emplace_back(v);
  for (const glm::vec3& r : dirs) {
    const Texel t = nearestTexel(r, n);
    const std::optional<Expected> want = expectedAt(t, n, labels, reach);
    if (!want) {  // at a label's edge
      ++c.lookupLabelEdges;
      continue;
    }
    const glm::dvec3 d(r);
    const double a = angleBetween(orientationDirection(cube.at(t)), want->label ? -d : d);
    ++c.lookups;
    if (!(a <= lookupBound)) ++c.lookupFails;
    if (!(a <= c.worstLookupDegrees / kDegrees))
      c.worstLookupDegrees = a * kDegrees, c.worstLookup = r;
  }
  return c;
}

}  // namespace envmap
