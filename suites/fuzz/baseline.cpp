// libFuzzer: the baseline reader (cli/report/compare.hpp) on any JSON, compared with a run of
// one case. It must compare or throw std::runtime_error, never crash.
#include <nlohmann/json.hpp>

#include "compare.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const envmap::report::RunResults run = [] {
    envmap::report::RunResults r;
    r.drivers.push_back({"gl-osmesa", "OpenGL 4.5 core", "llvmpipe", "Mesa", 0});
    envmap::report::CaseRecord c;
    c.driver = "gl-osmesa", c.name = "lookup/corners", c.status = envmap::Status::Pass;
    c.result.samples = 3, c.result.alternatives = {1, 2};
    r.cases.push_back(c);
    return r;
  }();
  const nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, false);
  if (j.is_discarded()) return 0;
  try {
    (void)envmap::report::compareWithBaseline(j, "fuzz", run).summary();
  } catch (const std::runtime_error&) {
  }
  return 0;
}
