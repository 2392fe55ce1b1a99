// The sanitizer configuration only (linked into every executable with ENVMAP_SANITIZE): a
// library opened at run time stays loaded until the process exits.
//
// LeakSanitizer reports at exit, and names each frame by the module that holds its address. A
// driver library the Vulkan loader or EGL has already closed (lavapipe once its instance is
// destroyed, a DRI driver after eglTerminate) holds none by then: its leaks read
// "<unknown module>" and no suppression can tell them from the suite's own. With dlclose() a
// no-op they keep their names, so ci/lsan.supp suppresses them by library while a leak in the
// suite's code still fails (suites/sanitizer/leak_test.cpp shows both).
//
// The sanitizer runtime's own dlclose is a weak symbol; this strong one replaces it for every
// caller in the process (the executable's symbols come first in dynamic lookup).
extern "C" int dlclose(void*) {
  return 0;
}
