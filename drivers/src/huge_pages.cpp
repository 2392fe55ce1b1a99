// preferHugePages (huge_pages.hpp).
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "envmap/huge_pages.hpp"

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ENVMAP_SANITIZER_ALLOCATOR 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define ENVMAP_SANITIZER_ALLOCATOR 1
#endif

namespace envmap {

bool hugePagesApply() {
#ifdef ENVMAP_SANITIZER_ALLOCATOR
  return false;
#else
  return true;
#endif
}

void preferHugePages(char** argv) {
  if (!hugePagesApply()) return;
  constexpr const char* kTunable = "glibc.malloc.hugetlb";
  const char* now = std::getenv("GLIBC_TUNABLES");
  const std::string tunables = now ? now : "";
  if (tunables.find(kTunable) != std::string::npos) return;
  const std::string wanted = (tunables.empty() ? "" : tunables + ":") + kTunable + "=1";
  if (setenv("GLIBC_TUNABLES", wanted.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);  // returns only where it failed: go on as we are
}

}  // namespace envmap
