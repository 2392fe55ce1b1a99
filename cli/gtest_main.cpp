// envmap-conform-gtest: every conformance case at every stage, on one driver, as one GoogleTest
// test ("lookup/corners.fragment"; "linear/seamless_random.compute": a '-' would end
// --gtest_filter's positive patterns, so it is written '_'), so that a runner built for GoogleTest
// programs (Mesa CI's gtest-runner: --gtest_list_tests, --gtest_filter, its own fractions and
// baselines) runs the suite unchanged. The same cases, seed and judging as `envmap-conform run`.
//
//   envmap-conform-gtest --driver=vulkan/lavapipe [--samples=N] [--seed=S] [gtest flags...]
//
// (or ENVMAP_DRIVER=...). The driver starts at the first test, once per process; listing starts
// none. A case the driver cannot run, or a driver that is not here, is skipped with the reason;
// a case that fails the run fails with its headline and diagnosis. Expectations are the
// runner's business (its baseline files), not this program's.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "case_run.hpp"
#include "cases.hpp"
#include "envmap/driver.hpp"
#include "envmap/huge_pages.hpp"
#include "outcome.hpp"

namespace {

using namespace envmap;

struct Settings {
  std::string driver;
  size_t samples = size_t(1) << 18;  // as `run`'s --samples
  uint64_t seed = 1;                 // as `run`'s --seed
};
Settings settings;
DriverStart started;
bool tried = false;

Driver* driver(std::string& why) {
  if (!tried) started = createDriver(settings.driver), tried = true;
  why = started.reason;
  return started.driver.get();
}

class CaseTest : public testing::Test {
 public:
  CaseTest(const CaseSpec* spec, Stage stage) : spec_(spec), stage_(stage) {}
  void TestBody() override {
    std::string why;
    Driver* d = driver(why);
    if (!d) GTEST_SKIP() << settings.driver << ": " << why;
    ProbeSetup setup = spec_->setup;
    setup.stage = stage_;
    const report::CaseRecord r = report::runCaseRecord(
        *d, *spec_, setup, JudgeOptions::forDriver(d->identity()), settings.seed);
    if (r.status == Status::Skipped) GTEST_SKIP() << r.reason;
    const std::string headline = r.reason.empty() ? r.result.headline() : r.reason;
    if (failsRun(r.status))
      ADD_FAILURE() << statusName(r.status) << ": " << headline << "\n"
                    << report::diagnose(r) << "\n"
                    << r.result.report();
    else
      std::printf("%s: %s\n", statusName(r.status).c_str(), headline.c_str());
  }

 private:
  const CaseSpec* spec_;
  Stage stage_;
};

// Takes --driver=, --samples= and --seed= off the command line (GoogleTest would refuse
// them); false with a message on a bad one.
bool takeOwnFlags(int& argc, char** argv) {
  if (const char* env = std::getenv("ENVMAP_DRIVER")) settings.driver = env;
  int kept = 1;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&](const char* flag) -> const char* {
      const std::string f = std::string(flag) + "=";
      return a.rfind(f, 0) == 0 ? argv[k] + f.size() : nullptr;
    };
    if (const char* v = value("--driver")) {
      settings.driver = v;
    } else if (const char* v = value("--samples")) {
      char* end = nullptr;
      settings.samples = std::strtoull(v, &end, 10);
      if (!*v || *end || settings.samples == 0) {
        std::fprintf(stderr, "envmap-conform-gtest: --samples=%s: not a whole number >= 1\n", v);
        return false;
      }
    } else if (const char* v = value("--seed")) {
      char* end = nullptr;
      settings.seed = std::strtoull(v, &end, 10);
      if (!*v || *end) {
        std::fprintf(stderr, "envmap-conform-gtest: --seed=%s: not a whole number\n", v);
        return false;
      }
    } else {
      argv[kept++] = argv[k];
    }
  }
  argc = kept;
  if (settings.driver.empty() || !knownDriverName(settings.driver)) {
    std::fprintf(stderr,
                 "envmap-conform-gtest: %s: give --driver=NAME (or ENVMAP_DRIVER), e.g. "
                 "vulkan/lavapipe, gl-osmesa, gl-egl/llvmpipe\n",
                 settings.driver.empty() ? "no driver" : settings.driver.c_str());
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  envmap::preferHugePages(argv);
  if (!takeOwnFlags(argc, argv)) return 2;
  testing::InitGoogleTest(&argc, argv);
  static const std::vector<CaseSpec> cases = defaultCases(settings.samples);
  static std::vector<std::string> suites;
  for (const CaseSpec& c : cases) {
    // A '-' in a name would end --gtest_filter's positive patterns: it becomes '_'.
    std::string suite = c.name;
    std::replace(suite.begin(), suite.end(), '-', '_');
    suites.push_back(suite);
  }
  for (size_t k = 0; k < cases.size(); ++k)
    for (Stage stage : {Stage::Fragment, Stage::Compute})
      testing::RegisterTest(
          suites[k].c_str(), std::string(stageName(stage)).c_str(), nullptr, nullptr, __FILE__,
          __LINE__, [k, stage]() -> testing::Test* { return new CaseTest(&cases[k], stage); });
  const int status = RUN_ALL_TESTS();
  started.driver.reset();  // before exit: Mesa tears down in its own atexit handlers
  return status;
}
