// Every probe on every stage of the driver(s) this executable is built for (ENVMAP_DRIVERS),
// judged sample by sample by the oracle's acceptance sets.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>
#include <span>
#include <string>

#include <gtest/gtest.h>

#include "envmap/driver.hpp"
#include "envmap/huge_pages.hpp"
#include "generators.hpp"
#include "judge.hpp"
#include "shared_drivers.hpp"
#include "stream.hpp"

namespace envmap {
namespace {

using test::SharedDrivers;

// Samples per case: ENVMAP_SAMPLES, else 2^19.
size_t samplesPerCase() {
  const char* env = std::getenv("ENVMAP_SAMPLES");
  return env ? std::strtoull(env, nullptr, 10) : size_t(1) << 19;
}

struct ProbeCase {
  const char* name;
  ProbeKind kind;
  int faceSize;
  Method method = Method::Builtin;
  TexelFormat format = TexelFormat::Rgba32f;
};

const ProbeCase kProbes[] = {
    {"lookup64", ProbeKind::Lookup, 64},
    {"lookup1", ProbeKind::Lookup, 1},
    {"lookup256", ProbeKind::Lookup, 256},
    {"faces", ProbeKind::Faces, 1},
    {"reflect", ProbeKind::Reflect, 64},
    {"refract", ProbeKind::Refract, 64},
    {"envmap_reflect", ProbeKind::EnvmapReflect, 64},
    {"envmap_refract", ProbeKind::EnvmapRefract, 64},
    {"sphere_map", ProbeKind::Lookup, 64, Method::SphereMap},
    {"equirect", ProbeKind::Lookup, 64, Method::Equirect},
    {"dual_paraboloid", ProbeKind::Lookup, 64, Method::DualParaboloid},
    {"octahedral", ProbeKind::Lookup, 64, Method::Octahedral},
    {"reflect_float16", ProbeKind::Reflect, 64, Method::Float16},
    {"lookup_rgba16f", ProbeKind::Lookup, 64, Method::Builtin, TexelFormat::Rgba16f},
    {"lookup_rgb10a2", ProbeKind::Lookup, 64, Method::Builtin, TexelFormat::Rgb10a2},
    {"lookup_rgba8", ProbeKind::Lookup, 256, Method::Builtin, TexelFormat::Rgba8},
};

// ctest's names show the probe case by its name, not as bytes.
void PrintTo(const ProbeCase& c, std::ostream* os) {
  *os << c.name;
}

using Param = std::tuple<std::string, ProbeCase, Stage>;

class DriverProbeTest : public testing::TestWithParam<Param> {
 protected:
  void SetUp() override {
    const auto& [name, probe, stage] = GetParam();
    std::string reason;
    driver_ = SharedDrivers::get(name, reason);
    if (!driver_) GTEST_SKIP() << "driver " << name << ": " << reason;
    setup_ = {probe.kind, stage, probe.faceSize, true, probe.method, probe.format};
    if (auto why = driver_->unsupported(setup_)) GTEST_SKIP() << *why;
  }

  std::vector<glm::vec4> inputs(size_t n, uint64_t seed) const {
    static const std::vector<float> etas = iorSweep();
    return randomInputs(setup_.kind, n, seed, etas);
  }

  std::vector<glm::vec4> run(const std::vector<glm::vec4>& in) {
    std::vector<glm::vec4> out(in.size() / inputVec4s(setup_.kind) * outputVec4s(setup_.kind));
    timings_ = driver_->run(setup_, in, out);
    return out;
  }

  void withinTheSpec();
  void independentOfBatch();

