// The tolerances a case is judged by (judge.hpp's JudgeOptions): those a driver reports, and
// what a setup's method, texel format and filter add to them.
#include <algorithm>
#include <cmath>
#include <utility>

#include "block_judge.hpp"
#include "judge.hpp"

namespace envmap {

namespace {

// FormatFilterPrecision: how far LINEAR filtering of a cube in a texel format other than
// RGBA32F may be from the float32 blend of its decoded texels, in id units (filteredIds).
// Neither GL 4.6 §8.14.2 nor Vulkan's "Texel Filtering" states the precision of the filter's
// arithmetic for a narrower format; the spec tier follows dEQP's per-format threshold
// convention and lets the blend carry the format's own resolution: one code of a UNORM or
// SNORM channel (k / scale), one more 8-bit step of a channel narrower than 8 bits (stored
// through 8 bits, as canonicalTexel's spec tier allows lookups), and for a float format one ULP
// of its channel's mantissa at the face's largest id (binary16 10 bits, R11G11B10F 6, 6 and 5,
// RGB9E5 9 at the shared exponent). The strict tier adds nothing: the blend of exact texels,
// as for RGBA32F, so a filter that rounds to the format is a quality warning.
glm::dvec4 formatFilterError(TexelFormat f, int faceSize) {
  static constexpr int kMantissa[kTexelFormatCount][3] = {
      {0, 0, 0}, {10, 10, 10}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0},
      {0, 0, 0}, {0, 0, 0},    {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {9, 9, 9},
      {6, 6, 5}, {0, 0, 0},    {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  glm::dvec4 e(0.0);
  for (int c = 0; c < 4; ++c) {
    const double scale = channelScale(f, c);
    const double codes = 1.0 + (hasTieredDecode(f) && scale < 255.0 ? scale / 255.0 : 0.0);
    if (scale > 0.0)
      e[c] = c < 3 ? codes : codes / scale;
    else if (c < 3 && kMantissa[int(f)][c] > 0)
      e[c] = std::ldexp(double(std::max(faceSize, kFaceCount)), -kMantissa[int(f)][c]);
    else if (c == 3 && kMantissa[int(f)][0] > 0)
      e[c] = std::ldexp(1.0, -kMantissa[int(f)][0]);
  }
  return e;
}

// The sRGB decode's share of a LINEAR blend of decoded texels: `part` of the gap between the
// largest code a channel holds (5 for the face, size - 1 for i and j) and the next one, where
// the gaps are widest (the EOTF is convex). The same parts as the lookup's decode tiers
// (canonicalTexel): a quarter strict, a half spec.
glm::dvec4 srgbFilterError(int faceSize, double part) {
  auto gap = [part](int top) { return part * (srgbDecode(top + 1) - srgbDecode(top)); };
  return {gap(kFaceCount - 1), gap(faceSize - 1), gap(faceSize - 1), 0.0};
}

}  // namespace

JudgeOptions JudgeOptions::forSetup(const ProbeSetup& setup) const {
  JudgeOptions o = *this;
  if (setup.method == Method::Mediump || setup.method == Method::Float16)
    o.arithmetic = {ArithmeticPrecision::relaxed(), ArithmeticPrecision::relaxed()};
  if (fixedFunction(setup.method))
    for (auto [tier, delta] : {std::pair{&o.lookup.strict, TexgenPrecision::strict},
                               {&o.lookup.spec, TexgenPrecision::spec}}) {
      tier->coordError += delta;
      tier->faceTie += 2.0 * delta;
    }
  if (setup.method == Method::TexgenSphereMap)
    o.map.spec.arithmetic = TexgenPrecision::specArithmetic();
  if (filtersLinear(setup) && setup.format == TexelFormat::Srgb8A8) {
    o.linear.strict.valueError = srgbFilterError(setup.faceSize, 0.25);
    o.linear.spec.valueError = srgbFilterError(setup.faceSize, 0.5);
  } else if (filtersLinear(setup) && isCompressedFormat(setup.format)) {
    // The blend of decoded texels in [0, 1] (blockValues): each tap's decode as BlockPrecision
    // allows (an S3TC interpolant's rounding), the spec tier one 8-bit code of the filter's
    // own resolution more, as for RGBA8 (formatFilterError).
    const bool s3tc = hasOpenInterpolants(*blockFormat(setup.format));
    const BlockPrecision strict = BlockPrecision::strict(), spec = BlockPrecision::spec();
    o.linear.strict.valueError = glm::dvec4(s3tc ? strict.interpolant / 255.0 : 0.0);
    o.linear.spec.valueError = glm::dvec4(((s3tc ? spec.interpolant : 0.0) + 1.0) / 255.0);
  } else if (filtersLinear(setup) && setup.format != TexelFormat::Rgba32f &&
             !compares(setup.kind)) {
    o.linear.spec.valueError = formatFilterError(setup.format, setup.faceSize);
  }
  return o;
}

JudgeOptions JudgeOptions::forDriver(const DriverIdentity& id) {
  JudgeOptions opt;
  if (id.mipmapPrecisionBits > 0) opt.lod.spec = LodPrecision::spec(id.mipmapPrecisionBits);
  if (id.subTexelPrecisionBits > 0) {
    opt.lookup.spec = LookupPrecision::spec(id.subTexelPrecisionBits);
    opt.map.spec.sampler = LookupPrecision::spec(id.subTexelPrecisionBits);
    opt.linear = {LinearPrecision::strict(id.subTexelPrecisionBits),
                  LinearPrecision::spec(id.subTexelPrecisionBits)};
  }
  return opt;
}

}  // namespace envmap
