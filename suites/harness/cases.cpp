#include "cases.hpp"

#include <cmath>
#include <cstring>
#include <map>
#include <thread>

#include <fmt/format.h>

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
    if (samplesCube(setup.kind) && !filtersLinear(setup.kind)) {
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

}  // namespace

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
  return cases;
}

CaseResult runCase(Driver& driver, const CaseSpec& spec, Stage stage, const JudgeOptions& opt,
                   uint64_t seed) {
  ProbeSetup setup = spec.setup;
  setup.stage = stage;
  if (spec.randomSamples > 0) {
    StreamPlan plan;
    plan.setup = setup;
    plan.samples = spec.randomSamples;
    plan.seed = seed + int(setup.kind);
    plan.judge = opt;
    CaseResult r = verifyStream(driver, plan);
    r.name = spec.name;
    return r;
  }
  const CaseInputs in = spec.inputs();
  const size_t inPer = inputVec4s(setup.kind), outPer = outputVec4s(setup.kind);
  const size_t samples = in.inputs.size() / inPer;
  std::vector<glm::vec4> out(samples * outPer);
  const DriverTimings t = driver.run(setup, in.inputs, out);

  CaseResult r;
  if (spec.characterize) {
    // Undefined by the spec: what came back, and whether it comes back the same.
    std::vector<glm::vec4> again(out.size());
    driver.run(setup, in.inputs, again);
    uint64_t changed = 0;
    for (size_t s = 0; s < samples; ++s)
      changed += std::memcmp(&out[s * outPer], &again[s * outPer], outPer * sizeof(glm::vec4)) != 0;
    r.setup = setup;
    r.samples = samples;
    r.counts[int(Verdict::Undefined)] = samples;
    r.nondeterministic = changed;
    r.notes = characterization(setup, out);
    r.notes.push_back(
        changed
            ? fmt::format("NOT deterministic: {} of {} changed on a second run", changed, samples)
            : fmt::format("deterministic: all {} bit-identical on a second run", samples));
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
      r.series.push_back(s);
      r.merge(std::move(part), opt.worstCount);
    }
  }
  r.name = spec.name;
  r.driver = t;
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
