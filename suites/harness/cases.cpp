#include "cases.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <thread>

#include <fmt/format.h>

#include "generators.hpp"
#include "stream.hpp"

namespace envmap {
namespace {

CaseSpec randomCase(ProbeKind kind, int size, size_t samples, bool seamless = true) {
  CaseSpec c;
  c.name = fmt::format("random/{}-{}{}", probeName(kind), size, seamless ? "" : "-non-seamless");
  c.setup = {kind, Stage::Fragment, size, seamless};
  c.what =
      "directions uniform on the sphere; refraction sweeps the seed's materials and eta 0.25-4";
  c.randomSamples = samples;
  return c;
}

bool finite(const glm::vec4& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

// What an undefined case returned: counts of each kind of answer, the most common ones named.
std::vector<std::string> characterization(const ProbeSetup& setup, std::span<const glm::vec4> out) {
  const size_t per = outputVec4s(setup.kind);
  const int size = cubeSize(setup.kind, setup.faceSize);
  std::map<std::string, uint64_t> seen;
  for (size_t s = 0; s < out.size() / per; ++s) {
    const glm::vec4& v = out[s * per + per - 1];  // the texel where there is one, else the vector
    std::string what;
    if (compares(setup.kind)) {
      what = fmt::format("comparison {}", v.x);
    } else if (samplesCube(setup.kind) && !filtersLinear(setup.kind)) {
      const std::optional<Texel> t = decodeTexel(setup.kind, v, size);
      what = t ? fmt::format("texel {}({}, {})", faceName(t->face), t->i, t->j) : "not a texel";
    } else {
      what = std::isnan(v.x) || std::isnan(v.y) || std::isnan(v.z) ? "NaN"
             : !finite(v)                                          ? "Inf"
             : v.x == 0.0f && v.y == 0.0f && v.z == 0.0f           ? "zero vector"
                                                                   : "finite vector";
    }
    ++seen[what];
  }
  std::vector<std::pair<uint64_t, std::string>> ranked;
  for (const auto& [what, n] : seen) ranked.emplace_back(n, what);
  std::sort(ranked.rbegin(), ranked.rend());
  std::vector<std::string> notes;
  for (size_t k = 0; k < ranked.size() && k < 6; ++k)
    notes.push_back(
        fmt::format("returned {}: {} of {}", ranked[k].second, ranked[k].first, out.size() / per));
  return notes;
}

// A repetition's outcome into the case's result: counts and notes.
void record(const Repetition& rep, CaseResult& r) {
  r.nondeterministic = rep.nondeterministic;
  r.positionDependent = rep.positionDependent;
  if (rep.nondeterministic)
    r.notes.push_back(fmt::format("NOT deterministic: {} of {} samples changed when run again",
                                  rep.nondeterministic, rep.samples));
  else if (rep.positionDependent)
    r.notes.push_back(fmt::format(
        "position-dependent: {} of {} samples came back with other bits at another position in "
        "the batch (in reverse order, or the same input elsewhere in it), the same bits when run "
        "again in the same order; legal (GLSL 4.60 §4.8) unless the shader declares it precise "
        "(§4.8.2); each sample is judged at every position it was seen",
        rep.positionDependent, rep.samples));
  else
    r.notes.push_back(fmt::format(
        "deterministic: all {} bit-identical run again in reverse sample order", rep.samples));
  for (const std::string& e : rep.evidence) r.notes.push_back(e);
}

std::string vec4Text(const glm::vec4& v) {
  return fmt::format("({:.9g}, {:.9g}, {:.9g}, {:.9g})", v.x, v.y, v.z, v.w);
}

std::string outputText(std::span<const glm::vec4> out, size_t sample, size_t per) {
  std::string text;
  for (size_t k = 0; k < per; ++k) text += vec4Text(out[sample * per + k]);
  return text;
}

bool sameBits(std::span<const glm::vec4> a, size_t i, std::span<const glm::vec4> b, size_t j,
              size_t per) {
  return std::memcmp(&a[i * per], &b[j * per], per * sizeof(glm::vec4)) == 0;
}

// Samples whose output bits differ between run `a` and run `b` (sample s sat at position s in
// `a` and at position(s) in `b`), flagged; the first few described as evidence.
template <typename Position>
uint64_t differing(const ProbeSetup& setup, std::span<const glm::vec4> in,
                   std::span<const glm::vec4> a, std::span<const glm::vec4> b, Position position,
                   const char* what, std::vector<bool>& flagged,
                   std::vector<std::string>& evidence) {
  const size_t inPer = inputVec4s(setup.kind), outPer = outputVec4s(setup.kind);
  uint64_t n = 0;
  for (size_t s = 0; s < a.size() / outPer; ++s) {
    if (sameBits(a, s, b, s, outPer)) continue;
    flagged[s] = true;
    if (++n > 4) continue;
    evidence.push_back(fmt::format("sample {} (input {}): {} at position {}, {} at position {} {}",
                                   s, vec4Text(in[s * inPer]), outputText(a, s, outPer), s,
                                   outputText(b, s, outPer), position(s), what));
  }
  return n;
}

// Samples whose input bits equal an earlier sample's in the same batch and whose output bits do
// not (the same input at two positions of one run), flagged; the first few as evidence. The
// samples are sorted by their input bits (stable: each group's first is its earliest sample),
// so nothing is allocated per sample.
uint64_t differingTwins(const ProbeSetup& setup, std::span<const glm::vec4> in,
                        std::span<const glm::vec4> out, std::vector<bool>& flagged,
                        std::vector<std::string>& evidence) {
  const size_t inPer = inputVec4s(setup.kind), outPer = outputVec4s(setup.kind);
  const size_t bytes = inPer * sizeof(glm::vec4);
  std::vector<size_t> order(in.size() / inPer);
  std::iota(order.begin(), order.end(), size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return std::memcmp(&in[a * inPer], &in[b * inPer], bytes) < 0;
  });
  std::vector<std::pair<size_t, size_t>> twins;  // (sample, the earliest with its input)
  for (size_t k = 1, first = order.empty() ? 0 : order[0]; k < order.size(); ++k) {
    const size_t s = order[k];
    if (std::memcmp(&in[s * inPer], &in[first * inPer], bytes) != 0) {
      first = s;
      continue;
    }
    if (!sameBits(out, first, out, s, outPer)) twins.emplace_back(s, first);
  }
  std::sort(twins.begin(), twins.end());  // evidence in sample order
  for (size_t k = 0; k < twins.size(); ++k) {
    const auto [s, first] = twins[k];
    flagged[s] = true;
    if (k < 4)
      evidence.push_back(fmt::format("input {}: {} at position {}, {} at position {} of one batch",
                                     vec4Text(in[s * inPer]), outputText(out, first, outPer), first,
                                     outputText(out, s, outPer), s));
  }
  return twins.size();
}

}  // namespace

Repetition checkRepetition(Driver& driver, const ProbeSetup& setup, std::span<const glm::vec4> in,
                           std::span<const glm::vec4> out) {
  const size_t inPer = inputVec4s(setup.kind), outPer = outputVec4s(setup.kind);
  const size_t samples = in.size() / inPer;
  // The same samples in reverse order: sample s sits at position samples - 1 - s.
  std::vector<glm::vec4> rin(in.size()), rout(out.size()), back(out.size());
  for (size_t s = 0; s < samples; ++s)
    std::copy_n(&in[s * inPer], inPer, &rin[(samples - 1 - s) * inPer]);
  driver.run(setup, rin, rout);
  for (size_t s = 0; s < samples; ++s)
    std::copy_n(&rout[(samples - 1 - s) * outPer], outPer, &back[s * outPer]);
  Repetition r;
  r.samples = samples;
  std::vector<std::string> moved;
  std::vector<bool> flagged(samples, false), unused(samples, false);
  const uint64_t changed = differing(
      setup, in, out, back, [&](size_t s) { return samples - 1 - s; }, "in reverse order", flagged,
      moved);
  const uint64_t twins = differingTwins(setup, in, out, flagged, moved);
  if (changed == 0 && twins == 0) return r;
  // Something moved: the same order again tells nondeterminism from position dependence.
  std::vector<glm::vec4> again(out.size());
  driver.run(setup, in, again);
  r.nondeterministic = differing(
      setup, in, out, again, [](size_t s) { return s; }, "run again", unused, r.evidence);
  if (r.nondeterministic == 0) {
    r.positionDependent = uint64_t(std::count(flagged.begin(), flagged.end(), true));
    r.evidence = std::move(moved);
  }
  return r;
}

std::vector<CaseSpec> defaultCases(size_t randomSamples) {
  using K = ProbeKind;
  std::vector<CaseSpec> cases = {
      randomCase(K::Lookup, 64, randomSamples),
      randomCase(K::Lookup, 1, randomSamples),
      randomCase(K::Lookup, 256, randomSamples),
      randomCase(K::Faces, 1, randomSamples),
      randomCase(K::Reflect, 64, randomSamples),
      randomCase(K::Refract, 64, randomSamples),
      randomCase(K::EnvmapReflect, 64, randomSamples),
      randomCase(K::EnvmapRefract, 64, randomSamples),
  };
  for (CaseSpec& c : hardCases()) cases.push_back(std::move(c));
  for (CaseSpec& c : mipCases()) cases.push_back(std::move(c));
  for (CaseSpec& c : gatherCases()) cases.push_back(std::move(c));
  for (CaseSpec& c : compareCases()) cases.push_back(std::move(c));
  for (CaseSpec& c : wrapCases()) cases.push_back(std::move(c));
  for (CaseSpec& c : arrayCases()) cases.push_back(std::move(c));
  for (CaseSpec& c : formatCases()) cases.push_back(std::move(c));
  for (CaseSpec& c : uploadCases()) cases.push_back(std::move(c));
  for (CaseSpec& c : renderCases()) cases.push_back(std::move(c));
  for (CaseSpec& c : texgenCases()) cases.push_back(std::move(c));
  return cases;
}

static_assert(budgetFaceSize() == 1182, "the README states the budget's face size");

int largestFaceSize(const Capabilities& caps) {
  return std::min(budgetFaceSize(), caps.maxCubeSize);
}

ProbeSetup caseSetup(const CaseSpec& spec, Stage stage, const Capabilities& caps) {
  ProbeSetup setup = spec.setup;
  setup.stage = stage;
  if (spec.inputsAtLargest) setup.faceSize = largestFaceSize(caps);
  return setup;
}

CaseInputs caseInputs(const CaseSpec& spec, const ProbeSetup& setup) {
  return spec.inputsAtLargest ? spec.inputsAtLargest(setup.faceSize) : spec.inputs();
}

CaseResult runCase(Driver& driver, const CaseSpec& spec, Stage stage, const JudgeOptions& base,
                   uint64_t seed) {
  const ProbeSetup setup = caseSetup(spec, stage, driver.capabilities());
  const JudgeOptions opt = base.forSetup(setup);
  driver.freshState();
  if (spec.randomSamples > 0) {
    StreamPlan plan;
    plan.setup = setup;
    plan.samples = spec.randomSamples;
    plan.seed = seed + int(setup.kind);
    plan.judge = opt;
    CaseResult r = verifyStream(driver, plan);
    r.name = spec.name;
    // Repetition on the stream's first samples (up to kRepetitionSamples), not all of them.
    const std::vector<glm::vec4> in = randomInputs(
        setup.kind, std::min(spec.randomSamples, kRepetitionSamples), plan.seed, plan.etas);
    std::vector<glm::vec4> out(in.size() / inputVec4s(setup.kind) * outputVec4s(setup.kind));
    driver.run(setup, in, out);
    record(checkRepetition(driver, setup, in, out), r);
    return r;
  }
  const CaseInputs in = caseInputs(spec, setup);
  const size_t inPer = inputVec4s(setup.kind), outPer = outputVec4s(setup.kind);
  const size_t samples = in.inputs.size() / inPer;
  std::vector<glm::vec4> out(samples * outPer);
  const DriverTimings t = driver.run(setup, in.inputs, out);

  CaseResult r;
  if (spec.characterize) {
    // Undefined by the spec: what came back, and whether it comes back the same.
    r.setup = setup;
    r.samples = samples;
    r.counts[int(Verdict::Undefined)] = samples;
    r.notes = characterization(setup, out);
  } else if (in.steps.empty()) {
    r = judgeCase(setup, in.inputs, out, opt, 0, std::max(1u, std::thread::hardware_concurrency()));
  } else {
    r.setup = setup;
    for (const SweepStep& step : in.steps) {
      const auto stepIn = std::span(in.inputs).subspan(step.first * inPer, step.count * inPer);
      const auto stepOut = std::span(out).subspan(step.first * outPer, step.count * outPer);
      CaseResult part = judgeCase(setup, stepIn, stepOut, opt, step.first);
      StepResult s{step.distance, part.samples, part.counts, part.maxBoundUnits, part.maxUlps, 0};
      for (const glm::vec4& v : stepOut) s.nanOrInf += !finite(v);
      for (size_t k = 0; k < step.count; ++k)
        if (const double d = viewerDegrees(setup, &stepIn[k * inPer], &stepOut[k * outPer], opt);
            !std::isnan(d))
          s.maxDegrees = std::isnan(s.maxDegrees) ? d : std::max(s.maxDegrees, d);
      r.series.push_back(s);
      r.merge(std::move(part), opt.worstCount);
    }
  }
  r.name = spec.name;
  r.driver = t;
  record(checkRepetition(driver, setup, in.inputs, out), r);
  Digest digest;
  digest.update(out);
  r.digest = digest.h;
  if (r.maxTexels > 0.0 && !filtersLinear(setup.kind))
    r.notes.push_back(fmt::format(
        "measured coordinate precision: chose another texel up to {:.3g} texels from a boundary "
        "(2^{:.1f} of the face)",
        r.maxTexels, std::log2(r.maxTexels / cubeSize(setup.kind, setup.faceSize))));
  if (r.maxTexels > 0.0 && filtersLinear(setup.kind))
    r.notes.push_back(
        fmt::format("measured filtering precision: blend off by up to {:.3g} texels (2^{:.1f})",
                    r.maxTexels, std::log2(r.maxTexels)));
  return r;
}

}  // namespace envmap
