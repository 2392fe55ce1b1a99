#include "quick_blocks.hpp"

#include <algorithm>
#include <cmath>

#include "compare_judge.hpp"
#include "envmap/batch.hpp"
#include "gather_judge.hpp"
#include "mip_judge.hpp"

namespace envmap {
namespace {

// Refract's kernel holds for float32 tiers (quickJudgeRefract settles nothing else).
bool refractKernel(const JudgeOptions& opt) {
  return opt.arithmetic.strict.ulpScale == 1.0 && opt.arithmetic.spec.ulpScale == 1.0;
}

// Reflect's or refract's kernel on the vectors at in, out (outStride vec4s a sample), in the
// kernels' classes; false where there is none for the setup.
bool classifyVectors(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                     size_t outStride, int m, const JudgeOptions& opt, QuickBlock& q) {
  const bool reflects = setup.kind == ProbeKind::Reflect || setup.kind == ProbeKind::EnvmapReflect;
  if (reflects)
    classifyReflects(in, out, outStride, size_t(m), opt.arithmetic.strict.roundUlps,
                     opt.arithmetic.spec.roundUlps, q.verdict, q.units, q.ulps);
  else if (refractKernel(opt))
    classifyRefracts(in, out, outStride, size_t(m), opt.arithmetic.strict, opt.arithmetic.spec,
                     q.verdict, q.units, q.ulps);
  else
    return false;
  q.fromClasses(m);
  return true;
}

// Samples whose texel is exactly the reference's (texel[k]) are Exact; the others go to the
// row's quick verdict.
void exactOrEach(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out, int m,
                 const JudgeOptions& opt, const uint8_t* texel, QuickBlock& q) {
  const size_t ni = inputVec4s(setup.kind), no = outputVec4s(setup.kind);
  for (int k = 0; k < m; ++k)
    if (texel[k])
      q.verdict[k] = uint8_t(Verdict::Exact), q.units[k] = q.ulps[k] = 0.0;
    else
      q.settle(k, quickSample(setup, in + k * ni, out + k * no, opt));
}

}  // namespace

void quickEach(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out, int m,
               const JudgeOptions& opt, QuickBlock& q) {
  const size_t ni = inputVec4s(setup.kind), no = outputVec4s(setup.kind);
  for (int k = 0; k < m; ++k) q.settle(k, quickSample(setup, in + k * ni, out + k * no, opt));
}

void quickLookups(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out, int m,
                  const JudgeOptions& opt, QuickBlock& q) {
  if (!hasQuickPath(setup)) return quickEach(setup, in, out, m, opt, q);
  uint8_t texel[kQuickBlock];
  markExactTexels(in, 1, out, 1, size_t(m), setup.faceSize, texel);
  exactOrEach(setup, in, out, m, opt, texel, q);
}

void quickFaces(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out, int m,
                const JudgeOptions& opt, QuickBlock& q) {
  glm::vec4 ids[kQuickBlock];  // the seed colours as texel ids of the 1x1 faces
  for (int k = 0; k < m; ++k) {
    const std::optional<Texel> t = decodeFaceColour(out[k]);
    ids[k] = t ? glm::vec4(float(t->face), 0.0f, 0.0f, 1.0f) : glm::vec4(-1.0f);
  }
  uint8_t texel[kQuickBlock];
  markExactTexels(in, 1, ids, 1, size_t(m), 1, texel);
  exactOrEach(setup, in, out, m, opt, texel, q);
}

void quickVectors(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out, int m,
                  const JudgeOptions& opt, QuickBlock& q) {
  if (!classifyVectors(setup, in, out, outputVec4s(setup.kind), m, opt, q))
    quickEach(setup, in, out, m, opt, q);
}

// The vector's kernel verdict stands where the texel looked up with the driver's vector is
// exact; the others go to the row's quick verdict.
void quickEnvmaps(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out, int m,
                  const JudgeOptions& opt, QuickBlock& q) {
  if (!classifyVectors(setup, in, out, 2, m, opt, q)) return quickEach(setup, in, out, m, opt, q);
  uint8_t texel[kQuickBlock];
  markExactTexels(out, 2, out + 1, 2, size_t(m), setup.faceSize, texel);
  const size_t ni = inputVec4s(setup.kind);
  for (int k = 0; k < m; ++k)
    if (!texel[k]) q.settle(k, quickSample(setup, in + k * ni, out + k * 2, opt));
}

void quickLinears(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out, int m,
                  const JudgeOptions& opt, QuickBlock& q) {
  if (!hasQuickPath(setup)) return quickEach(setup, in, out, m, opt, q);
  classifyLinears(in, out, size_t(m), cubeSize(setup.kind, setup.faceSize), setup.seamless,
                  cubeValues(setup), opt.linear.strict, opt.linear.spec, q.verdict, q.units,
                  q.texels);
  std::fill(q.ulps, q.ulps + m, 0.0);
  q.fromClasses(m);
}

// textureLod, textureGrad or texture() (a shader bias or not) of the mip chain: NEAREST within a
// level, or trilinear.
void quickMips(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out, int m,
               const JudgeOptions& opt, QuickBlock& q) {
  // textureQueryLod: sample by sample.
  const std::optional<LevelChoice> how = setup.method == Method::Lod       ? LevelChoice::Lod
                                         : setup.method == Method::Grad    ? LevelChoice::Grad
                                         : setup.method == Method::Builtin ? LevelChoice::Implicit
                                         : setup.method == Method::Bias
                                             ? std::optional(LevelChoice::ImplicitBias)
                                             : std::nullopt;
  const MipSampler s = mipSampler(setup);
  // Trilinear only (LINEAR between levels too); the filtered kernel takes RGBA32F's exact texel
  // values, as every quick path does (hasQuickPath).
  const bool bilinear = setup.mip.bilinear;
  if (!how || (bilinear && !s.linear) || !hasQuickPath(setup))
    return quickEach(setup, in, out, m, opt, q);
  if (bilinear)
    classifyMipFiltered(in, out, size_t(m), s, setup.seamless, *how, opt.lod.strict, opt.lod.spec,
                        opt.linear.strict, opt.linear.spec, q.verdict, q.units, q.texels);
  else
    classifyMipLevels(in, out, size_t(m), s, *how, opt.lod.strict, opt.lod.spec, q.verdict,
                      q.units);
  std::fill(q.ulps, q.ulps + m, 0.0);
  q.fromClasses(m);
}

void quickGathers(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out, int m,
                  const JudgeOptions& opt, QuickBlock& q) {
  if (!hasQuickPath(setup)) return quickEach(setup, in, out, m, opt, q);
  classifyGatherBlock(setup, in, out, size_t(m), q.verdict);
  q.fromClasses(m);
}

// Depth comparisons: LINEAR's Allowed verdicts are alternatives (compare_judge.cpp).
void quickCompares(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out, int m,
                   const JudgeOptions& opt, QuickBlock& q) {
  if (!hasQuickPath(setup) ||
      !classifyCompareBlock(setup, in, out, size_t(m), opt, q.verdict, q.units))
    return quickEach(setup, in, out, m, opt, q);
  std::fill(q.ulps, q.ulps + m, 0.0);
  for (int k = 0; k < m; ++k) q.alternative[k] = q.verdict[k] == 2;
  q.fromClasses(m);
}

}  // namespace envmap
