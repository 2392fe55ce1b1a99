// The level windows both mip kernels (batch_mip.cpp) take: a sample's rows of lambda bounds
// and bias, the sampler's numbers, and acceptMip's steps (lod.cpp) from lambda to the windows of
// level coordinates, in its double operations.
#pragma once

#include <algorithm>
#include <cmath>

#include "envmap/float_bits.hpp"
#include "envmap/lod.hpp"

#include "batch_kernel.hpp"

namespace envmap::batch {

// A mip sample's rows: lambda_base, exact and each tier's bounds (the kLambdaRows that
// gradRhoBlock's scale factors give), then the bias lambda' adds: the sum of the sampler's and
// the shader's, and the ends of its range (biasRange, lod.cpp: past +-2, anything from +-2 to
// the sum, for the driver's limit may be any from 2).
enum LambdaRow { kExact, kStrictLo, kStrictHi, kSpecLo, kSpecHi, kLambdaRows };
enum BiasRow { kBiasSum = kLambdaRows, kBiasLo, kBiasHi, kMipRows };

// The sampler's and tiers' numbers the mip kernels read, as locals (so that the stores cannot
// alias them).
struct MipConstants {
  double base, top, q, minLod, maxLod, size, sErr, sStep, pErr, pStep;
  MipConstants(const MipSampler& ms, const LodPrecision& strict, const LodPrecision& spec)
      : base(ms.base),
        top(ms.top),
        q(ms.top - ms.base),
        minLod(ms.minLod),
        maxLod(ms.maxLod),
        size(ms.size),
        sErr(strict.lodError),
        sStep(strict.fractionStep),
        pErr(spec.lodError),
        pStep(spec.fractionStep) {}
  double coordinate(double l) const {  // levelCoordinate (lod.cpp)
    const double c = l < minLod ? minLod : maxLod < l ? maxLod : l;
    return base + (c < 0.0 ? 0.0 : q < c ? q : c);
  }
};

// A sample's level windows from its rows (L[r][s]: LambdaRow, BiasRow), each step as acceptMip
// (lod.cpp) takes it, in the same double operations: lambda' = lambda_base + bias (a bound
// plus its end of the bias range), d' = level_base + clamp(clamp(lambda', min, max), 0, q), the
// windows widened by the tier's lambda error and (LINEAR) delta step. defined: the direction's,
// the lambdas' and the bias's (NaN is undefined; an infinite lambda or bias is clamped to the
// chain). [lo, hi] the strict window, [pLo, pHi] the spec's (LINEAR).
struct LevelWindows {
  double defined, exactD, exactLevel, lo, hi, pLo, pHi;
};
template <bool linear>
inline __attribute__((always_inline)) LevelWindows levelWindows(const MipConstants& c,
                                                                const double (*L)[kBlock], int s,
                                                                double directionDefined) {
  const double eL = L[kExact][s], sL = L[kStrictLo][s], sH = L[kStrictHi][s], pL = L[kSpecLo][s],
               pH = L[kSpecHi][s];
  const double bS = L[kBiasSum][s], bL = L[kBiasLo][s], bH = L[kBiasHi][s];
  const double defined = directionDefined * flag((eL == eL) & (sL == sL) & (sH == sH) & (pL == pL) &
                                                 (pH == pH) & (bS == bS));
  // lambda' (acceptMip's add: inf + -inf, a point footprint biased by inf, is the bias).
  auto biased = [](double l, double b) {
    const double x = l + b;
    return x == x ? x : b;
  };
  const double sLo = c.coordinate(biased(sL, bL) - c.sErr),
               sHi = c.coordinate(biased(sH, bH) + c.sErr);
  const double exactD = c.coordinate(biased(eL, bS));
  const double lo = linear ? std::max(c.base, sLo - c.sStep)
                           : std::clamp(std::ceil(sLo + 0.5) - 1.0, c.base, c.top);
  const double hi =
      linear ? std::min(c.top, sHi + c.sStep) : std::clamp(std::floor(sHi + 0.5), c.base, c.top);
  const double cLo = c.coordinate(biased(pL, bL) - c.pErr) - c.pStep;
  const double cHi = c.coordinate(biased(pH, bH) + c.pErr) + c.pStep;
  return {defined,
          exactD,
          std::ceil(exactD + 0.5) - 1.0,
          lo,
          hi,
          cLo > c.base ? cLo : c.base,
          cHi < c.top ? cHi : c.top};
}

// levelUnits (mip_judge.cpp) for LINEAR between levels inside the spec window: the distance
// from the exact d' over the room the window leaves on that side, at most 1.
inline double blendUnits(double d, const LevelWindows& w) {
  const double gap = w.exactD < d ? d - w.exactD : w.exactD > d ? w.exactD - d : 0.0;
  const double room = w.exactD < d ? w.pHi - w.exactD : w.exactD - w.pLo;
  const double ratio = gap / (room > 0.0 ? room : 1.0);
  return gap == 0.0 ? 0.0 : (room > 0.0) & (ratio < 1.0) ? ratio : 1.0;
}

}  // namespace envmap::batch
