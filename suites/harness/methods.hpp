// Methods charted speed against accuracy: each way of writing an operation (probe.hpp's
// Method), on each driver and stage, timed and judged on the same random samples.
#pragma once

#include <string>
#include <vector>

#include "envmap/driver.hpp"
#include "judge.hpp"

namespace envmap {

// Exact order statistics of one error over a method's samples.
struct OrderStats {
  double p50 = 0.0, p99 = 0.0, p999 = 0.0, max = 0.0;
};
// The nearest-rank quantiles of v (the smallest value at least a fraction q of v reaches; NaN
// counts as the largest); all 0 when v is empty. Reorders v.
OrderStats orderStats(std::vector<double>& v);

struct MethodResult {
  std::string operation;  // "reflect", "refract", "lookup"
  ProbeSetup setup;       // the probe, method and stage
  uint64_t samples = 0;
  double driverSeconds = 0.0;     // median over the runs: upload, draw/dispatch, readback
  double samplesPerSecond = 0.0;  // samples / driverSeconds
  // Exact order statistics over the defined samples (not histogram bins): the error against
  // the exact double reference in normwise ULPs, and in the spec tier's bound units.
  OrderStats ulps, boundUnits;
  // The error a viewer sees (judge.hpp viewerDegrees), exact order statistics in degrees, and
  // the angular size of one texel of the setup's environment (0 for reflect and refract), so
  // that degrees / texelDegrees is the error in texels of the map.
  OrderStats degrees;
  double texelDegrees = 0.0;
  double mismatchRate = 0.0;  // lookups: the fraction of texels other than the reference
  uint64_t fails = 0, qualityWarnings = 0;
};

// Every (probe, method, face size) the suite charts, at the fragment stage (set the stage per
// run): each formulation of reflect and refract; the cube lookup at face sizes 8, 64 and 512,
// by textureLod and by manual face selection, and in the texel formats RGBA16F, RGB10A2 and
// RGBA8, and LINEAR (seamless or not); each other parameterization at the memory of the
// 64 x 64 cube.
std::vector<ProbeSetup> methodSetups();
constexpr int kMethodFaceSize = 64;
// The method's name, with the face size where it is not kMethodFaceSize and the texel format
// where it is not RGBA32F: "builtin", "builtin-512", "builtin-rgba8"; LINEAR: "linear",
// "linear-non-seamless".
std::string methodLabel(const ProbeSetup& setup);
std::string operationOf(ProbeKind kind);

// `repeats` timed runs of `samples` random samples after a warm-up, then one judgement with
// every sample judged in full, its errors kept, so the percentiles are exact order statistics
// (the nearest-rank value: the smallest error at least a fraction q of the samples reach).
MethodResult measureMethod(Driver& driver, const ProbeSetup& setup, size_t samples, int repeats,
                           const JudgeOptions& opt);

}  // namespace envmap
