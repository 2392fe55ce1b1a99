// The test programs' main: GoogleTest's, with the drivers' large buffers in huge pages first
// (preferHugePages, huge_pages.hpp), as envmap-conform starts its drivers. The programs a test runs
// (envmap-conform, envmap-conform-gtest) inherit the setting and so start once, not twice.
#include <gtest/gtest.h>

#include "envmap/huge_pages.hpp"

int main(int argc, char** argv) {
  envmap::preferHugePages(argv);
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
