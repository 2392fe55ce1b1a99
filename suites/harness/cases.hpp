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
  // Set: the face size is each driver's largest (largestFaceSize), the inputs made for it.
  std::function<CaseInputs(int faceSize)> inputsAtLargest;
};

// The largest cube face a case runs at where it asks for the driver's largest: the driver's
// own limit (GL_MAX_CUBE_MAP_TEXTURE_SIZE, Vulkan maxImageDimensionCube) within a budget of
// kLargestFaceBytes of RGBA32F texels, 6 n^2 16 bytes (n = 1182 for 128 MiB), so that the
// default run's memory and time stay bounded on a driver that allows 16384 (25 GiB).
constexpr size_t kLargestFaceBytes = size_t(128) << 20;
constexpr int budgetFaceSize() {  // the largest n with 6 n^2 16 <= kLargestFaceBytes
  int n = 1;
  while (6 * size_t(n + 1) * size_t(n + 1) * 16 <= kLargestFaceBytes) ++n;
  return n;
}
// min(budgetFaceSize(), the driver's limit); the case's own setup holds budgetFaceSize(), the
// size it runs at on any driver that allows it (and what a record of it not yet run shows).
int largestFaceSize(const Capabilities& caps);
// The setup `spec` runs with on a driver of `caps` at `stage`: its own, the face size resolved
// where the case asks for the largest.
ProbeSetup caseSetup(const CaseSpec& spec, Stage stage, const Capabilities& caps);
// An explicit case's inputs for the setup caseSetup gave.
CaseInputs caseInputs(const CaseSpec& spec, const ProbeSetup& setup);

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
// The upload paths (probe.hpp's Upload), upload_cases.cpp.
std::vector<CaseSpec> uploadCases();
// Cubes drawn through the six cameras (probe.hpp's RenderPath), render_cases.cpp.
std::vector<CaseSpec> renderCases();
std::vector<CaseSpec> texgenCases();  // texgen_cases.cpp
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
