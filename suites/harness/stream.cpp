#include "stream.hpp"

#include <algorithm>
#include <chrono>
#include <future>
#include <thread>

#include "generators.hpp"

namespace envmap {

namespace {

// Samples [first, first + n) generated on `threads` threads, each a contiguous part.
void generate(const StreamPlan& plan, size_t first, size_t n, unsigned threads,
              std::vector<glm::vec4>& out) {
  const size_t per = inputVec4s(plan.setup.kind);
  out.resize(n * per);
  std::vector<std::thread> workers;
  auto part = [&](unsigned t) {
    const size_t begin = n * t / threads, end = n * (t + 1) / threads;
    randomInputs(plan.setup.kind, plan.seed, first + begin, plan.etas,
                 std::span(out).subspan(begin * per, (end - begin) * per));
  };
  for (unsigned t = 1; t < threads; ++t) workers.emplace_back(part, t);
  part(0);
  for (std::thread& w : workers) w.join();
}

}  // namespace

CaseResult StreamVerifier::run(Driver& driver, const StreamPlan& plan) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const unsigned threads =
      plan.threads ? plan.threads : std::max(1u, std::thread::hardware_concurrency());
  const size_t outPer = outputVec4s(plan.setup.kind);

  std::future<CaseResult> judged[2];
  std::shared_future<void> hashed;  // the last chunk's digest is in
  Digest digest;
  CaseResult total;
  total.setup = plan.setup;
  auto collect = [&](int k) {
    if (judged[k].valid()) total.merge(judged[k].get(), plan.judge.worstCount);
  };
  size_t c = 0;  // chunks
  for (size_t first = 0; first < plan.samples; first += plan.chunk, ++c) {
    Slot& slot = slots_[c % 2];
    collect(c % 2);  // the chunk judged two steps ago frees its buffers
    const size_t n = std::min(plan.chunk, plan.samples - first);
    const auto generating = Clock::now();
    generate(plan, first, n, threads, slot.in);
    slot.out.resize(n * outPer);
    total.harnessSeconds += std::chrono::duration<double>(Clock::now() - generating).count();
    const DriverTimings t = driver.run(plan.setup, slot.in, slot.out);
    total.driver.add(t);
    // The digest takes the chunks in order, off the driver's path: each job hashes its chunk
    // once the one before has.
    std::promise<void> done;
    std::shared_future<void> next = done.get_future().share();
    judged[c % 2] = std::async(
        std::launch::async,
        [&plan, &slot, &digest, first, threads, prev = hashed, done = std::move(done)]() mutable {
          if (prev.valid()) prev.wait();
          digest.update(slot.out);
          done.set_value();
          return judgeCase(plan.setup, slot.in, slot.out, plan.judge, first, threads);
        });
    hashed = std::move(next);
    if (plan.serial) collect(c % 2);
  }
  collect(c % 2);  // the last two chunks, in order (merge keeps the alternatives ascending)
  collect((c + 1) % 2);
  total.digest = digest.h;
  total.wallSeconds = std::chrono::duration<double>(Clock::now() - start).count();
  return total;
}

}  // namespace envmap
