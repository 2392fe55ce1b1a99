// `envmap-conform probe` against the driver(s) of this executable: a user asking a driver
// about a few directions gets the driver's own answers, one row per input line, in order.
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "envmap/driver.hpp"
#include "stream.hpp"

namespace envmap {
namespace {

using test::runCli;

class ProbeCliTest : public testing::TestWithParam<std::tuple<std::string, std::string>> {
 protected:
  void SetUp() override {
    DriverStart start = createDriver(driver());
    if (!start.driver) GTEST_SKIP() << "driver " << driver() << ": " << start.reason;
  }
  std::string driver() const { return std::get<0>(GetParam()); }
  std::string probe(const std::string& kind, const std::string& input, int size = 64,
                    const std::string& options = "") {
    const test::CliRun r =
        runCli(fmt::format("probe --driver {} --probe {} --stage {} --size {} {} -", driver(), kind,
                           std::get<1>(GetParam()), size, options),
               input);
    EXPECT_EQ(r.status, 0) << r.err;
    return r.out;
  }
};

// Directions away from every texel boundary and face edge, so exactly one answer is right.
TEST_P(ProbeCliTest, Lookup) {
  EXPECT_EQ(probe("lookup", "-4 3 -1\n0.1 0.2 1\n", 8),
            "x,y,z,face,i,j\n-4,3,-1,-X,3,1\n0.1,0.2,1,+Z,4,3\n");
}

TEST_P(ProbeCliTest, Faces) {
  EXPECT_EQ(probe("faces", "-4 3 -1\n0.1 -2 0.3\n"),
            "x,y,z,face,i,j\n-4,3,-1,-X,0,0\n0.1,-2,0.3,-Y,0,0\n");
}

TEST_P(ProbeCliTest, ReflectAndRefract) {
  EXPECT_EQ(probe("reflect", "1 -1 0  0 1 0\n"),
            "ix,iy,iz,nx,ny,nz,rx,ry,rz\n1,-1,0,0,1,0,1,1,0\n");
  EXPECT_EQ(
      probe("refract", "0.9 -0.1 0  0 1 0  1.5\n0 -1 0  0 1 0  0.5\n"),
      "ix,iy,iz,nx,ny,nz,eta,tx,ty,tz\n0.9,-0.1,0,0,1,0,1.5,0,0,0\n0,-1,0,0,1,0,0.5,0,-1,0\n");
}

TEST_P(ProbeCliTest, EnvmapReflect) {
  // R = (0.2, 1, 0.1) exactly: +Y, s = 0.6, t = 0.55 on a 64 x 64 face.
  EXPECT_EQ(probe("envmap-reflect", "0.2 -1 0.1  0 1 0\n"),
            "ix,iy,iz,nx,ny,nz,rx,ry,rz,face,i,j\n"
            "0.2,-1,0.1,0,1,0,0.200000003,1,0.100000001,+Y,38,35\n");
}

std::string name(const testing::TestParamInfo<ProbeCliTest::ParamType>& info) {
  std::string n = std::get<0>(info.param) + "_" + std::get<1>(info.param);
  for (char& c : n)
    if (c == '-') c = '_';
  return n;
}

// `judge` on what `probe` printed: every probe's readbacks from this driver pass; each
// deliberately altered row is caught and named by its line.
TEST_P(ProbeCliTest, JudgeTakesWhatProbePrintedAndCatchesAlteredRows) {
  const std::string directions = "-4 3 -1\n0.1 0.2 1\n-0.2 -0.9 0.4\n";
  const std::string pairs = "0.2 -1 0.1  0 1 0\n-0.6 -0.8 0  0 1 0\n0.3 0.4 -0.866  0 0 1\n";
  const std::string refracting =
      "0.2 -1 0.1  0 1 0  0.75\n-0.6 -0.8 0  0 1 0  1.5\n0.9 -0.1 0  0 1 0  1.5\n";
  // LESS_OR_EQUAL: 0.3 <= the depth of -Y's texel, 0 <= any, 1 <= none but the deepest.
  const std::string references = "-4 3 -1 0.9\n0.1 0.2 1 0\n-0.2 -0.9 0.4 0.3\n";
  // A cube map array of 3: the layer coordinate after the direction (layer 2, 1, 0).
  const std::string onLayers = "-4 3 -1 2\n0.1 0.2 1 1.4\n-0.2 -0.9 0.4 0.2\n";
  struct Probe {
    const char* name;
    const std::string& input;
    std::string alter, to;     // the text in the last row to replace, and its replacement
    std::string options = "";  // for probe and judge alike
  };
  const Probe probes[] = {
      {"lookup", directions, "-Y", "+Y"},
      {"faces", directions, "-Y", "+X"},
      {"reflect", pairs, "0.866", "0.9"},
      {"refract", refracting, ",0,0,0", ",0,0.5,0"},
      {"envmap-reflect", pairs, "+Z", "-Z"},
      {"envmap-refract", refracting, ",0,0,0,", ",0,0.5,0,"},
      {"linear", directions, ",1\n", ",0.5\n"},
      {"linear-corners", directions, ",1\n", ",0.5\n"},
      {"compare", references, ",0.3,1,", ",0.3,0,"},
      {"lookup", onLayers, ",1\n", ",2\n", "--layers 3"},  // layer 1 read
      {"linear", onLayers, ",1\n", ",2\n", "--layers 3"},
      {"compare", references, ",0.3,1,", ",0.3,0,", "--layers 2 --array-layer 1"},
      // A compressed cube's readback, raw: -Y's alpha (40 * 3 + 40) / 255 made +Y's.
      {"lookup", directions, ",0.627451003\n", ",0.470588237\n", "--format bc7"}};
  const std::string dir = testing::TempDir();
  for (const Probe& p : probes) {
    // Where the driver (or the stage) offers no cube map array, probe says so (exit 3).
    if (!p.options.empty() &&
        runCli(fmt::format("probe --driver {} --probe {} --stage {} --size 8 {} -", driver(),
                           p.name, std::get<1>(GetParam()), p.options),
               p.input)
                .status == 3)
      continue;
    const std::string csv = probe(p.name, p.input, 8, p.options);
    const std::string file = fmt::format("{}judge_{}_{}.csv", dir, p.name, getpid());
    std::ofstream(file) << csv;
    const test::CliRun ok =
        runCli(fmt::format("judge --probe {} --size 8 {} --summary '{}'", p.name, p.options, file));
    EXPECT_EQ(ok.status, 0) << p.name << ": " << ok.out << ok.err << csv;
    // Alter the last row (line 4 of the file: the header is line 1).
    std::string bad = csv;
    const size_t last = bad.rfind('\n', bad.size() - 2) + 1;
    const size_t at = bad.find(p.alter, last);
    ASSERT_NE(at, std::string::npos) << p.name << ": " << p.alter << " in " << bad.substr(last);
    bad.replace(at, p.alter.size(), p.to);
    std::ofstream(file) << bad;
    const test::CliRun caught =
        runCli(fmt::format("judge --probe {} --size 8 {} '{}'", p.name, p.options, file));
    EXPECT_EQ(caught.status, 1) << p.name << ": " << caught.out << caught.err;
    EXPECT_NE(caught.out.find("\n4,fail,"), std::string::npos) << p.name << ": " << caught.out;
    EXPECT_EQ(caught.out.find("\n2,fail,"), std::string::npos) << p.name << ": " << caught.out;
  }
}

INSTANTIATE_TEST_SUITE_P(Cli, ProbeCliTest,
                         testing::Combine(testing::Values(ENVMAP_DRIVERS),
                                          testing::Values("fragment", "compute")),
                         name);

}  // namespace
}  // namespace envmap

