// The driver suites' main: GoogleTest's, with the drivers' large buffers in huge pages first
// (preferHugePages, driver.hpp), as envmap-conform starts its drivers.
#include <gtest/gtest.h>

#include "envmap/driver.hpp"

int main(int argc, char** argv) {
  envmap::preferHugePages(argv);
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
