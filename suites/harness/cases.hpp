// Named cases: what the suites and `envmap-conform run` execute. A case is a probe setup and
// its inputs: a random stream (generators.hpp), or an explicit, deterministic list aimed where
// implementations disagree (hard_cases.cpp). A sweep's inputs come in steps that approach one
// failure point; each step is judged on its own, so the results chart error against distance.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "envmap/driver.hpp"
#include "judge.hpp"

namespace envmap {

struct SweepStep {
  double distance;  // to the failure point, in the case's distanceUnit
  size_t first, count;
};

struct CaseInputs {
  std::vector<glm::vec4> inputs;  // the probe's layout (probe.hpp)
  std::vector<SweepStep> steps;   // empty unless a sweep
};

struct CaseSpec {
  std::string name;           // "lookup/face-edges", unique
  ProbeSetup setup;           // the stage is chosen per run
  std::string what;           // one line for people
  std::string distanceUnit;   // sweeps: what SweepStep::distance measures
  bool characterize = false;  // the spec leaves these inputs undefined: record, never judge
  size_t randomSamples = 0;   // > 0: a random stream of this many samples, else inputs()
  std::function<CaseInputs()> inputs;
};

// Every case the suite runs by default; random cases take `randomSamples` samples each.
std::vector<CaseSpec> defaultCases(size_t randomSamples);

// The hard cases alone (hard_cases.cpp).
std::vector<CaseSpec> hardCases();
// The mipmapped cube's cases (mip_cases.cpp): lod/, grad/, mip/, bias/ and query-lod/.
std::vector<CaseSpec> mipCases();
// textureGather's cases (gather_cases.cpp): gather/.
std::vector<CaseSpec> gatherCases();
// Depth comparison's cases (compare_cases.cpp): compare/.
std::vector<CaseSpec> compareCases();
// Wrap modes on the seamless cube (wrap_cases.cpp): wrap/.
std::vector<CaseSpec> wrapCases();
// Cube map arrays (array_cases.cpp): array/.
std::vector<CaseSpec> arrayCases();
// Texel formats (format_cases.cpp): format/.
std::vector<CaseSpec> formatCases();

// Running the same samples a second time in reverse order: any sample whose bits differ is
// either nondeterministic (it differs again when run a third time in the original order) or
// position-dependent (it does not). The first few differing samples are kept as evidence.
struct Repetition {
  uint64_t samples = 0, nondeterministic = 0, positionDependent = 0;
  std::vector<std::string> evidence;
};
// `out` is what the driver returned for `in` in order.
Repetition checkRepetition(Driver& driver, const ProbeSetup& setup, std::span<const glm::vec4> in,
                           std::span<const glm::vec4> out);
// Random cases check repetition on their first samples, at most this many.
constexpr size_t kRepetitionSamples = size_t(1) << 16;

// Runs `spec` on `driver` at `stage`, from fresh state (Driver::freshState): random cases stream
// (stream.hpp); explicit ones run as one batch, judged step by step for a sweep, or characterized:
// what came back, summarized. Every case then checks repetition (checkRepetition). Random cases
// draw from stream seed + probe kind.
CaseResult runCase(Driver& driver, const CaseSpec& spec, Stage stage, const JudgeOptions& opt,
                   uint64_t seed = 0x5eed);

}  // namespace envmap
