#include "run_command.hpp"

#include <fnmatch.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <fmt/format.h>

#include "cases.hpp"
#include "envmap/driver.hpp"
#include "html.hpp"
#include "input.hpp"
#include "junit.hpp"
#include "methods.hpp"
#include "probe_command.hpp"
#include "results.hpp"

namespace envmap::cli {
namespace {

namespace fs = std::filesystem;
using report::CaseRecord;
using report::RunResults;

struct Options {
  std::vector<std::string> drivers, filters, stages = {"fragment", "compute"};
  std::string device, out = "out", shard = "0/1";
  size_t samples = size_t(1) << 18, methodSamples = size_t(1) << 18;
  int methodRepeats = 3;
  uint64_t seed = 1;
};

std::atomic<bool> interrupted{false};

bool selected(const std::string& name, const std::vector<std::string>& filters) {
  if (filters.empty()) return true;
  for (const std::string& f : filters)
    if (fnmatch(f.c_str(), name.c_str(), 0) == 0) return true;
  return false;
}

// A progress bar on a terminal, a line per item otherwise.
class Progress {
 public:
  explicit Progress(size_t total) : total_(total), tty_(isatty(STDOUT_FILENO)) {}
  void show(size_t done, const std::string& what, double samplesPerSecond) {
    if (!tty_) return;
    constexpr int kWidth = 24;
    const int filled = int(kWidth * done / std::max<size_t>(1, total_));
    fmt::print("\r[{}{}] {}/{} {:<52.52} {:>7.1f}M samples/s", std::string(filled, '#'),
               std::string(kWidth - filled, '.'), done, total_, what, samplesPerSecond / 1e6);
    std::fflush(stdout);
  }
  void line(const std::string& text) {
    if (tty_) fmt::print("\r{:<110}\r", "");
    fmt::print("{}\n", text);
    std::fflush(stdout);
  }
  void finish() {
    if (tty_) fmt::print("\r{:<110}\r", "");
  }

