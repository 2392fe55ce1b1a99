// libFuzzer: the expectations and flakes loader (cli/expectations.hpp). The bytes up to the
// first NUL are the expected-results file, the rest the flakes file. It must load them or
// throw an InputError, and the loaded lists must answer in linear time.
#include <string>

#include "expectations.hpp"
#include "input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string all(reinterpret_cast<const char*>(data), size);
  const size_t nul = all.find('\0');
  const std::string expected = all.substr(0, nul);
  const std::string flakes = nul == std::string::npos ? "" : all.substr(nul + 1);
  try {
    const envmap::cli::Expectations e =
        envmap::cli::Expectations::parse(expected, "expected", flakes, "flakes");
    std::string note;
    for (const char* test : {"vulkan.lavapipe.lookup.corners.fragment", "gl-osmesa.x.compute"}) {
      e.knownFlake(test);
      e.apply(test, envmap::Status::Fail, note);
      e.apply(test, envmap::Status::Pass, note);
    }
  } catch (const envmap::cli::InputError&) {
  }
  return 0;
}
