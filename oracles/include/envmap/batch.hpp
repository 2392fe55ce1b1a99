// Batch kernels: the first, cheap look at many samples at once. Plain loops without branches
// or calls, which the compiler vectorizes; each is built for AVX-512 (x86-64-v4), AVX2 and
// baseline x86-64, and the best one is picked at run time. They compute exactly what the scalar functions compute
// (same double operations in the same order) and only ever say "certain" where those would:
// every other sample is left for the full judgement.
#pragma once

#include <cstddef>
#include <cstdint>

#include <glm/vec4.hpp>

#include "envmap/ball.hpp"
#include "envmap/compare.hpp"
#include "envmap/linear.hpp"
#include "envmap/lod.hpp"

namespace envmap {

// exact[s] = 1 when texels[s * texelStride] is the texel id (face, i, j, 1) of
// nearestTexel(dirs[s * dirStride], size) and the direction is defined; else 0.
void markExactTexels(const glm::vec4* dirs, size_t dirStride, const glm::vec4* texels,
                     size_t texelStride, size_t n, int size, uint8_t* exact);

// The cell of a face's bins x bins grid each direction (dirs[s * dirStride]) falls in, as
// selectFace and faceCoord place it: cell[s] = (face * bins + tb) * bins + sb, sb and tb the
// face coordinates s and t times bins, truncated and clamped to [0, bins - 1]; -1 where the
// direction is undefined (isDefinedDirection). For the report's heat maps.
void heatCells(const glm::vec4* dirs, size_t dirStride, size_t n, int bins, int* cell);

// For reflect samples (inputs I, N as probe.hpp lays them out, got = the vector returned):
// cls[s] = 1 when got equals the exact result rounded to float32, 2 when it lies within the
// strict floor (quickJudgeReflect), 0 when only the full judgement can tell. For cls 2,
// units[s] bounds the spec bound units from above (read it for class 2 only); ulps[s] is the
// normwise error in ULPs (classes 1 and 2; vector_acceptance.hpp).
void classifyReflects(const glm::vec4* in, const glm::vec4* got, size_t gotStride, size_t n,
                      double strictRoundUlps, double specRoundUlps, uint8_t* cls, double* units,
                      double* ulps);

// The same for refract samples (eta in I's w): cls[s] = 1 or 2 where quickJudgeRefract says
// Exact or Allowed, with its bound units and ULPs, else 0. For float32 tiers only (ulpScale 1:
// the caller checks).
void classifyRefracts(const glm::vec4* in, const glm::vec4* got, size_t gotStride, size_t n,
                      const ArithmeticPrecision& strict, const ArithmeticPrecision& spec,
                      uint8_t* cls, double* units, double* ulps);

// For LINEAR lookups of a cube whose texels hold `value` (dirs: the directions, got: the blends
// returned, a face of `size` texels), seamless or not: cls[s] = 1, 2 or 3 where the full
// judgement (judgeLinear, through quickJudgeQuad) says Exact, Allowed or QualityWarning, with
// its bound units and texel error; 0 where it is left to that judgement (a footprint beyond one
// quad, a face not clear of the others, a cube larger than QuadTable's outside the texel-id
// cube's inner quads, every failure). The texel-id cube's inner quads in closed form
// (quickJudgeLinear), every other quad from QuadTable's taps.
void classifyLinears(const glm::vec4* dirs, const glm::vec4* got, size_t n, int size, bool seamless,
                     TexelValue value, const LinearPrecision& strict, const LinearPrecision& spec,
                     uint8_t* cls, double* units, double* texels);

// How a mip sample's level is chosen: textureLod's lambda, textureGrad's derivatives, or
// texture()'s implicit ones, which a quad may share (mip_judge.hpp's acceptFor: the union of its
// pixels' windows; mip_cases.cpp lays the quads out, each sample's corner in the w's of [1], [2]),
// with or without a shader bias (P's w: texture(cube, P, bias)).
enum class LevelChoice : uint8_t { Lod, Grad, Implicit, ImplicitBias };

// For textureLod, textureGrad or texture() samples (a shader bias or not) of the mipmapped
// texel-id cube (in: P and lambda or bias, dPdx, dPdy as probe.hpp lays them out; got: (face,
// i, j, d) returned) through sampler s: cls[s] = 1 where quickMip (mip_judge.hpp) says Exact, 2
// where it says Allowed (a blend of the reference texels of both levels, d in the strict
// window) with its bound units, 3 where it says QualityWarning (such a blend past the strict
// window, in the spec's), else 0. The derivatives' lambda bounds are acceptMip's (lod.hpp:
// faceDerivatives, lambdaRange, exactLambdaOf), computed in blocks but the logarithms, and so
// is the bias it adds (the sampler's and the shader's; past +-2 the range biasRange allows).
void classifyMipLevels(const glm::vec4* in, const glm::vec4* got, size_t n, const MipSampler& s,
                       LevelChoice how, const LodPrecision& strict, const LodPrecision& spec,
                       uint8_t* cls, double* units);

// The same for trilinear samples (LINEAR within each level and between levels: s.linear) of
// the cube through a bilinear sampler, seamless or not, tiers lStrict and lSpec within each
// level: cls[s] = 1, 2 or 3 where the full judgement (judgeMip, mip_judge.hpp) says Exact,
// Allowed or QualityWarning, with its bound units and texel error; 0 where it is left to that
// judgement (a tier's footprint beyond one quad of a level, an outer quad of a level larger
// than QuadTable's, a face not clear of the others, and every failure).
void classifyMipFiltered(const glm::vec4* in, const glm::vec4* got, size_t n, const MipSampler& s,
                         bool seamless, LevelChoice how, const LodPrecision& strict,
                         const LodPrecision& spec, const LinearPrecision& lStrict,
                         const LinearPrecision& lSpec, uint8_t* cls, double* units, double* texels);

// For LINEAR depth comparisons of a cube (in: the direction and the reference in w; got: the
// result in x) whose layer holds `depths` (DepthValue::tabulated's table: face by face, row by
// row) in format f, compare function op: cls[s] = 1 or
// 2 where the compare judge says Exact or Allowed, with its bound units, else 0. Settled only
// where the direction lies clearly on one face, both tiers' footprints in one inner quad of it
// and each tap compares one way (compareResults); everything else is the full judgement's.
void classifyCompareLinears(const glm::vec4* in, const glm::vec4* got, size_t n, int size,
                            CompareOp op, const DepthFormat& f, const double* depths,
                            const LinearPrecision& strict, const LinearPrecision& spec,
                            uint8_t* cls, double* units);

// For NEAREST depth comparisons of the same cube: cls[s] = 1 where the compare judge says Exact
// (the result is the comparison of nearestTexel's depth; a defined direction and reference),
// else 0.
void classifyCompareNearests(const glm::vec4* in, const glm::vec4* got, size_t n, int size,
                             CompareOp op, const DepthFormat& f, const double* depths,
                             uint8_t* cls);

// For textureGather readbacks (dirs: the directions; got: two vec4s a sample, the four taps of
// the two components read) of a cube whose texels hold ids0 and ids1 in those components
// (texelTable's layout): cls[s] = 1 where every tap is its texel's id in the exact footprint
// (exactGather) and that footprint is an inner quad of its face, else 0 (the footprints at face
// edges, seamless or not, are the full judgement's).
void classifyGathers(const glm::vec4* dirs, const glm::vec4* got, size_t n, int size,
                     const double* ids0, const double* ids1, uint8_t* cls);

}  // namespace envmap
