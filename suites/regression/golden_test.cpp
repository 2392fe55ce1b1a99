// This machine's drivers against their committed goldens (goldens/<driver>.json): a fresh run
// with the golden's options must have no regression and no missing case. Skips with the
// reason when the installed driver is not the one the golden was recorded on.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "envmap/driver.hpp"

namespace envmap {
namespace {

namespace fs = std::filesystem;

class GoldenTest : public testing::TestWithParam<std::string> {};

TEST_P(GoldenTest, NoRegressionAgainstTheGolden) {
  const std::string driver = GetParam();
  const fs::path golden = fs::path(ENVMAP_GOLDENS) / (driverFileStem(driver) + ".json");
  ASSERT_TRUE(fs::exists(golden)) << golden;
  std::ifstream in(golden);
  const nlohmann::json g = nlohmann::json::parse(in);
  {
    DriverStart start = createDriver(driver);
    if (!start.driver) GTEST_SKIP() << "driver " << driver << ": " << start.reason;
    const DriverIdentity& id = start.driver->identity();
    const nlohmann::json& want = g.at("driver");
    if (id.device != want.at("device") || id.driverVersion != want.at("driver_version"))
      GTEST_SKIP() << "installed " << id.device << " " << id.driverVersion
                   << "; the golden was recorded on " << want.at("device").get<std::string>() << " "
                   << want.at("driver_version").get<std::string>();
  }
  const fs::path out = fs::path(testing::TempDir()) /
                       fmt::format("envmap_golden_{}_{}", driverFileStem(driver), getpid());
  const auto& o = g.at("options");
  const test::CliRun run = test::runCli(fmt::format(
      "run --driver {} --no-methods --samples {} --seed {} --goldens '{}' --out '{}'", driver,
      o.at("samples").get<size_t>(), o.at("seed").get<uint64_t>(), ENVMAP_GOLDENS, out.string()));
  ASSERT_EQ(run.status, 0) << run.out << run.err;
  const test::CliRun cmp = test::runCli(fmt::format("compare --baseline '{}' '{}'", golden.string(),
                                                    (out / "results.json").string()));
  std::cout << cmp.out;
  EXPECT_EQ(cmp.status, 0) << cmp.out << cmp.err;
  std::ifstream res(out / "results.json");
  const nlohmann::json counts = nlohmann::json::parse(res).at("comparisons").at(0).at("counts");
  EXPECT_EQ(counts.at("regressed"), 0);
  EXPECT_EQ(counts.at("missing"), 0);
  EXPECT_EQ(counts.at("unchanged").get<size_t>() + counts.at("changed").get<size_t>() +
                counts.at("fixed").get<size_t>(),
            g.at("cases").size());
  RecordProperty("changed_within_tolerance", std::to_string(counts.at("changed").get<size_t>()));
}

INSTANTIATE_TEST_SUITE_P(Goldens, GoldenTest,
                         testing::Values("gl-osmesa", "gl-egl/llvmpipe", "gles-egl/llvmpipe",
                                         "vulkan/lavapipe", "vulkan/swiftshader", "gl-egl/zink",
                                         "gles-egl/zink", "gl-egl/softpipe",
                                         "vulkan/lavapipe+brilinear", "vulkan/lavapipe+rho-approx",
                                         "vulkan/lavapipe+no-quad-lod"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '-' || c == '/' || c == '+') c = '_';
                           return n;
                         });

}  // namespace
}  // namespace envmap
