// Level of detail and level selection of a mipmapped cube map (layer 2 for mipmapped lookups).
//
// Vulkan "Scale Factor Operation, LOD Operation and Image Level(s) Selection" (GL 4.6 §8.14.1
// and §8.14.3 say the same for what is used here):
//   derivatives:  with an explicit LOD (textureLod) none: lambda_base = lod. Else the cube's
//                 derivative transformation ("Cube Map Derivative Transformation"; GL 4.6
//                 §8.13.1): ds/dx = 1/2 (|rc| dsc/dx - sc d|rc|/dx) / rc^2, likewise t and y.
//   scale factor: m_ux = |ds/dx| w_base, m_vx = |dt/dx| h_base (w_base: the base level's size);
//                 rho_x may be any f_x that is continuous, monotonic and
//                 max(m_ux, m_vx) <= f_x <= sqrt(2) (m_ux + m_vx) (the ellipse's axes are what it
//                 should be: here the lengths sqrt(m_ux^2 + m_vx^2)); rho_max = max(rho_x, rho_y).
//   LOD:          lambda_base = log2(rho_max) (no anisotropy), or the explicit lod;
//                 lambda' = lambda_base + clamp(sampler.bias + shaderOp.bias, -maxSamplerLodBias,
//                 maxSamplerLodBias) (GL 4.6 §8.14.1: bias_texobj + bias_shader, clamped to
//                 MAX_TEXTURE_LOD_BIAS); lambda = lambda' clamped to [lod_min, lod_max] (the
//                 sampler's minLod and maxLod). The bias limit is the driver's, at least 2 in
//                 both specs: past +-2 the oracle allows any limit from 2 to the sum itself.
//   levels:       d' = level_base + clamp(lambda, 0, q), q = the last level seen - level_base;
//                 NEAREST between levels: d = nearest(d'), ceil(d' + 1/2) - 1 preferred,
//                 floor(d' + 1/2) the alternative (GL 4.6 §8.14.3 states the first); LINEAR:
//                 d_hi = floor(d'), d_lo = min(d_hi + 1, level_base + q), delta = d' - d_hi
//                 quantized to mipmapPrecisionBits.
//   precision:    "The LOD must be computed with mipmapPrecisionBits of accuracy" (Vulkan); GL
//                 states none, so there the spec tier takes Vulkan's minimum, 4 bits.
//   query:        textureQueryLod (ARB_texture_query_lod, core in GL 4.0; OpImageQueryLod)
//                 returns x, the level accessed relative to level_base: lambda clamped to the
//                 LOD clamps and to [0, q], then ceil(x + 1/2) - 1 for NEAREST between levels
//                 (the extension's ComputeAccessedLod); and y, lambda' relative to the base.
// lambda <= 0 magnifies (the magnification filter on level_base): with NEAREST for both
// filters within a level, as here, that is the level d' = level_base selects anyway.
#pragma once

#include <array>
#include <vector>

#include <glm/vec3.hpp>

#include "envmap/cube.hpp"
#include "envmap/verdict.hpp"

namespace envmap {

// How far a conformant implementation's level coordinate may be from the exact one.
//   strict: lambda within 2^-8 and delta in steps of 2^-8 (the suite's mark of a careful
//           sampler, as LinearPrecision's strict tier takes 8 sub-texel bits; lavapipe reports
//           4 mipmap precision bits, SwiftShader 6), rho as the derivative vectors' lengths,
//           derivatives within 2^-18 relative (dEQP's Vulkan figure);
//   spec:   lambda within 2^-mipmapPrecisionBits, delta in steps of that, rho anywhere the
//           approximation rule allows, derivatives within 2^-10 relative (dEQP's OpenGL ES
//           figure: neither spec states a precision for the derivative transformation).
// Both accept either rounding of nearest(d') at a tie.
struct LodPrecision {
  double lodError;      // |d lambda|
  double fractionStep;  // the quantum of delta
  bool rhoApprox;       // rho_x anywhere in [max(m_ux, m_vx), sqrt(2) (m_ux + m_vx)]
  double derivError;    // relative error of each face derivative

