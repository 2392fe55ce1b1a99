// The Vulkan driver's start-up paths: the loader's ICD selection and --device.
#include <string>

#include <gtest/gtest.h>

#include "cli_run.hpp"
#include "envmap/driver.hpp"

namespace envmap {
namespace {

using test::runCli;

TEST(VulkanLoader, NoIcdIsNotSupportedNotACrash) {
  for (const char* var : {"VK_ICD_FILENAMES", "VK_DRIVER_FILES"}) {
    const test::CliRun r = runCli("probe --driver vulkan --probe lookup -", "0 0 1\n",
                                  fmt::format("{}=/nonexistent/icd.json", var));
    EXPECT_EQ(r.status, 3) << var << ": " << r.err;
    EXPECT_NE(r.err.find("not available here"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
  }
}

TEST(VulkanLoader, DeviceSubstringPicksOrExplains) {
  DriverStart start = createDriver("vulkan");
  if (!start.driver) GTEST_SKIP() << "driver vulkan: " << start.reason;
  const std::string device = start.driver->identity().device;
  start.driver.reset();
  const test::CliRun picked = runCli(
      fmt::format("probe --driver vulkan --device '{}' --probe lookup -", device.substr(0, 4)),
      "0 0 1\n");
  EXPECT_EQ(picked.status, 0) << picked.err;
  const test::CliRun none =
      runCli("probe --driver vulkan --device 'no such gpu' --probe lookup -", "0 0 1\n");
  EXPECT_EQ(none.status, 3);
  EXPECT_NE(none.err.find("no Vulkan device name contains 'no such gpu'"), std::string::npos)
      << none.err;
  EXPECT_NE(none.err.find(device), std::string::npos) << "lists the devices it saw";
}

}  // namespace
}  // namespace envmap
