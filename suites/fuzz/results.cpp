// libFuzzer: the results.json reader (cli/report/results.hpp) on any JSON. It must read the
// run or throw std::runtime_error naming the field, never crash or read out of bounds; what it
// read must write back.
#include <nlohmann/json.hpp>

#include "results.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, false);
  if (j.is_discarded()) return 0;
  try {
    const envmap::report::RunResults run = envmap::report::fromJson(j);
    (void)envmap::report::toJson(run).dump();
  } catch (const std::runtime_error&) {
  }
  return 0;
}
