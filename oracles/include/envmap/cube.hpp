// Cube-map face selection and texel lookup: the exact reference (layer 1) and what a conformant
// sampler may return (layer 2).
//
// Face table: OpenGL 4.6 §8.13 Table 8.19 = Vulkan "Cube Map Face Selection and Transformations":
//
//   major axis  face (layer)  sc    tc        s = 1/2 (sc/|ma| + 1)
//   +rx         +X (0)        -rz   -ry       t = 1/2 (tc/|ma| + 1)
//   -rx         -X (1)        +rz   -ry
//   +ry         +Y (2)        +rx   +rz       NEAREST: i = floor(s * size), clamped to the edge;
//   -ry         -Y (3)        +rx   -rz       row j = 0 is the first row uploaded.
//   +rz         +Z (4)        +rx   -ry
//   -rz         -Z (5)        -rx   -ry
//
// Ties between major axes: GL lets the implementation pick any deterministic rule; Vulkan
// recommends z over y and x, then y over x. The reference uses the Vulkan rule and the sign
// *bit* picks + or - (rz = -0.0 selects -Z); the acceptance set holds every tied face.
#pragma once

#include <cmath>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <glm/vec3.hpp>

#include "envmap/verdict.hpp"

namespace envmap {

enum class Face : uint8_t { PosX, NegX, PosY, NegY, PosZ, NegZ };  // value = array layer
constexpr int kFaceCount = 6;

std::string_view faceName(Face f);  // "+X" ... "-Z"
std::optional<Face> faceFromName(std::string_view name);
// The face on `axis` (0 = x, 1 = y, 2 = z) for a component with sign bit `negative`.
constexpr Face faceOn(int axis, bool negative) {
  return Face(2 * axis + (negative ? 1 : 0));
}
constexpr int axisOf(Face f) {
  return int(f) / 2;
}

// A set of faces, one bit per layer.
struct FaceSet {
  uint8_t bits = 0;
  void add(Face f) { bits |= uint8_t(1u << int(f)); }
  bool has(Face f) const { return (bits >> int(f)) & 1u; }
  int size() const { return __builtin_popcount(bits); }
  std::string str() const;  // "+X|-Z", in layer order
};

// True when the spec defines a lookup of r: every component finite and the major axis at
// least FLT_MIN (a GPU may flush denormals, so an all-denormal direction can become zero).
bool isDefinedDirection(const glm::vec3& r);
double majorMagnitude(const glm::vec3& r);  // max(|rx|, |ry|, |rz|), in double

Face selectFace(const glm::vec3& r);    // Vulkan's recommended tie rule, sign bit picks +-
FaceSet tiedFaces(const glm::vec3& r);  // every face whose |axis component| equals the major

struct FaceCoord {
  double s, t;
};
// s, t of r projected on face f (Table 8.19), in double from the float32 components. For a
// face other than r's major one the values can leave [0, 1].
FaceCoord faceCoord(const glm::vec3& r, Face f);

// Table 8.19's row of face f: sc = sSign r[sAxis], tc = tSign r[tAxis], and on the face
// |rc| = rSign r[axisOf(f)].
struct FaceAxes {
  int sAxis, sSign, tAxis, tSign, rSign;
};
FaceAxes faceAxes(Face f);

// Table 8.19 backwards: the direction whose projection on face f is (sc, tc) with |ma| = 1.
glm::dvec3 directionOnFace(Face f, double sc, double tc);

struct Texel {
  Face face;
  int i, j;
  bool operator==(const Texel&) const = default;
};
int nearestIndex(double s, int size);     // floor(s * size), clamped to [0, size - 1]
double distanceToTexel(double u, int k);  // from u to the footprint [k, k + 1] of texel k

// The NEAREST index floor(s * size) for s = (sc / ma + 1) / 2 (Table 8.19, ma = |major| > 0),
// exact for the float32 sc and ma, clamped to [0, size - 1]. Double arithmetic rounds s; where
// that could move s * size across a whole number k, the sign of sc * size + ma * (size - 2k)
// decides (both products are exact in double, and a sum's rounding keeps its sign): a
// denormal sc just below 0 lands below the middle boundary, as exact arithmetic says.
// exactTexelFloor is the same floor before the clamp, within [-1, size + 1] (size itself where
// sc = ma: the index a wrap mode maps, wrap.hpp).
inline int exactTexelFloor(float sc, float ma, int size) {
  double u = 0.5 * (double(sc) / double(ma) + 1.0) * size;
  u = u > -1.0 ? (u < size + 1.0 ? u : size + 1.0) : -1.0;  // NaN too: a defined int below
  int i = int(u);
  i -= double(i) > u;                                   // floor, for u > -1
  const double k = double(i) + (u - double(i) >= 0.5);  // the nearest whole number
  if (std::fabs(u - k) < 0x1p-30)
    i = int(k) - (double(sc) * size + double(ma) * (size - 2.0 * k) < 0.0);
  return i;
}
inline int exactTexelIndex(float sc, float ma, int size) {
  const int i = exactTexelFloor(sc, ma, size);
  return i < 0 ? 0 : i > size - 1 ? size - 1 : i;
}
Texel nearestTexel(const glm::vec3& r, int size);  // the exact reference texel

// fn(t, size, param) for every texel t of the six size x size faces, at
// [(face * size + j) * size + i]: a table made once a thread and kept while it judges (the
// last few made), for the judges that read millions of texels a case.
using TexelFn = double (*)(const Texel& t, int size, int param);
const double* texelTable(TexelFn fn, int size, int param);
// The direction through texel t's centre (Table 8.19 backwards), not normalized.
glm::dvec3 texelCentreDirection(const Texel& t, int size);

// How far a conformant sampler's face coordinate may be from the exact one. Neither GL 4.6 §8.13
// nor Vulkan states a float precision for the cube coordinate arithmetic, so the tiers follow
// dEQP's LookupPrecision convention (coordinate bits, sub-texel bits, face tie tolerance):
//   strict: |ds|, |dt| <= 2^-22 (a few float32 ULPs: s = sc*(0.5/|ma|) + 0.5 rounded in float
//           is within 2^-23), no sub-texel snapping, faces only where the axes tie exactly;
//   spec:   |ds|, |dt| <= 2^-20, plus Vulkan's texel-space snapping to subTexelPrecisionBits
//           (at least 4, the spec's minimum), faces whose axes tie within 2^-20.
struct LookupPrecision {
  double coordError;  // absolute error of s and t on the face, where s, t are in [0, 1]
  double texelSnap;   // extra error in texels from sub-texel snapping (2^-subTexelPrecisionBits)
  double faceTie;     // relative: a face whose |axis| >= (1 - faceTie) |ma| may be selected

