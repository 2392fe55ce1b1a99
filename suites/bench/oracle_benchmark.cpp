// Throughput of the oracle kernels and of judging whole readbacks, in samples per second.
// Readbacks are built on the CPU (the float32 formula, the reference texel), as a conformant
// driver would return them. Run: build/suites/oracle_benchmark [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <map>

#include "envmap/cube.hpp"
#include "envmap/linear.hpp"
#include "envmap/reference.hpp"
#include "envmap/vector_acceptance.hpp"
#include "generators.hpp"
#include "judge.hpp"

namespace envmap {
namespace {

constexpr size_t kSamples = 1 << 20;

glm::vec3 xyz(const glm::vec4& v) {
  return {v.x, v.y, v.z};
}

const std::vector<glm::vec4>& inputs(ProbeKind kind) {
  static std::map<ProbeKind, std::vector<glm::vec4>> cache;
  static const std::vector<float> etas = iorSweep();
  auto& in = cache[kind];
  if (in.empty()) in = randomInputs(kind, kSamples, 1, etas);
  return in;
}

// What a conformant driver returns: the float32 formula, the exact texel.
std::vector<glm::vec4> readback(ProbeKind kind, int size) {
  const auto& in = inputs(kind);
  std::vector<glm::vec4> out;
  for (size_t s = 0; s < kSamples; ++s) {
    if (kind == ProbeKind::Lookup) {
      const Texel t = nearestTexel(xyz(in[s]), size);
      out.emplace_back(float(t.face), float(t.i), float(t.j), 1.0f);
      continue;
    }
    if (kind == ProbeKind::Linear) {  // the exact blend, rounded
      out.emplace_back(acceptLinear(xyz(in[s]), size, true, texelIdValue, {}).exact);
      continue;
    }
    const glm::vec3 I = xyz(in[2 * s]), N = xyz(in[2 * s + 1]);
    const glm::vec3 v = kind == ProbeKind::Reflect ? reflect(I, N) : refract(I, N, in[2 * s].w).t;
    out.emplace_back(v, 0.0f);
  }
  return out;
}

void items(benchmark::State& state) {
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kSamples));
}

void BM_SelectFaceAndTexel(benchmark::State& state) {
  const auto& in = inputs(ProbeKind::Lookup);
  for (auto _ : state)
    for (size_t s = 0; s < kSamples; ++s) benchmark::DoNotOptimize(nearestTexel(xyz(in[s]), 64));
  items(state);
}

void BM_AcceptLookup(benchmark::State& state) {
  const auto& in = inputs(ProbeKind::Lookup);
  const LookupPrecision p = LookupPrecision::spec();
  for (auto _ : state)
    for (size_t s = 0; s < kSamples; ++s) benchmark::DoNotOptimize(acceptLookup(xyz(in[s]), 64, p));
  items(state);
}

void BM_ReflectBounds(benchmark::State& state) {
  const auto& in = inputs(ProbeKind::Reflect);
  const ArithmeticPrecision p = ArithmeticPrecision::spec();
  for (auto _ : state)
    for (size_t s = 0; s < kSamples; ++s)
      benchmark::DoNotOptimize(reflectBounds(xyz(in[2 * s]), xyz(in[2 * s + 1]), p));
  items(state);
}

void BM_RefractBounds(benchmark::State& state) {
  const auto& in = inputs(ProbeKind::Refract);
  const ArithmeticPrecision p = ArithmeticPrecision::spec();
  for (auto _ : state)
    for (size_t s = 0; s < kSamples; ++s)
      benchmark::DoNotOptimize(refractBounds(xyz(in[2 * s]), xyz(in[2 * s + 1]), in[2 * s].w, p));
  items(state);
}

// Judging a whole readback, as the suites and `bench` do.
void BM_JudgeCase(benchmark::State& state, ProbeKind kind) {
  const ProbeSetup setup{kind, Stage::Compute, 64};
  const auto& in = inputs(kind);
  const std::vector<glm::vec4> out = readback(kind, 64);
  const JudgeOptions opt;
  for (auto _ : state) benchmark::DoNotOptimize(judgeCase(setup, in, out, opt));
  items(state);
}

void BM_Generate(benchmark::State& state, ProbeKind kind) {
  std::vector<glm::vec4> out(kSamples * inputVec4s(kind));
  const std::vector<float> etas = iorSweep();
  for (auto _ : state) randomInputs(kind, 1, 0, etas, out);
  items(state);
}

BENCHMARK_CAPTURE(BM_Generate, lookup, ProbeKind::Lookup)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Generate, reflect, ProbeKind::Reflect)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SelectFaceAndTexel)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AcceptLookup)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReflectBounds)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RefractBounds)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_JudgeCase, lookup, ProbeKind::Lookup)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_JudgeCase, reflect, ProbeKind::Reflect)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_JudgeCase, refract, ProbeKind::Refract)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_JudgeCase, linear, ProbeKind::Linear)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace envmap

BENCHMARK_MAIN();
