#include "methods.hpp"

#include <algorithm>
#include <thread>

#include "generators.hpp"

namespace envmap {

std::vector<ProbeSetup> methodSetups() {
  std::vector<ProbeSetup> out;
  for (ProbeKind kind : {ProbeKind::Reflect, ProbeKind::Refract, ProbeKind::Lookup})
    for (int m = 0; m < kMethodCount; ++m)
      if (methodApplies(kind, Method(m)))
        out.push_back({kind, Stage::Fragment, 64, true, Method(m)});
  return out;
}

std::string operationOf(ProbeKind kind) {
  return kind == ProbeKind::Lookup ? "lookup" : std::string(probeName(kind));
}

MethodResult measureMethod(Driver& driver, const ProbeSetup& setup, size_t samples, int repeats,
                           const JudgeOptions& base) {
  driver.freshState();
  MethodResult m;
  m.operation = operationOf(setup.kind);
  m.setup = setup;
  m.samples = samples;
  const std::vector<glm::vec4> in =
      randomInputs(setup.kind, samples, 0x3e7d + int(setup.kind), iorSweep());
  std::vector<glm::vec4> out(samples * outputVec4s(setup.kind));
  driver.run(setup, std::span(in).first(std::min(in.size(), size_t(4096) * inputVec4s(setup.kind))),
             std::span(out).first(std::min(out.size(), size_t(4096) * outputVec4s(setup.kind))));
  std::vector<double> times;
  for (int r = 0; r < repeats; ++r) times.push_back(driver.run(setup, in, out).total());
  std::sort(times.begin(), times.end());
  m.driverSeconds = times[times.size() / 2];
  m.samplesPerSecond = double(samples) / m.driverSeconds;

  JudgeOptions opt = base.forSetup(setup);  // mediump: the relaxed tier
  opt.quick = false;
  const CaseResult r =
      judgeCase(setup, in, out, opt, 0, std::max(1u, std::thread::hardware_concurrency()));
  m.maxUlps = r.maxUlps;
  m.maxBoundUnits = r.maxBoundUnits;
  m.p999Ulps = quantile(r.ulpHistogram, 0.999, ulpBinTop);
  m.p999BoundUnits = quantile(r.unitHistogram, 0.999, unitBinTop);
  m.fails = r.count(Verdict::Fail);
  m.qualityWarnings = r.count(Verdict::QualityWarning);
  if (setup.kind == ProbeKind::Lookup)
    m.mismatchRate =
        1.0 - double(r.count(Verdict::Exact)) / double(std::max<uint64_t>(1, r.samples));
  return m;
}

}  // namespace envmap
