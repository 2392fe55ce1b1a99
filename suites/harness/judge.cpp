#include "judge.hpp"

#include "array_judge.hpp"
#include "block_judge.hpp"
#include "compare_judge.hpp"
#include "envmap/batch.hpp"
#include "gather_judge.hpp"
#include "mip_judge.hpp"
#include "probe_judges.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <thread>

#include <fmt/format.h>
#include <glm/geometric.hpp>

namespace envmap {
namespace {

// A lookup of a cube in a texel format other than RGBA32F as the RGBA32F lookup of the ids it
// returned (canonicalTexel): fn(setup, outputs) on the setup and outputs to judge.
// Not RGBA32F, nor a depth cube (compare.hpp), nor sRGB filtered (judged against the decoded
// texels themselves: cubeValues), nor a compressed cube (block_judge.hpp).
bool packedIds(const ProbeSetup& setup) {
  return setup.format != TexelFormat::Rgba32f && !isDepthFormat(setup.format) &&
         !isCompressedFormat(setup.format) &&
         !(filtersLinear(setup) && !filtersAsIds(setup.format));
}
// A NEAREST lookup of a compressed cube: judged by the texels it decodes as (block_judge.hpp).
bool blockTexel(const ProbeSetup& setup) {
  return isCompressedFormat(setup.format) && !filtersLinear(setup);
}

// A LINEAR readback is the blend of ids it stands for (filteredIds), judged with the format's
// resolution added to the tiers (JudgeOptions::forSetup).
template <typename Fn>
auto asRgba32f(const ProbeSetup& setup, const glm::vec4* out, Fn&& fn) {
  glm::vec4 ids[2];  // the lookup's texel; gather's two components' taps
  const bool blend = filtersLinear(setup);
  for (int k = 0; k < outputVec4s(setup.kind); ++k)
    ids[k] = blend ? filteredIds(out[k], setup.format) : canonicalTexel(out[k], setup.format);
  ProbeSetup plain = setup;
  plain.format = TexelFormat::Rgba32f;
  return fn(plain, ids);
}

// Whether the sample's readback names its cube map array layer (array_judge.hpp): every array
// but the compare probes', which compare against the case's one layer (compare_judge.cpp).
bool plainCubeOf(const ProbeSetup& setup) {
  return setup.cubeLayers > 0 && !compares(setup.kind);
}

// A cube map array's sample as the plain cube's (array_judge.hpp): fn(setup, inputs, outputs,
// reading) on the setup without the array, the input without its layer coordinate (the mip
// probe's as it is: its layer coordinate is the case's), and the readback with its layer taken
// out.
template <typename Fn>
auto asPlainCube(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out, Fn&& fn) {
  const LayerReading r = readLayer(setup, in, out);
  ProbeSetup plain = setup;
  plain.cubeLayers = 0;
  plain.arrayLayer = 0.0f;
  const glm::vec4 direction(in[0].x, in[0].y, in[0].z, 0.0f);
  return fn(plain, mipmapped(setup.kind) ? in : &direction, r.plain, r);
}

// Where a sample's heat-map direction lies: its input's xyz where it has one input vec4 (the
// direction looked up), else its first output's (the vector returned); stride: the vec4s a
// sample takes there.
struct HeatSource {
  const glm::vec4* at;
  size_t stride;
};
HeatSource heatSource(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out) {
  return inputVec4s(setup.kind) == 1 ? HeatSource{in, 1}
                                     : HeatSource{out, size_t(outputVec4s(setup.kind))};
}

// The quick look at samples [b, b + m) through the row's batch look (quick_blocks.hpp).
void quickLook(const ProbeSetup& setup, std::span<const glm::vec4> inputs,
               std::span<const glm::vec4> outputs, const JudgeOptions& opt, size_t b, int m,
               QuickBlock& q) {
  std::fill(q.texels, q.texels + m, 0.0);  // only LINEAR's quick verdicts measure texels
  std::fill(q.alternative, q.alternative + m, false);
  probeJudge(setup).block(setup, &inputs[b * inputVec4s(setup.kind)],
                          &outputs[b * outputVec4s(setup.kind)], m, opt, q);
  // The heat cells of the alternatives and quality warnings, where there are any
  // (FaceHeat::add's, for the whole block).
  const bool placed =
      std::any_of(q.alternative, q.alternative + m, std::identity{}) ||
      std::find(q.verdict, q.verdict + m, uint8_t(Verdict::QualityWarning)) != q.verdict + m;
  if (!samplesCube(setup.kind) || !placed) return;
  const HeatSource h =
      heatSource(setup, &inputs[b * inputVec4s(setup.kind)], &outputs[b * outputVec4s(setup.kind)]);
  heatCells(h.at, h.stride, size_t(m), kHeatBins, q.heat);
}

// Worst first: the higher verdict rank, then the more bound units, then the earlier sample: a
// total order, so that the list and its order are the same however the samples were split
// among threads (ties of rank and units, as failures clamped to one bound unit, were kept in
// whatever order the heap left them).
bool worseThan(const WorstSample& a, const WorstSample& b) {
  const auto ka = std::make_pair(rank(a.verdict.verdict), a.verdict.boundUnits);
  const auto kb = std::make_pair(rank(b.verdict.verdict), b.verdict.boundUnits);
  return ka != kb ? ka > kb : a.index < b.index;
}
auto lessBad = [](const WorstSample& a, const WorstSample& b) { return worseThan(a, b); };

// One thread's slice: samples [begin, end).
CaseResult judgeSlice(const ProbeSetup& setup, std::span<const glm::vec4> inputs,
                      std::span<const glm::vec4> outputs, const JudgeOptions& opt, size_t begin,
                      size_t end, size_t firstIndex) {
  const size_t in = inputVec4s(setup.kind), out = outputVec4s(setup.kind);
  CaseResult r;
  r.setup = setup;
  r.samples = end - begin;
  // The worst samples, kept as a heap whose front is the least bad of them. A later sample
  // (a higher index) enters only if worse than the front by rank and units (worseThan), so
  // the front's are kept at hand (entry) while the list is full.
  std::pair<int, double> entry{-1, 0.0};
  auto couldEnterWorst = [&](const SampleVerdict& v) {
    return r.worst.size() < opt.worstCount || std::make_pair(rank(v.verdict), v.boundUnits) > entry;
  };
  // Where a kind lists alternatives, most of its samples may be (every LINEAR comparison that
  // is not exact): room for the rest of the slice at the first, so that the list never moves.
  auto addAlternative = [&](size_t s) {
    if (r.alternatives.empty()) r.alternatives.reserve(end - s);
    r.alternatives.push_back(firstIndex + s);
  };
  auto quick = std::make_unique<QuickBlock>();
  std::fill(std::begin(quick->verdict), std::end(quick->verdict), kUnsettled);
  // Exact and undefined samples the quick look settled: certain, and unable to move the maxima
  // or the worst list, so only counted (added to r at the end).
  uint64_t exact = 0, undefined = 0;
  const bool cube = samplesCube(setup.kind);
  for (size_t s = begin; s < end; ++s) {
    const glm::vec4* i = &inputs[s * in];
    const glm::vec4* o = &outputs[s * out];
    const int k = int((s - begin) % kQuickBlock);
    if (opt.quick && k == 0)
      quickLook(setup, inputs, outputs, opt, s, int(std::min<size_t>(kQuickBlock, end - s)),
                *quick);
    if (const uint8_t q = quick->verdict[k]; q != kUnsettled) {
      exact += q == uint8_t(Verdict::Exact);
      undefined += q == uint8_t(Verdict::Undefined);
      if (q == uint8_t(Verdict::Exact) || q == uint8_t(Verdict::Undefined)) continue;
      const SampleVerdict v{Verdict(q), quick->units[k], quick->ulps[k], quick->texels[k]};
      if (v.boundUnits <= r.maxBoundUnits && !couldEnterWorst(v)) {
        ++r.counts[q];
        r.maxUlps = std::max(r.maxUlps, v.ulps);
        r.maxTexels = std::max(r.maxTexels, v.texels);  // Allowed: a verdict that passed
        ++r.ulpHistogram[ulpBin(v.ulps)];
        ++r.unitHistogram[unitBin(v.boundUnits)];  // an upper bound
        if (quick->alternative[k]) {  // as the full judgement below records an Allowed one
          addAlternative(s);
          if (cube) r.heat.addCell(0, quick->heat[k]);
        } else if (v.verdict == Verdict::QualityWarning) {  // and a quality warning
          if (cube)
            r.heat.addCell(1, quick->heat[k]);
          else
            r.heat.add(1, xyz(heatSource(setup, i, o).at[0]));
        }
        continue;
      }
    }
    SampleVerdict v;
    v = judgeSample(setup, i, o, opt);
    ++r.counts[int(v.verdict)];
    if (v.verdict != Verdict::Undefined) {
      ++r.ulpHistogram[ulpBin(v.ulps)];
      ++r.unitHistogram[unitBin(v.boundUnits)];
    }
    if (v.verdict == Verdict::Exact || v.verdict == Verdict::Undefined) continue;
    if (v.alternative && v.verdict != Verdict::Fail) addAlternative(s);
    if (v.verdict != Verdict::Allowed || (cube && v.alternative)) {
      const int cls = v.verdict == Verdict::Allowed          ? 0
                      : v.verdict == Verdict::QualityWarning ? 1
                                                             : 2;
      r.heat.add(cls, xyz(heatSource(setup, i, o).at[0]));
    }
    r.maxBoundUnits = std::max(r.maxBoundUnits, v.boundUnits);
    r.maxUlps = std::max(r.maxUlps, v.ulps);
    if (v.verdict != Verdict::Fail) r.maxTexels = std::max(r.maxTexels, v.texels);
    if (v.verdict == Verdict::Fail) {
      ++r.failures[int(v.failure)];
      r.failureWorst[int(v.failure)] = std::max(r.failureWorst[int(v.failure)], v.measure);
    }
    if (opt.worstCount == 0 || !couldEnterWorst(v)) continue;
    r.worst.push_back({firstIndex + s, v, {}});
    std::push_heap(r.worst.begin(), r.worst.end(), lessBad);
    if (r.worst.size() > opt.worstCount) {
      std::pop_heap(r.worst.begin(), r.worst.end(), lessBad);
      r.worst.pop_back();
    }
    const SampleVerdict& front = r.worst.front().verdict;
    entry = {rank(front.verdict), front.boundUnits};
  }
  r.counts[int(Verdict::Exact)] += exact, r.counts[int(Verdict::Undefined)] += undefined;
  r.ulpHistogram[0] += exact, r.unitHistogram[0] += exact;
  std::sort_heap(r.worst.begin(), r.worst.end(), lessBad);
  for (WorstSample& w : r.worst) {
    const size_t s = w.index - firstIndex;
    w.detail = describeSample(setup, &inputs[s * in], &outputs[s * out], opt);
  }
  return r;
}

}  // namespace

int ulpBin(double ulps) {
  if (!(ulps < 0x1p40)) return kUlpBins - 1;
  if (ulps < 8.0) return int(ulps * 8.0);
  return std::min(kUlpBins - 1, 64 + int(std::floor(std::log2(ulps))) - 3);
}
int unitBin(double units) {
  if (!(units < 0x1p19)) return kUnitBins - 1;
  if (units < 1.0) return int(units * 128.0);
  return std::min(kUnitBins - 1, 128 + int(std::floor(std::log2(units))));
}
double ulpBinTop(int bin) {
  return bin < 64 ? (bin + 1) / 8.0 : std::ldexp(1.0, bin - 64 + 4);
}
double unitBinTop(int bin) {
  return bin < 128 ? (bin + 1) / 128.0 : std::ldexp(1.0, bin - 127);
}

void FaceHeat::add(int cls, const glm::vec3& dir) {
  if (!isDefinedDirection(dir)) return;
  const Face f = selectFace(dir);
  const FaceCoord st = faceCoord(dir, f);
  const int sb = std::clamp(int(st.s * kHeatBins), 0, kHeatBins - 1);
  const int tb = std::clamp(int(st.t * kHeatBins), 0, kHeatBins - 1);
  addCell(cls, (int(f) * kHeatBins + tb) * kHeatBins + sb);
}

void FaceHeat::addCell(int cls, int cell) {
  if (cell < 0) return;
  if (cells.empty()) cells.assign(size_t(3) * kFaceCount * kHeatBins * kHeatBins, 0);
  ++cells[size_t(cls) * kFaceCount * kHeatBins * kHeatBins + size_t(cell)];
}

void FaceHeat::merge(const FaceHeat& other) {
  if (other.cells.empty()) return;
  if (cells.empty()) {
    cells = other.cells;
    return;
  }
  for (size_t k = 0; k < cells.size(); ++k) cells[k] += other.cells[k];
}

double viewerDegrees(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                     const JudgeOptions& opt) {
  if (plainCubeOf(setup))
    return asPlainCube(setup, in, out,
                       [&](const ProbeSetup& p, const glm::vec4* i, const glm::vec4* o,
                           const LayerReading&) { return viewerDegrees(p, i, o, opt); });
  if (isCompressedFormat(setup.format)) return viewerBlockTexel(setup, in, out, opt);
  if (packedIds(setup))
    return asRgba32f(setup, out, [&](const ProbeSetup& p, const glm::vec4* o) {
      return viewerDegrees(p, in, o, opt);
    });
  return probeJudge(setup).viewer(setup, in, out, opt);
}

double setupTexelDegrees(const ProbeSetup& setup) {
  if (!samplesCube(setup.kind)) return 0.0;
  if (const auto map = parameterizationOf(setup.method))
    return texelDegrees(mapLayout(*map, setup.faceSize).texels());
  const int n = cubeSize(setup.kind, setup.faceSize);
  return texelDegrees(int64_t(kFaceCount) * n * n);
}

SampleVerdict judgeSample(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                          const JudgeOptions& opt) {
  const TexelFormat f = setup.format;
  if (blockTexel(setup)) return judgeBlockTexel(setup, in, out, opt);
  if (hasTieredDecode(f) && !filtersLinear(setup) &&
      canonicalTexel(out[0], f, true) != canonicalTexel(out[0], f)) {
    SampleVerdict v = asRgba32f(setup, out, [&](const ProbeSetup& p, const glm::vec4* o) {
      return judgeSample(p, in, o, opt);
    });
    if (v.verdict == Verdict::Exact || v.verdict == Verdict::Allowed)
      v.verdict = Verdict::QualityWarning;  // the spec tier's decode, not the strict one's
    return v;
  }
  if (plainCubeOf(setup))
    return asPlainCube(
        setup, in, out,
        [&](const ProbeSetup& p, const glm::vec4* i, const glm::vec4* o, const LayerReading& r) {
          const std::optional<SampleVerdict> wrong = layerVerdict(setup, in, r);
          const SampleVerdict asRead = judgeSample(p, i, o, opt);
          if (!wrong) return asRead;
          if (asRead.verdict != Verdict::Fail) return *wrong;  // a good lookup of another layer
          return judgeSample(p, i, r.asAllowed, opt);
        });
  if (packedIds(setup))
    return asRgba32f(setup, out, [&](const ProbeSetup& p, const glm::vec4* o) {
      return judgeSample(p, in, o, opt);
    });
  return probeJudge(setup).judge(setup, in, out, opt);
}

std::string describeSample(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                           const JudgeOptions& opt) {
  if (blockTexel(setup)) return describeBlockTexel(setup, in, out, opt);
  if (plainCubeOf(setup))
    return asPlainCube(
        setup, in, out,
        [&](const ProbeSetup& p, const glm::vec4* i, const glm::vec4* o, const LayerReading& r) {
          return describeLayer(setup, in, r) + describeSample(p, i, o, opt);
        });
  if (packedIds(setup))
    return asRgba32f(setup, out, [&](const ProbeSetup& p, const glm::vec4* o) {
      return fmt::format("{} ({}, {}, {}, {}) as ", formatName(setup.format), out[0].x, out[0].y,
                         out[0].z, out[0].w) +
             describeSample(p, in, o, opt);
    });
  return probeJudge(setup).describe(setup, in, out, opt);
}

CaseResult judgeCase(const ProbeSetup& setup, std::span<const glm::vec4> inputs,
                     std::span<const glm::vec4> outputs, const JudgeOptions& opt, size_t firstIndex,
                     unsigned threads) {
  const auto start = std::chrono::steady_clock::now();
  const size_t samples = inputs.size() / inputVec4s(setup.kind);
  threads = std::max(1u, std::min<unsigned>(threads, unsigned(samples / 4096 + 1)));
  std::vector<CaseResult> parts(threads);
  std::vector<std::thread> workers;
  auto slice = [&](unsigned t) {
    parts[t] = judgeSlice(setup, inputs, outputs, opt, samples * t / threads,
                          samples * (t + 1) / threads, firstIndex);
  };
  for (unsigned t = 1; t < threads; ++t) workers.emplace_back(slice, t);
  slice(0);
  for (std::thread& w : workers) w.join();
  CaseResult r = std::move(parts[0]);
  for (unsigned t = 1; t < threads; ++t) r.merge(std::move(parts[t]), opt.worstCount);
  r.oracleSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

void CaseResult::merge(CaseResult&& part, size_t worstCount) {
  samples += part.samples;
  for (int v = 0; v < kVerdictCount; ++v) counts[v] += part.counts[v];
  maxBoundUnits = std::max(maxBoundUnits, part.maxBoundUnits);
  maxUlps = std::max(maxUlps, part.maxUlps);
  maxTexels = std::max(maxTexels, part.maxTexels);
  for (int f = 0; f < kFailureCount; ++f) {
    failures[f] += part.failures[f];
    failureWorst[f] = std::max(failureWorst[f], part.failureWorst[f]);
  }
  nondeterministic += part.nondeterministic;
  positionDependent += part.positionDependent;
  for (int b = 0; b < kUlpBins; ++b) ulpHistogram[b] += part.ulpHistogram[b];
  for (int b = 0; b < kUnitBins; ++b) unitHistogram[b] += part.unitHistogram[b];
  heat.merge(part.heat);
  // Parts arrive in sample order (slices, chunks, steps), so the list stays ascending.
  alternatives.insert(alternatives.end(), part.alternatives.begin(), part.alternatives.end());
  for (WorstSample& w : part.worst) worst.push_back(std::move(w));
  std::stable_sort(worst.begin(), worst.end(), lessBad);
  if (worst.size() > worstCount) worst.resize(worstCount);
  driver.add(part.driver);
  oracleSeconds += part.oracleSeconds;
  harnessSeconds += part.harnessSeconds;
  wallSeconds += part.wallSeconds;
}

std::string CaseResult::summary() const {
  std::string counted;
  for (int v = 0; v < kVerdictCount; ++v)
    counted += fmt::format("{}{} {}", v ? ", " : "", verdictName(Verdict(v)), counts[v]);
  return fmt::format(
      "{}/{}/{}: {} samples: {}; worst {:.3g} bound units, {:.3g} ULP; driver {:.1f} ms "
      "(upload {:.1f}, execute {:.1f}, readback {:.1f}; set-up {:.1f}), oracle {:.1f} ms",
      probeName(setup.kind), stageName(setup.stage), cubeSize(setup.kind, setup.faceSize), samples,
      counted, maxBoundUnits, maxUlps, driver.total() * 1e3, driver.upload * 1e3,
      driver.execute * 1e3, driver.readback * 1e3, driver.setup * 1e3, oracleSeconds * 1e3);
}

std::string_view failureName(Failure f) {
  static constexpr std::string_view kNames[kFailureCount] = {
      "none",           "wrong-face",      "wrong-texel", "not-a-texel",   "nan-or-inf",
      "wrong-tir-side", "beyond-bound",    "unfiltered",  "seams-off",     "wrong-level",
      "unblended",      "base-level-only", "wrong-lod",   "wrong-compare", "wrong-layer",
      "wrap-ignored",   "wrap-applied"};
  return kNames[int(f)];
}

std::string failureParts(const std::array<uint64_t, kFailureCount>& count,
                         const std::array<double, kFailureCount>& worst) {
  std::vector<std::string> parts;
  auto part = [&](Failure f, const char* text) {
    if (const uint64_t n = count[int(f)])
      parts.push_back(fmt::format(fmt::runtime(text), n, worst[int(f)]));
  };
  part(Failure::WrongFace, "{} wrong face (up to {:.3g} degrees from the direction)");
  part(Failure::WrongTexel, "{} wrong texel (up to {:.3g} texels from the exact coordinate)");
  part(Failure::NotATexel, "{} not a value of the cube map");
  part(Failure::NanInf, "{} NaN or Inf results");
  part(Failure::WrongTirSide, "{} on the wrong side of total internal reflection");
  part(Failure::BeyondBound, "{} beyond the bound (worst {:.3g} bound units)");
  part(Failure::Unfiltered,
       "{} one texel returned where LINEAR blends (up to {:.3g} texels from the blend)");
  part(Failure::SeamsOff,
       "{} filtered as without seamless filtering (up to {:.3g} bound units beyond it)");
  part(Failure::WrongLevel, "{} wrong mip level (up to {:.3g} levels from the allowed ones)");
  part(Failure::Unblended,
       "{} one level returned where LINEAR between levels blends two (up to {:.3g} levels off)");
  part(Failure::BaseLevelOnly,
       "{} the base level returned where lambda selects a smaller one (up to {:.3g} levels)");
  part(Failure::WrongLod, "{} wrong lambda' queried (up to {:.3g} levels from the allowed ones)");
  part(Failure::WrongCompare,
       "{} a depth comparison no allowed texel gives (up to {:.3g} from the allowed results)");
  part(Failure::WrongLayer,
       "{} a cube map array layer the coordinate cannot select (up to {:.3g} layers off)");
  part(Failure::WrapIgnored,
       "{} filtered as CLAMP_TO_EDGE where the wrap mode applies within the face (up to {:.3g} "
       "bound units beyond it)");
  part(Failure::WrapApplied,
       "{} the wrap mode applied within the face of a seamless cube, which ignores it (up to "
       "{:.3g} bound units beyond the bound)");
  return fmt::format("{}", fmt::join(parts, ", "));
}

std::string CaseResult::headline() const {
  const uint64_t fails = count(Verdict::Fail);
  if (fails == 0) return fmt::format("worst {:.3g} bound units", maxBoundUnits);
  return fmt::format("{} of {} samples fail: {}", fails, samples,
                     failureParts(failures, failureWorst));
}

std::string CaseResult::report() const {
  std::string out = summary();
  for (const WorstSample& w : worst)
    out += fmt::format("\n  sample {} [{}, {:.3g} bound units]: {}", w.index,
                       verdictName(w.verdict.verdict), w.verdict.boundUnits, w.detail);
  return out;
}

}  // namespace envmap
