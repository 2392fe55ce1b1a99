// Depth comparison of a cube map (layer 2 for shadow lookups): samplerCubeShadow, Vulkan's
// compareEnable.
//
// GL 4.6 §8.23.1 (ES 3.2 §8.20.1) and Vulkan's "Depth Compare Operation": the texel's depth D_t
// is compared with the reference D_ref by the texture's compare function, the result 1.0 where
// it holds and 0.0 where not:
//   NEVER 0; LESS D_ref < D_t; EQUAL D_ref = D_t; LEQUAL D_ref <= D_t; GREATER D_ref > D_t;
//   NOTEQUAL D_ref != D_t; GEQUAL D_ref >= D_t; ALWAYS 1.
// "If the texture's internal format indicates a fixed-point depth texture, then D_t and D_ref
// are clamped to the range [0, 1]; otherwise no clamping is performed" (§8.23.1; Vulkan the
// same for unsigned normalized formats).
//
// NEAREST compares the texel the lookup fetches (cube.hpp's acceptance sets). LINEAR compares
// each texel of the 2 x 2 footprint (gather.hpp's quads); what then comes back is looser in the
// specs than LINEAR's blend of texels: GL 4.6 §8.23.1 says "the details of this are
// implementation-dependent, but r should be a value in the range [0, 1] which is proportional
// to the number of comparison passes or failures". So the spec tier takes any value between the
// footprint's smallest and largest comparison (where all four agree, that one exactly), and the
// strict tier the bilinear blend of the four comparisons by LINEAR's weights, as a sampler that
// filters the comparisons like texels computes it.
#pragma once

#include <cstdint>

#include <glm/vec3.hpp>

#include "envmap/cube.hpp"
#include "envmap/gather.hpp"
#include "envmap/linear.hpp"

namespace envmap {

// In the order both APIs number them (GL_NEVER + k, VkCompareOp k).
enum class CompareOp : uint8_t {
  Never,
  Less,
  Equal,
  LessOrEqual,
  Greater,
  NotEqual,
  GreaterOrEqual,
  Always
};
constexpr int kCompareOpCount = 8;

// Whether `op` holds for D_ref = ref and D_t = depth (exact real numbers).
bool comparePasses(CompareOp op, double ref, double depth);

// How exactly a depth format compares. A fixed-point depth is the whole number m standing for
// m / (2^bits - 1) (GL 4.6 §2.3.5.1, Vulkan's "Fixed-Point Data Conversions"); neither spec
// says at what precision the comparison is made, and an implementation may quantize the
// reference to the format first (Direct3D's sample_c does: "after srcReferenceValue is
// quantized to the precision of the texture format"). So a reference closer to D_t than one
// step of the format, 1 / (2^bits - 1), may compare either way; farther, it compares as exact
// arithmetic says. The ends are exact: 0 and 2^bits - 1 are 0.0 and 1.0 by the conversion, and
// a reference clamped to either is exactly it. A floating-point depth compares its float
// exactly.
struct DepthFormat {
  int fixedBits = 0;  // 16 for D16; 0: floating point (D32F)
  double step() const { return fixedBits ? 1.0 / double((1u << fixedBits) - 1) : 0.0; }
  // D_ref as the comparison sees it: clamped to [0, 1] for a fixed-point format.
  double reference(float ref) const;
};

// The results a comparison of texel depth `depth` (its exact value) with `ref` may give:
// bit 0 set where 0.0 may come back, bit 1 where 1.0 may. A denormal `ref` may also compare as
// zero: the shader that passes it on may flush it (GLSL 4.60 §4.7.1).
uint8_t compareResults(CompareOp op, float ref, double depth, const DepthFormat& f);

// What the cube holds: the depth of texel t, exactly, in layer `layer` of a cube map array
// (0 for a cube).
struct DepthValue {
  using Fn = double (*)(const Texel& t, int size, int layer);
  DepthValue(Fn fn, int layer = 0) : fn(fn), layer(layer) {}
  double operator()(const Texel& t, int size) const {
    const bool tabled = table && size == tableSize && unsigned(t.i) < unsigned(size) &&
                        unsigned(t.j) < unsigned(size);
    return tabled ? table[(int(t.face) * size + t.j) * size + t.i] : fn(t, size, layer);
  }
  // The same depths, fn's own values, read from a table of the layer's 6 size^2 texels made
  // once a thread (the judges ask for millions a case; fn may divide).
  DepthValue tabulated(int size) const;
  Fn fn;
  int layer;
  const double* table = nullptr;
  int tableSize = 0;
};

// The results a NEAREST comparison may give under one lookup tier: compareResults over every
// texel the lookup may fetch. Nothing (0) for an undefined direction.
uint8_t acceptCompareNearest(const glm::vec3& r, float ref, int size, CompareOp op,
                             const DepthFormat& f, DepthValue depth, const LookupPrecision& p);

// The interval a LINEAR comparison may return under one LINEAR tier (the strict tier's
// bilinear blend; the spec tier's range of the footprint's comparisons), over every footprint
// and weight the tier allows.
struct CompareInterval {
  bool defined = false;
  double lo = 0.0, hi = 0.0;
};
// textureGather with a reference (GL 4.6 §8.14.2's textureGather of a shadow sampler, Vulkan's
// OpImageDrefGather): each tap of the footprint q (gather.hpp) its own texel's comparison,
// 1.0 or 0.0. Whether `got` (the four taps, gather's order) is q read so: each real tap a result
// compareResults allows; the missing corner tap the average of the three real ones' (strict)
// or between them (spec), as gather's corner rule. `exact`: each tap as exact arithmetic
// compares it (the missing one the average).
bool readsCompareGather(const GatherQuad& q, const float got[4], float ref, int size, CompareOp op,
                        const DepthFormat& f, DepthValue depth, bool strict, bool exact = false);

// The blend of the exact footprint and weights, each comparison as exact arithmetic gives it
// (a defined direction).
double exactCompareLinear(const glm::vec3& r, float ref, int size, bool seamless, CompareOp op,
                          const DepthFormat& f, DepthValue depth);
CompareInterval acceptCompareLinear(const glm::vec3& r, float ref, int size, bool seamless,
                                    CompareOp op, const DepthFormat& f, DepthValue depth,
                                    const LinearPrecision& p, bool strict);

// exactCompareLinear's value and acceptCompareLinear's intervals of both tiers (strict's blend,
// spec's range) at once: where the direction lies clearly on one face and both tiers'
// footprints in one quad of it, from that quad's taps compared once (the same arithmetic, so
// the same numbers); elsewhere by the three functions. Not defined for an undefined direction.
struct CompareLinearTiers {
  bool defined = false;
  double exact = 0.0;
  CompareInterval strict, spec;
};
CompareLinearTiers compareLinearTiers(const glm::vec3& r, float ref, int size, bool seamless,
                                      CompareOp op, const DepthFormat& f, DepthValue depth,
                                      const Tiers<LinearPrecision>& tiers);

}  // namespace envmap
