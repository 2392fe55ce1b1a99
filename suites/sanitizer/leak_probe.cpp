// The program leak_test.cpp runs under the sanitizers: it starts a driver, runs nothing and
// destroys it (a Vulkan device that is not there, as `bench --device NOPE` does, makes the
// loader open and close every ICD), then, with the argument `plant`, leaks memory from the
// suite's own code. Exit status 0; LeakSanitizer's report at exit makes it 1.
#include <cstdio>
#include <cstring>
#include <string>

#include "envmap/driver.hpp"

namespace {

// Kept out of line so the leak's stack names a frame of this program.
[[gnu::noinline]] void plantedLeak() {
  static char* volatile sink;  // volatile: both stores happen
  sink = new char[4096];
  sink[0] = 1;
  sink = nullptr;  // the only pointer is gone: a direct leak
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: leak_probe DRIVER DEVICE [plant]\n");
    return 2;
  }
  envmap::DriverOptions options;
  options.device = argv[2];
  const envmap::DriverStart start = envmap::createDriver(argv[1], options);
  std::printf("%s: %s\n", argv[1], start.driver ? "started" : start.reason.c_str());
  if (argc > 3 && std::strcmp(argv[3], "plant") == 0) plantedLeak();
  return 0;
}
