// One row per probe kind: how its samples are judged, described in evidence, settled quickly
// where a verdict is certain, and scored as the viewer's error. judge.cpp dispatches through
// this table; a new probe kind is a new row (and its functions in probe_judges.cpp).
#pragma once

#include <optional>
#include <string>

#include "judge.hpp"

namespace envmap {

// What the quick look settled for a block of samples (judge.cpp): per sample a verdict, or
// kUnsettled; for Allowed, an upper bound of the bound units; the ULPs and texels measured.
constexpr int kQuickBlock = 1024;
constexpr uint8_t kUnsettled = 0xff;
struct QuickBlock {
  uint8_t verdict[kQuickBlock];
  // An Allowed verdict that is an alternative (SampleVerdict::alternative), listed as the full
  // judgement lists it: then units are the full judgement's own, not a bound.
  bool alternative[kQuickBlock];
  double units[kQuickBlock], ulps[kQuickBlock], texels[kQuickBlock];
  int heat[kQuickBlock];  // where the block has alternatives: their heat cells (heatCells)

  void settle(int k, const std::optional<SampleVerdict>& v) {
    verdict[k] = v ? uint8_t(v->verdict) : kUnsettled;
    alternative[k] = v && v->alternative;
    if (v) units[k] = v->boundUnits, ulps[k] = v->ulps, texels[k] = v->texels;
  }
  // The batch kernels' classes (batch.hpp) 0, 1, 2, 3 as unsettled, Exact, Allowed,
  // QualityWarning.
  void fromClasses(int m) {
    for (int k = 0; k < m; ++k)
      verdict[k] = verdict[k] == 1   ? uint8_t(Verdict::Exact)
                   : verdict[k] == 2 ? uint8_t(Verdict::Allowed)
                   : verdict[k] == 3 ? uint8_t(Verdict::QualityWarning)
                                     : kUnsettled;
  }
};

struct ProbeJudge {
  // judgeSample, describeSample, viewerDegrees (judge.hpp), for an RGBA32F setup.
  SampleVerdict (*judge)(const ProbeSetup&, const glm::vec4* in, const glm::vec4* out,
                         const JudgeOptions&);
  std::string (*describe)(const ProbeSetup&, const glm::vec4* in, const glm::vec4* out,
                          const JudgeOptions&);
  // A verdict that needs no acceptance set, where one is certain (exact results, undefined
  // inputs, vectors within the strict floor); nothing otherwise. Null: the kind has none.
  std::optional<SampleVerdict> (*quick)(const ProbeSetup&, const glm::vec4* in,
                                        const glm::vec4* out, const JudgeOptions&);
  double (*viewer)(const ProbeSetup&, const glm::vec4* in, const glm::vec4* out,
                   const JudgeOptions&);
  // The quick look at m samples (in and out: the first sample's vec4s; q's texels zero and
  // alternatives false on entry): the batch kernels where the kind has them (quick_blocks.hpp).
  void (*block)(const ProbeSetup&, const glm::vec4* in, const glm::vec4* out, int m,
                const JudgeOptions&, QuickBlock& q);
};

// The setup's row: its kind's, or the map row for another parameterization's lookup.
const ProbeJudge& probeJudge(const ProbeSetup& setup);
// The row's quick verdict of one sample, where the setup has a quick path.
std::optional<SampleVerdict> quickSample(const ProbeSetup& setup, const glm::vec4* in,
                                         const glm::vec4* out, const JudgeOptions& opt);

// Shared with judge.cpp: a verdict's severity rank (an undefined part never hides a failure),
// the worse of two checks of one sample, a vec4's xyz, a vec3 as text "(x, y, z)", and whether the
// batch kernels and quick verdicts know the setup (not another parameterization, nor another texel
// format).
int rank(Verdict v);
SampleVerdict worse(const SampleVerdict& a, const SampleVerdict& b);
glm::vec3 xyz(const glm::vec4& v);
std::string str(const glm::vec3& v);
bool hasQuickPath(const ProbeSetup& setup);
// What a LINEAR probe's cube holds (linear.hpp's TexelValue): texel ids (sRGB-decoded, or a
// compressed format's decoded values), or the corner cube's corner ids.
TexelValue cubeValues(const ProbeSetup& setup);

}  // namespace envmap
