// Every probe x stage (and every method) on every Vulkan device here, under the Khronos
// validation layer with synchronization validation (ENVMAP_VULKAN_VALIDATION=1): any error the
// layer reports fails the run that caused it, so no case may end with a validation reason.
// The driver checks its messenger works before it runs anything (vulkan_driver.cpp).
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

class Validation : public testing::TestWithParam<std::string> {};

TEST_P(Validation, EveryProbeAndStageRunsWithoutAnError) {
  const std::string driver = GetParam();
  {
    DriverStart start = createDriver(driver);
    if (!start.driver) GTEST_SKIP() << "driver " << driver << ": " << start.reason;
  }
  const fs::path out = fs::path(testing::TempDir()) / fmt::format("envmap_validation_{}", getpid());
  // The random case of every probe, LINEAR seamless and not, the corner cube, every method,
  // the seed's scene, the upload paths and the cubes drawn through the six cameras.
  const test::CliRun run = test::runCli(
      fmt::format("run --driver {} --samples 4096 --method-samples 4096 --method-repeats 1 "
                  "--filter 'random/*' --filter 'linear/*-random' --filter 'linear-corners/*' "
                  "--filter 'methods/*' --filter 'scene/*' --filter 'upload/*' --filter 'render/*' "
                  "--goldens '{}' --out '{}'",
                  driver, ENVMAP_GOLDENS, out.string()),
      "", "ENVMAP_VULKAN_VALIDATION=1");
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  std::ifstream in(out / "results.json");
  const nlohmann::json results = nlohmann::json::parse(in);
  size_t ran = 0;
  for (const auto& c : results.at("cases")) {
    const std::string reason = c.at("reason");
    EXPECT_EQ(reason.find("validation"), std::string::npos) << c.at("id") << ": " << reason;
    ran += c.at("status") != "skipped";
  }
  EXPECT_GE(ran, 20u) << "every probe on both stages";
  EXPECT_FALSE(results.at("methods").empty());
  EXPECT_GT(results.at("scenes").size(), 50u) << "the seed's scene, every frame";
  for (const auto& s : results.at("scenes")) EXPECT_EQ(s.at("reason"), "") << s.at("label");
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Devices, Validation,
                         testing::Values("vulkan/lavapipe", "vulkan/swiftshader"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '/') c = '_';
                           return n;
                         });

}  // namespace
}  // namespace envmap