  Driver* driver_ = nullptr;
  ProbeSetup setup_;
  DriverTimings timings_;
};

// Random directions judged by the acceptance sets, then the same samples' results compared
// across batch sizes and positions (one test: a driver's start-up costs more than either).
TEST_P(DriverProbeTest, WithinTheSpecAndIndependentOfBatch) {
  {
    SCOPED_TRACE("within the spec");
    withinTheSpec();
  }
  {
    SCOPED_TRACE("independent of batch size and position");
    independentOfBatch();
  }
}

void DriverProbeTest::withinTheSpec() {
  const size_t n = samplesPerCase();
  StreamPlan plan;
  plan.setup = setup_;
  plan.samples = n;
  plan.seed = 0x5eed + int(setup_.kind);
  plan.judge = JudgeOptions::forDriver(driver_->identity()).forSetup(setup_);  // float16: binary16
  const CaseResult r = verifyStream(*driver_, plan);
  std::cout << driver_->identity().device << " | " << r.summary() << "\n";
  RecordProperty("samples", std::to_string(r.samples));
  RecordProperty("driver_ms", std::to_string(r.driver.total() * 1e3));
  RecordProperty("oracle_ms", std::to_string(r.oracleSeconds * 1e3));
  RecordProperty("quality_warnings", std::to_string(r.count(Verdict::QualityWarning)));
  EXPECT_EQ(r.samples, n);
  EXPECT_EQ(r.count(Verdict::Fail), 0u) << r.report();
  // Unit directions on the sphere are all defined lookups and vectors; only a refracted zero
  // vector (total internal reflection) makes the envmap-refract lookup undefined.
  if (setup_.kind != ProbeKind::EnvmapRefract) {
    EXPECT_EQ(r.count(Verdict::Undefined), 0u);
  }
}

// A sample's result does not depend on the harness: moved across a chunk boundary or run in a
// batch of one, it is still judged within the spec (a chunk written at the wrong offset would
// fail here). Other bits at another position are legal (GLSL 4.60 §4.8; cases.hpp): counted
// and reported, not failed.
void DriverProbeTest::independentOfBatch() {
  const size_t n = 4096, per = inputVec4s(setup_.kind), outPer = outputVec4s(setup_.kind);
  const std::vector<glm::vec4> in = inputs(n, 77);
  const std::vector<glm::vec4> alone = run(in);
  const JudgeOptions judge = JudgeOptions::forDriver(driver_->identity()).forSetup(setup_);
  size_t moved = 0;
  auto check = [&](std::span<const glm::vec4> ins, std::span<const glm::vec4> outs, size_t first,
                   const char* where) {
    const CaseResult r = judgeCase(setup_, ins, outs, judge);
    EXPECT_EQ(r.count(Verdict::Fail), 0u) << where << ": " << r.report();
    for (size_t s = 0; s < ins.size() / per; ++s)
      moved += std::memcmp(&outs[s * outPer], &alone[(first + s) * outPer],
                           outPer * sizeof(glm::vec4)) != 0;
  };

  // The same samples at the end of a batch that straddles the first chunk boundary.
  const size_t lead = kChunkSamples - n / 2;
  std::vector<glm::vec4> big;
  big.reserve((lead + n) * per);
  for (size_t s = 0; s < lead; ++s)
    big.insert(big.end(), &in[(s % n) * per], &in[(s % n) * per] + per);
  big.insert(big.end(), in.begin(), in.end());
  const std::vector<glm::vec4> bigOut = run(big);
  check(in, std::span(bigOut).subspan(lead * outPer), 0, "across a chunk boundary");

  // One at a time.
  for (size_t s = 0; s < 8; ++s) {
    const std::vector<glm::vec4> one(&in[s * per], &in[s * per] + per);
    check(one, run(one), s, "in a batch of one");
  }
  std::cout << moved << " of " << n + 8 << " moved samples came back with other bits\n";
  RecordProperty("position_dependent", std::to_string(moved));
}

// 4M + 1 samples in one run(): the driver splits them into chunks of kChunkSamples, so its
// memory stays bounded whatever the batch, and the last, partial chunk is judged too.
// Mesa reads a variant's settings as its libraries load: after another driver has started in
// this process they would be ignored, so the variant is refused with the reason.
// This program's main (suites/test_main.cpp) asked for huge pages, so it runs again with the
// tunable set; a GLIBC_TUNABLES that names it already is the user's and stays (no second run: this
// test would start over).
TEST(HugePages, TheDriversRunWithThemAndAUsersChoiceStands) {
  if (!hugePagesApply())
    GTEST_SKIP() << "AddressSanitizer's allocator is not glibc's: preferHugePages does nothing";
  const char* now = std::getenv("GLIBC_TUNABLES");
  ASSERT_NE(now, nullptr);
  EXPECT_NE(std::string(now).find("glibc.malloc.hugetlb=1"), std::string::npos) << now;
  const std::string kept = now;
  ASSERT_EQ(setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=0", 1), 0);
  char name[] = "driver_tests";
  char* argv[] = {name, nullptr};
  preferHugePages(argv);
  EXPECT_STREQ(std::getenv("GLIBC_TUNABLES"), "glibc.malloc.hugetlb=0");
  setenv("GLIBC_TUNABLES", kept.c_str(), 1);
}

// Started without the tunable (ci/test sets it for every test, so that no test program starts
// twice), a program runs again with it: a child of this one, the tunable removed, asks for huge
// pages with the argv of the test above, and only the program started again runs that test (exit
// 0); where preferHugePages returned instead, the child ends 3.
TEST(HugePages, AProgramStartedWithoutThemRunsAgainWithThem) {
  if (!hugePagesApply())
    GTEST_SKIP() << "AddressSanitizer's allocator is not glibc's: preferHugePages does nothing";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    unsetenv("GLIBC_TUNABLES");
    char name[] = "driver_tests";
    char filter[] = "--gtest_filter=HugePages.TheDriversRunWithThemAndAUsersChoiceStands";
    char* argv[] = {name, filter, nullptr};
    preferHugePages(argv);
    _exit(3);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(Variants, RefusedInAProcessThatStartedADriver) {
  DriverStart first = createDriver("vulkan/lavapipe");
  if (!first.driver) GTEST_SKIP() << "vulkan/lavapipe: " << first.reason;
  const DriverStart second = createDriver("vulkan/lavapipe+brilinear");
  EXPECT_FALSE(second.driver);
  EXPECT_NE(second.reason.find("needs a process that has started no driver before"),
            std::string::npos)
      << second.reason;
}

TEST(LargeBatch, FourMillionLookupsInBoundedChunks) {
  const char* name = ENVMAP_DRIVERS;
  std::string reason;
  Driver* driver = SharedDrivers::get(name, reason);
  if (!driver) GTEST_SKIP() << "driver " << name << ": " << reason;
  const ProbeSetup setup{ProbeKind::Lookup, Stage::Compute, 64};
  const size_t n = (size_t(4) << 20) + 1;
  const std::vector<glm::vec4> in = randomInputs(setup.kind, n, 11);
  std::vector<glm::vec4> out(n);
  const DriverTimings t = driver->run(setup, in, out);
  CaseResult r = judgeCase(setup, in, out, JudgeOptions::forDriver(driver->identity()), 0, 2);
  r.driver = t;
  std::cout << driver->identity().device << " | " << r.summary() << "\n";
  EXPECT_EQ(r.samples, n);
  EXPECT_EQ(r.count(Verdict::Fail), 0u) << r.report();
  EXPECT_EQ(r.count(Verdict::Exact) + r.count(Verdict::Allowed), n);
}

std::string caseName(const testing::TestParamInfo<Param>& info) {
  std::string name = std::get<0>(info.param) + "_" + std::get<1>(info.param).name + "_" +
                     std::string(stageName(std::get<2>(info.param)));
  for (char& c : name)
    if (c == '-') c = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Probes, DriverProbeTest,
                         testing::Combine(testing::Values(ENVMAP_DRIVERS),
                                          testing::ValuesIn(kProbes),
                                          testing::Values(Stage::Fragment, Stage::Compute)),
                         caseName);

}  // namespace
}  // namespace envmap