  static LodPrecision strict();
  static LodPrecision spec(int mipmapPrecisionBits = 4);
};

// The sampler's view of the chain: level 0 is size x size; levels base .. top are seen.
struct MipSampler {
  int size = 1;
  int base = 0, top = 0;
  double minLod = -1000.0, maxLod = 1000.0;
  bool linear = false;  // LINEAR between levels, else NEAREST
  double bias = 0.0;    // the sampler's LOD bias
  int levelSize(int level) const { return size >> level > 0 ? size >> level : 1; }
};

// What picks the level: an explicit lambda, or the derivatives of the direction.
struct LodQuery {
  glm::vec3 dir{0.0f};
  bool explicitLod = false;
  float lod = 0.0f;
  float bias = 0.0f;  // the shader's (texture(cube, P, bias))
  glm::vec3 dPdx{0.0f}, dPdy{0.0f};
};

// The face derivatives of query q's direction on face f (Cube Map Derivative Transformation),
// in double from the float32 inputs: ds/dx, dt/dx, ds/dy, dt/dy.
struct FaceDerivatives {
  double sx, tx, sy, ty;
};
FaceDerivatives faceDerivatives(const glm::vec3& dir, const glm::vec3& dPdx, const glm::vec3& dPdy,
                                Face f);

// log2 of a scale factor: -inf for 0 (zero derivatives: the footprint is a point).
double lambdaOf(double rho);

// The lengths of the face derivative vectors, |(ds/dx, dt/dx)| and |(ds/dy, dt/dy)|: rho_x and
// rho_y over the base level's size where rho is the lengths.
struct DerivativeLengths {
  double x, y;
};
DerivativeLengths derivativeLengths(const FaceDerivatives& d);

// The lambda_base a tier allows for face derivatives d (of lengths len) on a base level of w
// texels, before the bias: [lo, hi] (acceptMip's, and the textureGrad kernel's, batch.hpp); NaN
// where undefined.
struct LambdaRange {
  double lo, hi;
};
LambdaRange lambdaRange(const FaceDerivatives& d, const DerivativeLengths& len, int w,
                        const LodPrecision& p);
// The exact lambda_base for derivatives of lengths len: log2 of rho_max, rho the lengths; -inf
// for zero derivatives.
double exactLambdaOf(const DerivativeLengths& len, int baseSize);

struct MipAcceptance {
  bool defined = false;          // false: NaN or infinite inputs, the spec defines nothing
  double dLo = 0.0, dHi = 0.0;   // every level coordinate d' a conformant sampler may use
  int levelLo = 0, levelHi = 0;  // NEAREST between levels: the levels nearest(d') may give
  double exactD = 0.0;           // the exact d'
  int exactLevel = 0;            // NEAREST: nearest(d') of the exact d', preferred rounding
  double lambdaLo = 0.0, lambdaHi = 0.0;  // every lambda' (biased, before the LOD clamps)
  double exactLambda = 0.0;               // the exact lambda'
};
MipAcceptance acceptMip(const LodQuery& q, Face f, const MipSampler& s, const LodPrecision& p);
// Widens `into`'s windows (d', the levels, lambda') to hold a's too: a sample that may take
// either's lambda. The exact values stay into's.
void widen(MipAcceptance& into, const MipAcceptance& a);

// A 2 x 2 quad of fragments whose P move together: quad[c][k] is fragment k's P in
// configuration c of what the driver may do (a scene triangle's snapped vertices: scene.hpp
// quadShading), [0] the nominal one; fragment 0 at (x0, y0), 1 at (x0 + 1, y0), 2 at
// (x0, y0 + 1), 3 at (x0 + 1, y0 + 1). radius[k]: how far each component may be off beyond
// that (the shader's arithmetic), per tier.
struct QuadShading {
  std::vector<std::array<glm::dvec3, 4>> configs;
  std::array<double, 4> specRadius{}, strictRadius{};
};
// Each fragment's level coordinates, per tier: the same windows (the union over the quad), each
// fragment's own exact level.
struct QuadLevels {
  bool defined = false;
  std::array<MipAcceptance, 4> spec, strict;
};
// The level coordinates texture()'s implicit derivatives may give the fragments of such a quad:
// GLSL 4.60 §8.14.1's differences, dFdx either row's (fine: the fragment's own; coarse: one for
// the quad) and dFdy either column's, and lambda from any of the four fragments (one lambda per
// quad, as acceptMip's planar quads allow it: Vulkan "Derivative Operations"), on each face a
// configuration selects. Each rho measure's spread over the configurations (its largest ratio to
// the nominal one's, a quarter more for curvature, as scene.hpp samples snapping), and what the
// radii can move a face derivative (the mean value theorem on ds/dx = (|rc| dsc - sc d|rc|) /
// (2 rc^2), with an ULP of the driver's own float32 difference) widen the tier's derivError.
// A fragment's exact values are the nominal configuration's with its fine derivatives.
// Undefined where a value is not a defined direction or rho keeps no positive lower bound.
QuadLevels acceptQuadMip(const QuadShading& quad, const MipSampler& s,
                         const Tiers<LodPrecision>& p);

}  // namespace envmap