namespace envmap {
namespace {

// `bench` on this driver: a record per (probe, stage) in the JSON file, with every field.
TEST(BenchCli, WritesOneRecordPerCase) {
  const std::string driver = ENVMAP_DRIVERS;
  DriverStart start = createDriver(driver);
  if (!start.driver) GTEST_SKIP() << "driver " << driver << ": " << start.reason;
  start.driver.reset();
  const std::string json =
      testing::TempDir() + "envmap_bench_" + std::to_string(getpid()) + ".json";
  const test::CliRun r = test::runCli(fmt::format(
      "bench --driver {} --probe lookup reflect --stage compute --samples 70000 --repeats 2 "
      "--json '{}'",
      driver, json));
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream file(json);
  const nlohmann::json records = nlohmann::json::parse(file);
  ASSERT_EQ(records.size(), 2u);
  for (const auto& rec : records) {
    for (const char* key : {"driver", "probe", "stage", "samples", "driver_s", "oracle_s",
                            "harness_s", "total_s", "verified_per_s", "peak_rss_mib"})
      EXPECT_TRUE(rec.contains(key)) << key;
    EXPECT_EQ(rec["samples"], 70000);
    EXPECT_EQ(rec["fails"], 0);
    EXPECT_GT(rec["driver_s"].get<double>(), 0.0);
    EXPECT_NEAR(rec["verified_per_s"].get<double>(), 70000 / rec["total_s"].get<double>(), 1.0);
  }
  EXPECT_EQ(records[1]["probe"], "reflect");
}

// bench --serial: the chunks judged one after the other, each alone, give the very case the
// overlapped run gives (compare-linear: its alternatives listed too, ascending over an odd
// number of chunks, whose last two once arrived out of order).
TEST(BenchCli, SerialJudgingGivesTheSameCase) {
  DriverStart start = createDriver(ENVMAP_DRIVERS);
  if (!start.driver) GTEST_SKIP() << "driver " << ENVMAP_DRIVERS << ": " << start.reason;
  StreamPlan plan;
  plan.setup = {ProbeKind::CompareLinear, Stage::Compute, 64};
  plan.setup.format = TexelFormat::D32f;
  if (auto why = start.driver->unsupported(plan.setup)) GTEST_SKIP() << *why;
  plan.samples = 5000, plan.chunk = 1024;
  plan.judge = JudgeOptions::forDriver(start.driver->identity());
  const CaseResult overlapped = verifyStream(*start.driver, plan);
  plan.serial = true;
  const CaseResult serial = verifyStream(*start.driver, plan);
  EXPECT_EQ(serial.samples, 5000u);
  EXPECT_EQ(serial.counts, overlapped.counts);
  EXPECT_EQ(serial.digest, overlapped.digest);
  EXPECT_EQ(serial.alternatives, overlapped.alternatives);
  EXPECT_FALSE(serial.alternatives.empty());
  EXPECT_TRUE(std::is_sorted(overlapped.alternatives.begin(), overlapped.alternatives.end()));
  EXPECT_EQ(serial.unitHistogram, overlapped.unitHistogram);
}

}  // namespace
}  // namespace envmap
