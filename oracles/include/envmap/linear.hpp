// LINEAR filtering of a cube map (layer 2 of the oracle for filtered lookups).
//
// Vulkan "Texel Filtering" / GL 4.6 §8.14.2: u = s * size - 1/2, i0 = floor(u), alpha = frac(u)
// (likewise v, j0, beta), and the result is the bilinear blend of texels (i0, j0) .. (i0+1, j0+1).
// A texel outside the face is clamped to the edge (CLAMP_TO_EDGE), unless the cube is seamless
// (Vulkan always, without VK_EXT_non_seamless_cube_map; GL with GL_TEXTURE_CUBE_MAP_SEAMLESS):
// then it is the neighbouring face's texel across that edge, and at a corner, where the fourth
// texel does not exist, the recommended value is the average of the three real ones. The spec
// requires less: where the three are equal, the result must equal them.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "envmap/cube.hpp"
#include "envmap/float_bits.hpp"
#include "envmap/verdict.hpp"
#include "envmap/wrap.hpp"

namespace envmap {

// What the cube map holds: the value of texel (face, i, j) of a size x size face.
using TexelValue = glm::dvec4 (*)(const Texel& t, int size);
glm::dvec4 texelIdValue(const Texel& t, int size);  // (face, i, j, 1): the lookup probe's cube
// (sign x, sign y, sign z, 1) of the cube corner nearest to the texel: on a 2 x 2 face every
// texel touches one corner, and the three texels around each corner hold the same value.
glm::dvec4 cornerIdValue(const Texel& t, int size);

// The texel across face f's edge from (i, j), where exactly one of i, j is outside
// [0, size): its centre, on f's plane extended past the edge, projected back onto the cube
// (the inverse of Table 8.19). Nothing at a corner or inside the face.
std::optional<Texel> adjacentTexel(Face f, int i, int j, int size);

// The four texels of the quad at (i0, j0) of a face, as a LINEAR lookup reads them: (i0, j0),
// (i0+1, j0), (i0, j0+1), (i0+1, j0+1); at a seamless corner t[missing] (else missing = -1) is
// the texel that does not exist, here the average of the other three (the spec lets it lie
// anywhere between them).
struct QuadTexels {
  std::array<glm::dvec4, 4> t;
  int missing = -1;
  bool uniform = false;  // all four hold one value
};

// Every quad (i0, j0 in [-1, size - 1], where a lookup's own face puts them) of a cube's faces,
// as acceptLinear reads them, for faces of at most kMaxSize texels: built once per thread for
// the last few cubes asked for, and kept alive by each table handed out.
class QuadTable {
 public:
  static constexpr int kMaxSize = 64;
  // Whether quad (i0, j0) of a face of `size` texels is in a table.
  static bool holds(int size, int i0, int j0) {
    return i0 >= -1 && j0 >= -1 && i0 < size && j0 < size;
  }
  static size_t index(int size, Face f, int i0, int j0) {
    const size_t n = size_t(size) + 1;
    return (size_t(f) * n + size_t(j0 + 1)) * n + size_t(i0 + 1);
  }
  QuadTable(int size, std::shared_ptr<const std::vector<QuadTexels>> quads)
      : size_(size), quads_(std::move(quads)) {}
  bool holds(int i0, int j0) const { return holds(size_, i0, j0); }
  const QuadTexels& at(Face f, int i0, int j0) const { return (*quads_)[index(size_, f, i0, j0)]; }
  const QuadTexels* quads() const { return quads_->data(); }  // in index() order

 private:
  int size_;
  std::shared_ptr<const std::vector<QuadTexels>> quads_;
};
// Nothing for faces larger than QuadTable::kMaxSize. Without seamless filtering the taps go
// through `wrap` within the face.
std::optional<QuadTable> quadTable(int size, bool seamless, TexelValue value,
                                   Wrap wrap = Wrap::ClampToEdge);

// How far a conformant LINEAR lookup may be from the exact bilinear blend.
//   strict: coordinates as LookupPrecision::strict; weights snapped to `bits` sub-texel bits,
//           rounded to nearest; the missing corner texel is the average of the three;
//           the blend's own arithmetic within 4 ULPs of the largest texel value.
//   spec:   coordinates as LookupPrecision::spec; weights snapped to `bits`, either way; the
//           missing corner texel anywhere between the three; 16 ULPs of arithmetic.
// Vulkan reports subTexelPrecisionBits; GL reports nothing, so there the strict tier assumes
// 8 (what Mesa's sampler reports through Vulkan) and the spec tier Vulkan's minimum, 4.
struct LinearPrecision {
  double coordError;   // |ds|, |dt| on the face
  double weightError;  // |d alpha|, |d beta| from snapping the weights
  double faceTie;
  double valueUlps;
  bool cornerAverage;  // true: the missing corner texel is the average; false: between the three
  // Beyond the blend's float32 arithmetic, each component's absolute error: a texel format's
  // own resolution where the cube is not RGBA32F (the harness's FormatFilterPrecision); 0 here.
  glm::dvec4 valueError{0.0};

