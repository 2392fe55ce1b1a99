// Verifying a driver on a stream of generated samples, chunk by chunk: while the CPU judges
// chunk k (on every core), the driver runs chunk k + 1, so neither waits for the other and
// memory stays at two chunks whatever the number of samples.
#pragma once

#include <cstdint>
#include <vector>

#include "envmap/driver.hpp"
#include "generators.hpp"
#include "judge.hpp"

namespace envmap {

struct StreamPlan {
  ProbeSetup setup;
  size_t samples = 0;
  uint64_t seed = 1;
  std::vector<float> etas = iorSweep();  // refracting probes cycle through these
  JudgeOptions judge;
  unsigned threads = 0;  // judging threads; 0 = one per core
  size_t chunk = kChunkSamples;
  // Each chunk judged before the next one runs, so that the driver and the judging are each
  // timed alone (bench --serial); by default they overlap.
  bool serial = false;
};

// Runs plans, keeping its two chunks of buffers from one run to the next (fresh memory costs a
// page fault per 4 KiB on first touch).
class StreamVerifier {
 public:
  // Random samples [0, plan.samples) of stream plan.seed (generators.hpp), run and judged.
  CaseResult run(Driver& driver, const StreamPlan& plan);

 private:
  struct Slot {
    std::vector<glm::vec4> in, out;
  };
  Slot slots_[2];
};

inline CaseResult verifyStream(Driver& driver, const StreamPlan& plan) {
  return StreamVerifier().run(driver, plan);
}

}  // namespace envmap