  static LookupPrecision strict();
  static LookupPrecision spec(int subTexelPrecisionBits = 4);
  double texelError(int size) const { return coordError * size + texelSnap; }
};

// Texels i0..i1, j0..j1 (inclusive) of one face.
struct TexelRange {
  Face face;
  int i0, i1, j0, j1;
  bool contains(const Texel& t) const {
    return t.face == face && t.i >= i0 && t.i <= i1 && t.j >= j0 && t.j <= j1;
  }
};

// Every (face, texel) a conformant NEAREST lookup of r may return under one precision tier:
// each face tied within precision, and on it each texel whose footprint meets the coordinate's
// error interval [u - E, u + E], E = texelError(size). clampToFace false: the indices
// floor(u - E) .. floor(u + E) kept within [-1, size] instead of [0, size - 1], for a wrap mode
// within the face to map (wrap.hpp).
struct LookupAcceptance {
  bool defined = false;  // false: the spec leaves this lookup undefined
  Texel reference{};
  FaceSet faces;
  std::array<TexelRange, 3> ranges{};  // one per face in `faces` (at most 3, at a corner)
  int rangeCount = 0;
  bool contains(const Texel& t) const;
};
LookupAcceptance acceptLookup(const glm::vec3& r, int size, const LookupPrecision& p,
                              bool clampToFace = true);

// Both tiers' acceptance sets of one lookup: what a verdict on it was decided on.
struct LookupAnswer {
  LookupAcceptance strict, spec;
};
LookupAnswer answerLookup(const glm::vec3& r, int size, const Tiers<LookupPrecision>& tiers = {});

struct LookupVerdict {
  Verdict verdict;
  // Texels from the exact coordinate to the returned texel's footprint on its face (0 when the
  // coordinate lies inside it): how close to a boundary the driver chose the other texel.
  double texelDistance;
  // The larger of texelDistance / E and the face tie gap / faceTie, both of the spec tier:
  // <= 1 is within what the spec allows.
  double boundUnits;
  // The acceptance sets the verdict was decided on, for the diagnosis and the evidence to read;
  // none (defined false) where the reference texel itself settled it or r is undefined.
  LookupAnswer answer{};
};
LookupVerdict judgeLookup(const glm::vec3& r, int size, const Texel& got,
                          const Tiers<LookupPrecision>& tiers = {});

}  // namespace envmap