  static LinearPrecision strict(int subTexelBits = 8);
  static LinearPrecision spec(int subTexelBits = 4);
};

// Every quad (i0, j0) a footprint can take: on each face within faceTie (relative) of the
// direction's major axis, the quads whose corner lies within e texels of (u, v) = (s, t) size -
// 1/2; fn(face, u, v, i0, j0) for each.
template <typename Fn>
void forEachReachableQuad(const glm::vec3& r, int size, double e, double faceTie, Fn&& fn) {
  const double ma =
      std::max({std::fabs(double(r.x)), std::fabs(double(r.y)), std::fabs(double(r.z))});
  for (int axis = 0; axis < 3; ++axis) {
    const float c = axis == 0 ? r.x : axis == 1 ? r.y : r.z;
    if (std::fabs(double(c)) < ma * (1.0 - faceTie)) continue;
    const Face f = faceOn(axis, std::signbit(c));
    const FaceCoord st = faceCoord(r, f);
    const double u = st.s * size - 0.5, v = st.t * size - 0.5;
    for (int i0 = floorToInt(u - e); i0 <= floorToInt(u + e); ++i0)
      for (int j0 = floorToInt(v - e); j0 <= floorToInt(v + e); ++j0) fn(f, u, v, i0, j0);
  }
}

// Where a defined direction lands on the face it selects, when no other face lies within
// either tier's tie (so forEachReachableQuad visits that face alone): texel coordinates (u, v)
// less the half texel, and their quad (i0, j0). Nothing elsewhere.
struct OnFace {
  Face f;
  double u, v;
  int i0, j0;
};
std::optional<OnFace> onClearFace(const glm::vec3& r, int size,
                                  const Tiers<LinearPrecision>& tiers);
// Whether quad (i0, j0) lies inside a face of `size` texels: all four taps on the face.
inline bool innerQuad(int size, int i0, int j0) {
  return i0 >= 0 && j0 >= 0 && i0 + 1 < size && j0 + 1 < size;
}
// Whether the footprint (u, v) +- e lies in quad (i0, j0), as forEachReachableQuad's loops
// bound it.
bool withinQuad(double u, double v, double e, int i0, int j0);

struct LinearAcceptance {
  bool defined = false;
  glm::dvec4 exact{0.0};        // the exact blend on the selected face
  glm::dvec4 lo{0.0}, hi{0.0};  // every conformant result lies in [lo, hi] per component
};
// Without seamless filtering, the taps' indices go through `wrap` within the face (wrap.hpp;
// a seamless cube ignores it).
LinearAcceptance acceptLinear(const glm::vec3& r, int size, bool seamless, TexelValue value,
                              const LinearPrecision& p, Wrap wrap = Wrap::ClampToEdge);

// Both tiers' acceptances: what a verdict on this lookup is decided on, and what a failure's
// evidence shows (the spec tier's only where the strict tier's is defined).
struct LinearAnswer {
  LinearAcceptance strict, spec;
};
LinearAnswer answerLinear(const glm::vec3& r, int size, bool seamless, TexelValue value,
                          const Tiers<LinearPrecision>& tiers = {}, Wrap wrap = Wrap::ClampToEdge);

struct LinearVerdict {
  Verdict verdict;
  double boundUnits;  // the largest |got - exact| / spec half-width over the components
  double texelError;  // the largest |got - exact| over the i and j channels: texels, for ids
};
LinearVerdict judgeLinear(const glm::vec3& r, int size, bool seamless, TexelValue value,
                          const glm::vec4& got, const Tiers<LinearPrecision>& tiers = {},
                          Wrap wrap = Wrap::ClampToEdge);

// judgeLinear's verdict for the texel-id cube (texelIdValue), computed directly where the
// direction lies clearly on one face (no other within either tier's tie) and every tier's
// footprint inside one inner quad of it: the same boxes, so the same verdict, bound units and
// texel error. Seamless or not makes no difference there. Nothing elsewhere.
std::optional<LinearVerdict> quickJudgeLinear(const glm::vec3& r, int size, const glm::vec4& got,
                                              const Tiers<LinearPrecision>& tiers = {});

// acceptLinear's exact blend and boxes of both tiers where the direction lies clearly on one
// face and every tier's footprint inside one quad of it (an outer one too, seamless or not),
// computed once from that quad; nothing elsewhere. [0] strict, [1] spec.
struct LinearBoxes {
  glm::dvec4 exact{0.0};
  glm::dvec4 lo[2], hi[2];
};
std::optional<LinearBoxes> quickAcceptLinear(const glm::vec3& r, int size, bool seamless,
                                             TexelValue value,
                                             const Tiers<LinearPrecision>& tiers = {});
// The same boxes for the texel-id cube (texelIdValue) where the footprints lie in one inner
// quad (quickJudgeLinear's), in closed form: no quad is built.
std::optional<LinearBoxes> innerQuadBoxes(const glm::vec3& r, int size,
                                          const Tiers<LinearPrecision>& tiers = {});
// judgeLinear's verdict for any cube where the direction lies clearly on one face and every
// tier's footprint inside one quad of it (an outer one too, seamless or not): the boxes
// acceptLinear builds from that quad, computed once for both tiers. Nothing elsewhere.
std::optional<LinearVerdict> quickJudgeQuad(const glm::vec3& r, int size, bool seamless,
                                            TexelValue value, const glm::vec4& got,
                                            const Tiers<LinearPrecision>& tiers = {});

// judgeLinear's verdict where every quad its footprints touch, on every face within the tie,
// holds one value in all four texels (the corner cube, linear-corners, away from its faces'
// centres): every blend is that value, so the boxes are the value widened by each tier's
// slack. The same verdict, bound units and texel error; nothing elsewhere.
std::optional<LinearVerdict> quickJudgeUniform(const glm::vec3& r, int size, bool seamless,
                                               TexelValue value, const glm::vec4& got,
                                               const Tiers<LinearPrecision>& tiers = {});

}  // namespace envmap
