// preferHugePages (driver.hpp).
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "envmap/driver.hpp"

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ENVMAP_SANITIZER_ALLOCATOR 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define ENVMAP_SANITIZER_ALLOCATOR 1
#endif

namespace envmap {

void preferHugePages(char** argv) {
#ifndef ENVMAP_SANITIZER_ALLOCATOR
  constexpr const char* kTunable = "glibc.malloc.hugetlb";
  const char* now = std::getenv("GLIBC_TUNABLES");
  const std::string tunables = now ? now : "";
  if (tunables.find(kTunable) != std::string::npos) return;
  const std::string wanted = (tunables.empty() ? "" : tunables + ":") + kTunable + "=1";
  if (setenv("GLIBC_TUNABLES", wanted.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);  // returns only where it failed: go on as we are
#else
  (void)argv;
#endif
}

}  // namespace envmap
