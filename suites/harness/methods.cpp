#include "methods.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "generators.hpp"

namespace envmap {

std::vector<ProbeSetup> methodSetups() {
  std::vector<ProbeSetup> out;
  for (ProbeKind kind : {ProbeKind::Reflect, ProbeKind::Refract, ProbeKind::Lookup})
    for (int m = 0; m < kMethodCount; ++m)
      // The fixed-function methods draw a point a sample (texgen cases, texgen_cases.cpp): their
      // speed would be the probe's, not the method's.
      if (methodApplies(kind, Method(m)) && !fixedFunction(Method(m)))
        out.push_back({kind, Stage::Fragment, kMethodFaceSize, true, Method(m)});
  for (int size : {8, 512})
    out.push_back({ProbeKind::Lookup, Stage::Fragment, size, true, Method::Builtin});
  for (TexelFormat f : {TexelFormat::Rgba16f, TexelFormat::Rgb10a2, TexelFormat::Rgba8})
    out.push_back({ProbeKind::Lookup, Stage::Fragment, kMethodFaceSize, true, Method::Builtin, f});
  for (bool seamless : {true, false})
    out.push_back({ProbeKind::Linear, Stage::Fragment, kMethodFaceSize, seamless});
  // textureGrad of the full chain, NEAREST and LINEAR between levels: the level of detail's
  // speed and accuracy (the variants of a driver's sampler differ here: driverVariants()).
  for (bool linear : {false, true}) {
    ProbeSetup m{ProbeKind::Mip, Stage::Fragment, kMethodFaceSize, true, Method::Grad};
    m.mip = {fullChain(kMethodFaceSize), 0, 1000, -1000.0f, 1000.0f, linear};
    out.push_back(m);
  }
  return out;
}

std::string methodLabel(const ProbeSetup& setup) {
  std::string name(setup.kind == ProbeKind::Linear ? "linear" : methodName(setup.method));
  if (setup.kind == ProbeKind::Linear && !setup.seamless) name += "-non-seamless";
  if (mipmapped(setup.kind)) name += setup.mip.linear ? "-mip-linear" : "-mip-nearest";
  if (setup.faceSize != kMethodFaceSize && samplesCube(setup.kind))
    name += "-" + std::to_string(setup.faceSize);
  if (setup.format != TexelFormat::Rgba32f) name += "-" + std::string(formatName(setup.format));
  return name;
}

std::string operationOf(ProbeKind kind) {
  return kind == ProbeKind::Lookup || kind == ProbeKind::Linear
             ? "lookup"
             : std::string(probeName(kind));  // mip: "mip"
}

OrderStats orderStats(std::vector<double>& v) {
  // The nearest-rank q-quantile: the ceil(q n)-th smallest (NaN counts as the largest). NaNs go
  // to the end first; each rank, larger than the one before, is then selected among the
  // numbers past the last one chosen.
  const auto numbers = std::partition(v.begin(), v.end(), [](double x) { return !std::isnan(x); });
  auto from = v.begin();
  auto quantile = [&](double q) {
    if (v.empty()) return 0.0;
    const auto k =
        v.begin() + ptrdiff_t(std::min(v.size() - 1, size_t(std::ceil(q * double(v.size()))) - 1));
    if (k >= numbers) return double(NAN);
    std::nth_element(from, k, numbers);
    from = k;
    return *k;
  };
  return OrderStats{quantile(0.5), quantile(0.99), quantile(0.999), quantile(1.0)};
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

  const JudgeOptions opt = base.forSetup(setup);  // mediump: the relaxed tier
  // Every sample judged by judgeSample (exact bound units, no upper bounds), on every core; its
  // errors kept for the order statistics.
  const size_t inPer = inputVec4s(setup.kind), outPer = outputVec4s(setup.kind);
  std::vector<double> ulps(samples), units(samples), degrees(samples);
  std::vector<uint8_t> verdicts(samples);
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> workers;
  for (unsigned t = 0; t < threads; ++t)
    workers.emplace_back([&, t] {
      for (size_t s = samples * t / threads; s < samples * (t + 1) / threads; ++s) {
        const SampleVerdict v = judgeSample(setup, &in[s * inPer], &out[s * outPer], opt);
        verdicts[s] = uint8_t(v.verdict), ulps[s] = v.ulps, units[s] = v.boundUnits;
        degrees[s] = viewerDegrees(setup, &in[s * inPer], &out[s * outPer], opt);
      }
    });
  for (std::thread& w : workers) w.join();
  uint64_t exact = 0, defined = 0, scored = 0;
  for (size_t s = 0; s < samples; ++s) {
    const Verdict v = Verdict(verdicts[s]);
    if (!std::isnan(degrees[s])) degrees[scored++] = degrees[s];
    m.fails += v == Verdict::Fail;
    m.qualityWarnings += v == Verdict::QualityWarning;
    exact += v == Verdict::Exact;
    if (v == Verdict::Undefined) continue;
    ulps[defined] = ulps[s], units[defined] = units[s];  // defined samples only, in place
    ++defined;
  }
  ulps.resize(defined), units.resize(defined), degrees.resize(scored);
  m.ulps = orderStats(ulps), m.boundUnits = orderStats(units), m.degrees = orderStats(degrees);
  m.texelDegrees = setupTexelDegrees(setup);
  if (setup.kind == ProbeKind::Lookup)
    m.mismatchRate = 1.0 - double(exact) / double(std::max<uint64_t>(1, samples));
  return m;
}

}  // namespace envmap