 private:
  size_t total_;
  bool tty_;
};

std::pair<size_t, size_t> parseShard(const std::string& s) {
  size_t i = 0, n = 0;
  char slash = 0;
  if (std::sscanf(s.c_str(), "%zu%c%zu", &i, &slash, &n) != 3 || slash != '/' || n == 0 || i >= n)
    throw InputError(fmt::format("--shard {}: expected I/N with 0 <= I < N", s));
  return {i, n};
}

struct Work {
  size_t driver;         // index into the started drivers
  const CaseSpec* spec;  // a case, or null for a method
  ProbeSetup method;     // for a method
  Stage stage;
  std::string name;  // the case's name, or methods/<operation>/<method>
};

int runAll(const Options& opt) {
  const auto [shard, shards] = parseShard(opt.shard);
  const fs::path out = opt.out;
  fs::create_directories(out);

  RunResults run;
  run.started = report::nowIso8601();
  run.options = {{"drivers", opt.drivers},
                 {"filters", opt.filters},
                 {"stages", opt.stages},
                 {"samples", opt.samples},
                 {"method_samples", opt.methodSamples},
                 {"method_repeats", opt.methodRepeats},
                 {"seed", opt.seed},
                 {"shard", opt.shard}};

  std::vector<std::unique_ptr<Driver>> drivers;
  for (const std::string& name : opt.drivers.empty() ? driverNames() : opt.drivers) {
    DriverStart start = createDriver(name, {opt.device});
    if (!start.driver) {
      run.unavailable.emplace_back(name, start.reason);
      continue;
    }
    run.drivers.push_back(start.driver->identity());
    drivers.push_back(std::move(start.driver));
  }

  const std::vector<CaseSpec> cases = defaultCases(opt.samples);
  std::vector<Work> work;
  size_t index = 0;
  auto consider = [&](Work w) {
    if (selected(w.name, opt.filters) && index++ % shards == shard) work.push_back(std::move(w));
  };
  for (size_t d = 0; d < drivers.size(); ++d) {
    for (const CaseSpec& c : cases)
      for (const std::string& s : opt.stages) consider({d, &c, {}, *stageFromName(s), c.name});
    for (const ProbeSetup& m : methodSetups())
      for (const std::string& s : opt.stages)
        consider({d, nullptr, m, *stageFromName(s),
                  fmt::format("methods/{}/{}", operationOf(m.kind), methodName(m.method))});
  }

  if (work.empty() && !drivers.empty())
    throw InputError(fmt::format("no case matches --filter {}", fmt::join(opt.filters, " ")));

  // Every case is listed from the start as not run, so a run that stops early says so.
  for (const Work& w : work) {
    if (!w.spec) continue;
    CaseRecord r;
    r.driver = drivers[w.driver]->identity().name;
    r.name = w.name;
    r.what = w.spec->what;
    r.distanceUnit = w.spec->distanceUnit;
    r.setup = w.spec->setup;
    r.setup.stage = w.stage;
    r.reason = "not reached";
    run.cases.push_back(std::move(r));
  }
  auto save = [&] {
    report::writeAtomically(out / "results.json", report::toJson(run).dump(1) + "\n");
  };
  save();

  Progress progress(work.size());
  std::signal(SIGINT, [](int) { interrupted = true; });
  bool failed = false;
  size_t done = 0, caseIndex = 0;
  for (const Work& w : work) {
    if (interrupted) break;
    Driver& driver = *drivers[w.driver];
    const JudgeOptions judge = JudgeOptions::forDriver(driver.identity());
    ProbeSetup setup = w.spec ? w.spec->setup : w.method;
    setup.stage = w.stage;
    const std::string label =
        fmt::format("{} {} {}", driver.identity().name, w.name, stageName(w.stage));
    progress.show(done, label, 0.0);
    const std::optional<std::string> why = driver.unsupported(setup);
    if (!w.spec) {  // a method: timed and judged for the speed/accuracy charts
      if (!why) {
        run.methods.push_back(
            {driver.identity().name,
             measureMethod(driver, setup, opt.methodSamples, opt.methodRepeats, judge)});
        const MethodResult& m = run.methods.back().result;
        failed = failed || m.fails > 0;
        progress.line(fmt::format("{}: {:.1f}M samples/s, p99.9 {:.3g} ULP, {}", label,
                                  m.samplesPerSecond / 1e6, m.p999Ulps, m.fails ? "FAIL" : "pass"));
      } else {
        progress.line(fmt::format("{}: skipped: {}", label, *why));
      }
      ++done;
      continue;
    }
    CaseRecord& record = run.cases[caseIndex++];
    record.reason.clear();
    if (why) {
      record.status = "skipped";
      record.reason = *why;
    } else {
      try {
        record.result = runCase(driver, *w.spec, w.stage, judge, opt.seed);
        record.status = report::statusOf(record.result);
        if (w.spec->characterize)  // undefined inputs: never failed, flagged if not deterministic
          record.status = record.result.nondeterministic ? "quality-warning" : "pass";
      } catch (const DriverError& e) {
        record.status = "fail";
        record.reason = fmt::format("driver error: {}", e.what());
      }
    }
    failed = failed || record.status == "fail";
    const CaseResult& r = record.result;
    const double seconds = r.seconds();
    progress.show(++done, label, seconds > 0 ? r.samples / seconds : 0.0);
    progress.line(fmt::format(
        "{}: {}{}{}", label, record.status, record.reason.empty() ? "" : " (" + record.reason + ")",
        r.samples
            ? fmt::format(" - {} samples, worst {:.3g} bound units", r.samples, r.maxBoundUnits)
            : ""));
    save();
  }
  progress.finish();
  for (; caseIndex < run.cases.size(); ++caseIndex) run.cases[caseIndex].reason = "interrupted";
  run.state = interrupted ? "interrupted" : "complete";
  run.finished = report::nowIso8601();
  save();
  report::writeAtomically(out / "junit.xml", report::junitXml(run));
  report::writeReport(out, run);
  fmt::print("envmap-conform run: {} ({} cases, {} methods); results in {}\n",
             interrupted ? "interrupted"
             : failed    ? "FAILED"
                         : "passed",
             run.cases.size(), run.methods.size(), (out / "report.html").string());
  return failed || interrupted ? 1 : 0;
}

}  // namespace

void addRunCommand(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "run",
      "the conformance run: every case on every available driver; writes results.json, "
      "junit.xml and report.html");
  sub->add_option("--driver", opt->drivers, "drivers (default: every one available here)")
      ->check(CLI::IsMember(driverNames()));
  sub->add_option("--device", opt->device, "vulkan: the first device whose name contains this");
  sub->add_option("--filter", opt->filters,
                  "case name globs, e.g. 'lookup/*' or 'methods/reflect/*' (default: all)");
  sub->add_option("--stage", opt->stages, "stages (default: both)")
      ->check(CLI::IsMember(stageNames()));
  sub->add_option("--samples", opt->samples, "samples per random case")
      ->check(CLI::Range(size_t(1), size_t(1) << 32))
      ->capture_default_str();
  sub->add_option("--method-samples", opt->methodSamples, "samples per method measurement")
      ->check(CLI::Range(size_t(1024), size_t(1) << 28))
      ->capture_default_str();
  sub->add_option("--method-repeats", opt->methodRepeats, "timed runs per method (the median)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  sub->add_option("--seed", opt->seed, "seed of the random cases")->capture_default_str();
  sub->add_option("--out", opt->out, "output folder")->capture_default_str();
  sub->add_option("--shard", opt->shard, "I/N: run every N-th case from the I-th (0-based)")
      ->capture_default_str();
  sub->callback([opt] {
    const int status = runAll(*opt);
    if (status != 0) throw RunFailed(status);
  });
}

}  // namespace envmap::cli
