// Judging a readback: each sample against the oracle's acceptance sets, aggregated into a case
// result (counts per verdict, worst samples, error maxima, timings). A pure function of
// (inputs, readback, precision).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "envmap/cube.hpp"
#include "envmap/driver.hpp"
#include "envmap/linear.hpp"
#include "envmap/lod.hpp"
#include "envmap/vector_acceptance.hpp"

namespace envmap {

// texgen-* (probe.hpp): the direction the fixed-function stage generated is not read back, only
// the texel it fetched, so the generation's own error widens the lookup's tiers. A relative
// error delta in each component moves s = sc / (2 |ma|) + 1/2 (|sc| <= |ma|) by at most delta and
// the axes' tie by 2 delta. strict: float32, REFLECTION_MAP's normalization of the eye position
// (an inverse square root and a multiply) within 2^-21; spec: the compatibility profile states
// no more than GL 4.6 §2.3.4.1's "individual results of floating-point operations are accurate
// to about 1 part in 10^5", here for five operations in a row (NORMAL_MAP's normal through the
// inverse modelview, REFLECTION_MAP's dot product, inverse square root and products).
// SPHERE_MAP's s and t are a formula of r, judged by the sphere map's own oracle: its strict
// tier float32's, its spec tier §2.3.4.1's 1 part in 10^5 for every operation (at most 168
// float32 ULPs: a ULP is at least 2^-24 of the value).
struct TexgenPrecision {
  static constexpr double strict = 0x1p-21, spec = 5e-5;
  static ArithmeticPrecision specArithmetic() { return {168.0, 168.0, 168.0, true}; }
};

struct JudgeOptions {
  Tiers<LookupPrecision> lookup;
  Tiers<ArithmeticPrecision> arithmetic;
  Tiers<LinearPrecision> linear;
  Tiers<MapPrecision> map;  // the parameterizations' lookups
  Tiers<LodPrecision> lod;  // the mip probe's level of detail
  size_t worstCount = 8;    // samples kept for the failure message, worst first
  // Settle certain samples with the batch kernels and quick verdicts first (batch.hpp). They
  // change no result, only the time; off only for the test that shows it.
  bool quick = true;

