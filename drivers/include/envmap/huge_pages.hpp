// The drivers' large buffers in transparent huge pages (drivers/src/huge_pages.cpp).
#pragma once

namespace envmap {

// For a program that starts drivers, first thing in main: their large buffers in transparent
// huge pages. A software driver zeroes each texture's storage as it makes it (the largest cube
// of the default run is 134 MB, every case's images fresh), and a fault for every 4 KiB page of
// that cost the default run about a third of its time. glibc takes huge pages for its large
// blocks under GLIBC_TUNABLES=glibc.malloc.hugetlb=1 (madvise, where the kernel's
// transparent_hugepage setting allows it), read only as a program starts: so this sets it and
// runs the program again (execv of /proc/self/exe, the same arguments), once. It does nothing
// where GLIBC_TUNABLES names glibc.malloc.hugetlb already (a user's own choice, 0 included),
// under AddressSanitizer (its allocator is not glibc's), or where the program cannot be run
// again (it goes on as it is). Verdicts do not depend on it: only where memory comes from.
void preferHugePages(char** argv);
// Whether preferHugePages acts in this build: false under AddressSanitizer.
bool hugePagesApply();

}  // namespace envmap