  // Sub-texel snapping from what the driver reports (Vulkan): NEAREST's spec tier, LINEAR's
  // weights in both tiers. Else the defaults (linear.hpp, cube.hpp).
  static JudgeOptions forDriver(const DriverIdentity& id);
  // These options for one setup: the relaxed arithmetic tier for the mediump method, the
  // generation's error for texgen (TexgenPrecision).
  JudgeOptions forSetup(const ProbeSetup& setup) const;
};

// How a failing sample fails, for a headline that says so (CaseResult::headline).
enum class Failure : uint8_t {
  None,
  WrongFace,      // a texel of a face the direction cannot select; measure: degrees between the
                  // direction and the returned texel's centre
  WrongTexel,     // the right face, a texel outside the allowed set; measure: texels from the
                  // exact coordinate to the returned texel
  NotATexel,      // the readback is no value the cube map holds
  NanInf,         // a NaN or infinite component where a finite result is due
  WrongTirSide,   // refract: the zero vector where it refracts, or a vector where k < 0
  BeyondBound,    // a finite result outside the spec tier; measure: bound units
  Unfiltered,     // LINEAR: one texel's value where the filter blends several (NEAREST's
                  // answer); measure: texels from the exact blend
  SeamsOff,       // LINEAR, seamless: outside the seamless bound, inside the non-seamless one
                  // (the face's own edge texels clamped); measure: bound units
  WrongLevel,     // mip: a level (or level coordinate) lambda cannot select; measure: levels
                  // from the allowed ones
  Unblended,      // mip, LINEAR between levels: one level where lambda blends two; measure:
                  // levels from the allowed level coordinates
  BaseLevelOnly,  // mip: the base level where lambda selects a smaller one (no mipmapping);
                  // measure: levels from the allowed ones
  WrongLod,       // query-lod: a lambda' (y) outside the allowed one; measure: levels from it
  WrongCompare,   // compare: a result no texel the lookup may fetch gives (NEAREST), or outside
                  // the footprint's interval (LINEAR); measure: distance from the allowed ones
  WrongLayer,     // a cube map array: a texel of a layer the layer coordinate cannot select, or
                  // of two layers at once; measure: layers from the allowed ones
  WrapIgnored,    // LINEAR without seamless filtering, a wrap mode set: outside its bound,
                  // inside CLAMP_TO_EDGE's (the mode not applied); measure: bound units
  WrapApplied,    // LINEAR, seamless, a wrap mode set: outside the bound, inside that of the
                  // mode applied within the face (which a seamless cube ignores)
};
constexpr int kFailureCount = 17;
std::string_view failureName(Failure f);  // "wrong-face", ..., as results.json spells it
// What failed, a part per kind with its count and worst measure ("3 wrong texel (up to 1.5
// texels from the exact coordinate), ..."): the headlines' words.
std::string failureParts(const std::array<uint64_t, kFailureCount>& count,
                         const std::array<double, kFailureCount>& worst);

struct SampleVerdict {
  Verdict verdict;
  double boundUnits;    // spec-tier bound units, the worst over the sample's checks
  double ulps;          // largest vector component error in ULPs (0 for lookups)
  double texels = 0.0;  // NEAREST: texels from the exact coordinate to a texel other than the
                        // reference; LINEAR: how far the blend is off, in texels
  // A discrete alternative to the reference answer: another texel (NEAREST), the other side of
  // total internal reflection (refract). What a baseline lists, so changes within tolerance show.
  bool alternative = false;
  Failure failure = Failure::None;  // for a Fail
  double measure = 0.0;             // the failure's own measure (Failure), finite
};

// One sample: its inputVec4s() inputs and outputVec4s() outputs.
SampleVerdict judgeSample(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                          const JudgeOptions& opt);

// The error a viewer sees, in degrees: between the ideal direction (the exact lookup direction;
// the exact reflect or refract vector) and what came back (the direction of the returned
// texel's centre; LINEAR, the centre of the footprint the blend of texel ids reveals, scored
// where all four taps lie on the direction's face; the returned vector; 180 for the wrong side
// of total internal reflection or a value that is no texel). NaN where it is not scored:
// undefined inputs, LINEAR footprints across a face edge, linear-corners, faces, envmap-*.
double viewerDegrees(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                     const JudgeOptions& opt);
// The angular size of one texel of setup's environment (texelDegrees of its texel count); 0
// for reflect and refract.
double setupTexelDegrees(const ProbeSetup& setup);

// "inputs ..., got ..., expected ..., allowed ..." for a failure message.
std::string describeSample(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                           const JudgeOptions& opt);

// Error histograms with fixed bins, so cases, chunks and shards add up.
//   ULPs (normwise): bins of 1/8 over [0, 8), then [2^k, 2^(k+1)) for k = 3 .. 39; the last
//   also holds larger and infinite ones.
//   Bound units: bins of 1/128 over [0, 1), then [2^k, 2^(k+1)) for k = 0 .. 19, the last open.
constexpr int kUlpBins = 64 + 37, kUnitBins = 128 + 20;
int ulpBin(double ulps);
int unitBin(double units);
double ulpBinTop(int bin);  // the bin's upper edge
double unitBinTop(int bin);
// The smallest bin top below which at least fraction q of the histogram lies (0 when empty).
template <size_t N>
double quantile(const std::array<uint64_t, N>& h, double q, double (*top)(int)) {
  uint64_t total = 0, run = 0;
  for (uint64_t n : h) total += n;
  if (total == 0) return 0.0;
  for (size_t b = 0; b < N; ++b)
    if ((run += h[b]) >= q * double(total)) return top(int(b));
  return top(int(N) - 1);
}

// Where on the cube the notable samples fall, per face in kHeatBins x kHeatBins cells of (s, t):
// class 0, another texel than the reference (allowed); 1, outside the strict tier (quality
// warning); 2, outside the spec tier (fail). Positioned by the direction looked up (lookups),
// else by the driver's vector. Empty until a sample lands.
constexpr int kHeatBins = 32;
struct FaceHeat {
  std::vector<uint32_t> cells;  // [class][face][t bin][s bin], or empty
  void add(int cls, const glm::vec3& dir);
  void addCell(int cls, int cell);  // a cell of heatCells (batch.hpp): -1 adds nothing
  void merge(const FaceHeat& other);
  uint32_t at(int cls, int face, int tb, int sb) const {
    return cells.empty() ? 0 : cells[((cls * kFaceCount + face) * kHeatBins + tb) * kHeatBins + sb];
  }
};

struct WorstSample {
  size_t index;
  SampleVerdict verdict;
  std::string detail;
};

// A 64-bit digest of readback bits (FNV-1a over 8-byte words), fed chunk by chunk in order:
// the same bits in the same order give the same digest, on any machine.
struct Digest {
  uint64_t h = 0xcbf29ce484222325ull;
  void update(std::span<const glm::vec4> v) {
    const auto* w = reinterpret_cast<const uint64_t*>(v.data());
    for (size_t k = 0; k < v.size() * 2; ++k) h = (h ^ w[k]) * 0x100000001b3ull;
  }
};

// One step of a sweep: how the samples at one distance from the failure point fared.
struct StepResult {
  double distance = 0.0;
  uint64_t samples = 0;
  std::array<uint64_t, kVerdictCount> counts{};
  double maxBoundUnits = 0.0, maxUlps = 0.0;
  uint64_t nanOrInf = 0;    // outputs with a NaN or infinite component
  double maxDegrees = NAN;  // the viewer's error (viewerDegrees), where it is scored
};

struct CaseResult {
  std::string name;  // the case's name (cases.hpp); empty for an anonymous judgement
  ProbeSetup setup;
  uint64_t samples = 0;
  std::array<uint64_t, kVerdictCount> counts{};
  double maxBoundUnits = 0.0, maxUlps = 0.0;  // over inexact, defined samples
  // The measured coordinate precision: the largest SampleVerdict::texels seen over samples that
  // passed. For NEAREST, the farthest from a texel boundary at which the driver chose the other
  // texel.
  double maxTexels = 0.0;
  // Over defined samples. Where the quick path settled a sample, its bound units are an upper
  // bound (judge.cpp), so that histogram errs high; with JudgeOptions::quick off it is exact.
  std::array<uint64_t, kUlpBins> ulpHistogram{};
  std::array<uint64_t, kUnitBins> unitHistogram{};
  FaceHeat heat;
  std::vector<WorstSample> worst;  // worst first
  DriverTimings driver;
  double oracleSeconds = 0.0;   // judging (decoding the readback included)
  double harnessSeconds = 0.0;  // generating and packing inputs
  double wallSeconds = 0.0;     // end to end, where the phases overlap
  uint64_t digest = 0;          // of the raw readback bits in sample order (Digest, below); 0: none
  std::vector<uint64_t> alternatives;  // sample indices with SampleVerdict::alternative, ascending
  std::vector<StepResult> series;      // a sweep's steps, in order of approach
  uint64_t nondeterministic = 0;       // samples whose bits changed when run again
  uint64_t positionDependent = 0;      // samples whose bits changed only in another position
  std::vector<std::string> notes;      // characterization, determinism, what was measured
  // Failing samples by how they fail, and the largest measure of each (Failure).
  std::array<uint64_t, kFailureCount> failures{};
  std::array<double, kFailureCount> failureWorst{};

  uint64_t count(Verdict v) const { return counts[int(v)]; }
  // The case's time: end to end where it streamed, else driver plus oracle.
  double seconds() const {
    return wallSeconds > 0 ? wallSeconds : driver.total() + driver.setup + oracleSeconds;
  }
  // Adds a part judged separately (another slice or chunk), keeping the `worstCount` worst.
  void merge(CaseResult&& part, size_t worstCount);
  std::string summary() const;  // one line: counts, maxima, timings
  // One line on how the case fails ("12 of 60 samples fail: 12 wrong face (up to 54.7 degrees
  // from the direction)"), or its worst bound units when nothing fails.
  std::string headline() const;
  std::string report() const;  // summary and the worst samples, one per line
};

// Judges samples [0, n) of inputs/outputs, numbering them from `firstIndex`, on `threads`
// threads (each a contiguous slice). Exact counts, maxima and worst samples do not depend on
// the number of threads.
CaseResult judgeCase(const ProbeSetup& setup, std::span<const glm::vec4> inputs,
                     std::span<const glm::vec4> outputs, const JudgeOptions& opt,
                     size_t firstIndex = 0, unsigned threads = 1);

}  // namespace envmap
