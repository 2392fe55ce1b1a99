#include "run_command.hpp"

#include <fnmatch.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <sys/prctl.h>

#include <atomic>
#include <charconv>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <thread>

#include <fmt/format.h>

#include "case_run.hpp"
#include "cases.hpp"
#include "envmap/driver.hpp"
#include "expectations.hpp"
#include "input.hpp"
#include "junit.hpp"
#include "methods.hpp"
#include "options.hpp"
#include "outcome.hpp"
#include "probe_command.hpp"
#include "render.hpp"
#include "results.hpp"
#include "scene_command.hpp"

namespace envmap::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using report::CaseRecord;
using report::RunResults;

std::atomic<bool> interrupted{false};

bool matches(const std::string& glob, const std::string& name) {
  return fnmatch(glob.c_str(), name.c_str(), 0) == 0;
}

// A progress bar on a terminal (items done of all, fails so far, samples verified per second,
// the time left at this pace), a line per item otherwise.
class Progress {
 public:
  explicit Progress(size_t total)
      : total_(total), tty_(isatty(STDOUT_FILENO)), start_(std::chrono::steady_clock::now()) {}
  void add(uint64_t samples, bool failing) { samples_ += samples, fails_ += failing; }
  void show(size_t done, const std::string& what) {
    if (!tty_) return;
    constexpr int kWidth = 20;
    const int filled = int(kWidth * done / std::max<size_t>(1, total_));
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const std::string eta =
        done ? fmt::format("{:.0f} s left", s / double(done) * double(total_ - done)) : "";
    fmt::print("\r[{}{}] {}/{} {} failing {:.1f}M samples/s {} | {:<40.40}",
               std::string(filled, '#'), std::string(kWidth - filled, '.'), done, total_, fails_,
               s > 0 ? double(samples_) / s / 1e6 : 0.0, eta, what);
    std::fflush(stdout);
  }
  void line(const std::string& text) {
    if (tty_) fmt::print("\r{:<120}\r", "");
    fmt::print("{}\n", text);
    std::fflush(stdout);
  }

 private:
  size_t total_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  uint64_t samples_ = 0;
  size_t fails_ = 0;
};

std::pair<size_t, size_t> parseShard(const std::string& s) {
  const size_t slash = s.find('/');
  auto number = [&](std::string_view digits, size_t& out) {
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), out);
    return !digits.empty() && ec == std::errc() && end == digits.data() + digits.size();
  };
  size_t i = 0, n = 0;
  if (slash == std::string::npos || !number(std::string_view(s).substr(0, slash), i) ||
      !number(std::string_view(s).substr(slash + 1), n) || n == 0 || i >= n)
    throw InputError(fmt::format("--shard {}: expected I/N with 0 <= I < N", shown(s)));
  return {i, n};
}

// One thing to run on one driver: a case at a stage, a method measurement, or the seed's scene.
struct Item {
  const CaseSpec* spec = nullptr;  // null for a method or the scene
  ProbeSetup setup;                // with the stage
  std::string name;                // the case's name, methods/<operation>/<method>, scene/seed
  bool scene = false;              // the default scene study (scene_command.hpp)
  std::string id(const std::string& driver) const {
    CaseRecord r;
    r.driver = driver, r.name = name, r.setup = setup;
    return r.id();
  }
};

// The full names an item answers to: its own, and for the scene study every frame's (a frame's
// name selects the whole study, which runs as one item).
std::vector<std::string> fullNames(const Item& item, const std::string& driver,
                                   const std::vector<std::string>& sceneLabels) {
  if (!item.scene) return {item.id(driver)};
  std::vector<std::string> names;
  for (const std::string& label : sceneLabels)
    names.push_back(report::testName(driver, "scene", label));
  return names;
}

// A filter is a glob over an item's name ("lookup/corners", "methods/reflect/*") or over its
// full names ("vulkan.lavapipe.lookup.corners.fragment", as results, junit and --list print).
bool selected(const Item& item, const std::string& driver, const std::vector<std::string>& filters,
              const std::vector<std::string>& sceneLabels) {
  if (filters.empty()) return true;
  const std::vector<std::string> names = fullNames(item, driver, sceneLabels);
  for (const std::string& f : filters) {
    if (matches(f, item.name)) return true;
    for (const std::string& n : names)
      if (matches(f, n)) return true;
  }
  return false;
}

// Test hooks, for the suite's own tests of crash, hang and flake handling; each names a glob
// over test ids. They act in the worker, never silently: a hook leaves a note on the result.
//   ENVMAP_INJECT_CRASH  the worker raises SIGSEGV when it starts a matching item
//   ENVMAP_INJECT_HANG   the worker stops responding there
//   ENVMAP_INJECT_FAIL   a matching case's verdict is forced to fail, every run
//   ENVMAP_INJECT_FLAKE  a matching case's first run is forced to fail, its rerun not
// In a child: it is killed when this process dies, however it dies.
void dieWithParent() {
  const pid_t parent = getppid();
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(3);  // the parent died before the line above
}

bool injected(const char* hook, const std::string& id) {
  const char* glob = std::getenv(hook);
  return glob && matches(glob, id);
}

// ---- the worker: one driver, in a child process ------------------------------------------

class Worker {
 public:
  Worker(int fd, const Options& opt, const Expectations& expect)
      : fd_(fd), opt_(opt), expect_(expect) {}

  void send(const json& j) {
    const std::string line = j.dump() + "\n";
    for (size_t off = 0; off < line.size();) {
      const ssize_t n = write(fd_, line.data() + off, line.size() - off);
      if (n <= 0) _exit(3);  // the parent is gone
      off += size_t(n);
    }
  }

  // Starts the driver and runs items [from, end), but those `skip` marks.
  void run(const std::string& driverName, const std::vector<Item>& items, size_t from,
           const std::vector<bool>& skip) {
    DriverStart start = createDriver(driverName, {opt_.device});
    if (!start.driver) {
      send({{"event", "unavailable"}, {"reason", start.reason}});
      return;
    }
    Driver& driver = *start.driver;
    send({{"event", "driver"}, {"identity", report::identityToJson(driver.identity())}});
    const JudgeOptions judge = JudgeOptions::forDriver(driver.identity());
    for (size_t k = from; k < items.size(); ++k) {
      if (skip[k]) continue;  // listed in the driver's skips: already recorded so
      const Item& item = items[k];
      const std::string id = item.id(driverName);
      send({{"event", "start"}, {"item", k}});
      if (injected("ENVMAP_INJECT_CRASH", id)) {
        std::signal(SIGSEGV, SIG_DFL);  // a crash as a driver's would be, whoever handles SEGV
        std::raise(SIGSEGV);
      }
      while (injected("ENVMAP_INJECT_HANG", id)) std::this_thread::sleep_for(std::chrono::hours(1));
      if (item.scene) {
        const SceneBudget budget = *parseBudget(opt_.sceneBudget, why_);
        json records = json::array();
        try {
          for (report::SceneRecord& r :
               runSceneStudy(driver, defaultSceneStudy(), budget, opt_.out, judge, 3)) {
            r.result.status = expect_.apply(r.id(), r.result.status, r.note);
            records.push_back(report::sceneToJson(r));
          }
        } catch (const report::DiskError& e) {  // the scene's images: not the driver's fault
          send({{"event", "disk-error"}, {"item", k}, {"error", e.what()}});
          return;
        }
        send({{"event", "scene"}, {"item", k}, {"records", records}});
        continue;
      }
      if (!item.spec) {
        json j = {{"event", "method"}, {"item", k}};
        if (auto why = driver.unsupported(item.setup))
          j["skipped"] = *why;
        else {
          report::MethodRecord m{driverName, measureMethod(driver, item.setup, opt_.methodSamples,
                                                           opt_.methodRepeats, judge)};
          m.status = expect_.apply(id, report::methodStatus(m.result), m.note);
          j["record"] = report::methodToJson(m);
        }
        send(j);
        continue;
      }
      send({{"event", "case"},
            {"item", k},
            {"record", report::caseToJson(runItem(driver, item, id, judge))}});
    }
    start.driver.reset();  // before exit: Mesa tears down in its own atexit handlers
  }

 private:
  CaseRecord judged(Driver& driver, const Item& item, const std::string& id,
                    const JudgeOptions& judge, bool firstRun) {
    CaseRecord r = report::runCaseRecord(driver, *item.spec, item.setup, judge, opt_.seed);
    if (injected("ENVMAP_INJECT_FAIL", id) || (firstRun && injected("ENVMAP_INJECT_FLAKE", id))) {
      r.status = Status::Fail;
      r.result.notes.push_back("failure injected by a test hook (ENVMAP_INJECT_FAIL / _FLAKE)");
    }
    return r;
  }

  // A case, then, when it fails unexpectedly, once more: a different outcome is a flake.
  CaseRecord runItem(Driver& driver, const Item& item, const std::string& id,
                     const JudgeOptions& judge) {
    CaseRecord r = judged(driver, item, id, judge, true);
    if (r.status == Status::Fail && !expect_.expected.contains(id)) {
      CaseRecord again = judged(driver, item, id, judge, false);
      if (again.status != Status::Fail) {
        again.status = Status::Flake;
        again.result.notes.push_back(fmt::format(
            "failed, then {} when run again{}", statusName(report::statusOf(again.result)),
            expect_.knownFlake(id) ? ": a known flake" : ": a new flake"));
        return again;
      }
    }
    std::string note;
    r.status = expect_.apply(id, r.status, note);
    if (!note.empty()) r.result.notes.push_back(note);
    return r;
  }

  int fd_;
  const Options& opt_;
  const Expectations& expect_;
  std::string why_;
};

// ---- the parent: supervising one worker at a time per driver ------------------------------

// Reads whole lines from a worker, waiting at most `timeout` for each.
class LineReader {
 public:
  explicit LineReader(int fd) : fd_(fd) {}
  enum class Status { Line, Eof, Timeout, Interrupted };
  // `idle` runs while nothing arrives (at least every 200 ms).
  Status next(std::string& line, std::chrono::seconds timeout,
              const std::function<void()>& idle = {}) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      if (const size_t nl = buf_.find('\n'); nl != std::string::npos) {
        line = buf_.substr(0, nl);
        buf_.erase(0, nl + 1);
        return Status::Line;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return Status::Timeout;
      if (interrupted) return Status::Interrupted;
      pollfd p{fd_, POLLIN, 0};
      const int ready = poll(&p, 1, int(std::min<int64_t>(left.count(), 200)));
      if (ready < 0 && errno == EINTR) continue;
      if (ready <= 0) {
        if (idle) idle();
        continue;
      }
      char chunk[65536];
      const ssize_t n = read(fd_, chunk, sizeof chunk);
      if (n <= 0) return Status::Eof;
      buf_.append(chunk, size_t(n));
    }
  }

 private:
  int fd_;
  std::string buf_;
};

std::string exitDescription(int status) {
  if (WIFSIGNALED(status))
    return fmt::format("killed by signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
  return fmt::format("exited with status {}", WEXITSTATUS(status));
}

// What offeredDrivers() says, asked in a child process: enumerating loads every Vulkan ICD,
// and the workers are forked from this process, which must stay free of driver state.
std::vector<DriverOffer> discoverDrivers() {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    dieWithParent();
    json list = json::array();
    for (const DriverOffer& o : offeredDrivers())
      list.push_back({{"name", o.name}, {"device", o.device}, {"reason", o.reason}});
    const std::string text = list.dump() + "\n";
    for (size_t off = 0; off < text.size();) {
      const ssize_t n = write(fds[1], text.data() + off, text.size() - off);
      if (n <= 0) _exit(3);
      off += size_t(n);
    }
    _exit(0);
  }
  close(fds[1]);
  LineReader reader(fds[0]);
  std::string line;
  const auto got = reader.next(line, std::chrono::seconds(120));
  close(fds[0]);
  if (got == LineReader::Status::Timeout) kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  std::vector<DriverOffer> offers;
  if (got == LineReader::Status::Line)
    for (const json& o : json::parse(line))
      offers.push_back({o.at("name"), o.at("device"), o.at("reason"), ""});
  if (offers.empty())
    for (const std::string& backend : driverNames())
      offers.push_back({backend, "",
                        fmt::format("enumerating drivers failed: {}",
                                    got == LineReader::Status::Timeout ? "no answer within 120 s"
                                                                       : exitDescription(status))});
  return offers;
}

}  // namespace

int runAll(const Options& opt) {
  // deqp-runner's --fraction N --fraction-start K (K from 1) is shard K-1 of N.
  if (opt.fraction && opt.shard != "0/1")
    throw InputError("--fraction and --shard: give one of them");
  if (!opt.fraction && opt.fractionStart != 1)
    throw InputError("--fraction-start needs --fraction");
  if (opt.fraction && opt.fractionStart > opt.fraction)
    throw InputError(fmt::format("--fraction-start {} is more than --fraction {}",
                                 opt.fractionStart, opt.fraction));
  const std::pair<size_t, size_t> shardOf =
      opt.fraction ? std::pair<size_t, size_t>{opt.fractionStart - 1, opt.fraction}
                   : parseShard(opt.shard);
  const size_t shard = shardOf.first, shards = shardOf.second;
  const fs::path out = opt.out;
  if (!opt.list) checkOutDir(out, "--out");

  RunResults run;
  run.started = report::nowIso8601();
  run.options = {{"drivers", opt.drivers},
                 {"filters", opt.filters},
                 {"stages", opt.stages},
                 {"samples", opt.samples},
                 {"methods", opt.methods},
                 {"scenes", opt.scenes},
                 {"scene_budget", opt.sceneBudget},
                 {"method_samples", opt.methodSamples},
                 {"method_repeats", opt.methodRepeats},
                 {"seed", opt.seed},
                 {"reverse", opt.reverse},
                 {"shard", opt.shard},
                 {"timeout_s", opt.timeout}};

  // The work, per driver, in a fixed order: cases by stage, then methods. Shards take every
  // N-th item of the whole list; a worker never starts in this process (see Worker).
  const std::vector<CaseSpec> cases = defaultCases(opt.samples);
  std::string why;
  const std::optional<SceneBudget> budget = parseBudget(opt.sceneBudget, why);
  if (!budget) throw InputError(fmt::format("--scene-budget {}: {}", shown(opt.sceneBudget), why));
  // The drivers by full name: every one offered here, or each one requested, which must be
  // offered (else exit 3 before anything is written: a missing driver is not a pass).
  const std::vector<DriverOffer> offers = discoverDrivers();
  std::vector<std::string> drivers;
  for (const std::string& requested : opt.drivers) {
    std::string why;
    const std::optional<std::string> name = resolveDriver(requested, {opt.device}, offers, why);
    if (!name) throw NotSupported(fmt::format("driver {}: {}", requested, why));
    if (std::find(drivers.begin(), drivers.end(), *name) == drivers.end()) drivers.push_back(*name);
  }
  if (opt.drivers.empty()) {
    for (const DriverOffer& o : offers) {
      if (o.reason.empty())
        drivers.push_back(o.name);
      else
        run.unavailable.emplace_back(o.name, o.reason);
    }
  }
  std::vector<std::string> sceneLabels;
  if (opt.scenes) {
    const SceneStudy study = defaultSceneStudy();
    for (const auto* list : {&study.candidates, &study.gallery})
      for (const SceneSetup& s : *list) sceneLabels.push_back(sceneLabel(s));
  }
  std::vector<std::string> filters = opt.filters;
  if (!opt.rerunFailures.empty()) {
    const RunResults before = [&] {
      try {
        return report::readResults(opt.rerunFailures);
      } catch (const std::exception& e) {
        throw InputError(fmt::format("--rerun-failures {}", e.what()));
      }
    }();
    for (const report::Test& t : report::testsOf(before))
      if (failsRun(t.status)) filters.push_back(t.id);
    if (filters.size() == opt.filters.size()) {
      fmt::print("envmap-conform run: nothing to rerun: {} lists no failures\n", opt.rerunFailures);
      return 0;
    }
  }
  std::vector<std::vector<Item>> work(drivers.size());
  size_t index = 0, total = 0;
  for (size_t d = 0; d < drivers.size(); ++d) {
    auto consider = [&](Item item) {
      if (selected(item, drivers[d], filters, sceneLabels) && index++ % shards == shard)
        work[d].push_back(std::move(item)), ++total;
    };
    for (const CaseSpec& c : cases)
      for (const std::string& s : opt.stages) {
        ProbeSetup setup = c.setup;
        setup.stage = *stageFromName(s);
        consider({&c, setup, c.name});
      }
    if (opt.methods)
      for (ProbeSetup m : methodSetups())
        for (const std::string& s : opt.stages) {
          m.stage = *stageFromName(s);
          consider({nullptr, m, fmt::format("methods/{}/{}", operationOf(m.kind), methodLabel(m))});
        }
    if (opt.scenes) consider({nullptr, ProbeSetup{}, "scene/seed", true});  // --no-methods too
  }
  if (total == 0)
    throw InputError(fmt::format("no case matches --filter {}", fmt::join(filters, " ")));
  if (opt.list) {  // the full names, one a line, as --filter takes them
    for (size_t d = 0; d < drivers.size(); ++d)
      for (const Item& item : work[d])
        for (const std::string& n : fullNames(item, drivers[d], sceneLabels)) fmt::print("{}\n", n);
    return 0;
  }
  if (opt.reverse)
    for (std::vector<Item>& items : work) std::reverse(items.begin(), items.end());
  // Every input is checked before anything is written.
  std::vector<Expectations> expectations;
  const std::optional<fs::path> goldens = findGoldens(opt.goldens);
  for (const std::string& name : drivers)
    expectations.push_back(goldens ? Expectations::load(*goldens, name) : Expectations{});
  createOutDir(out, "--out");

  // Every case, method and scene frame is listed from the start as not run, so a run that
  // stops early says so; slot[d][k] is item k's record (the scene's first frame).
  std::vector<std::vector<size_t>> slot(drivers.size());
  const SceneStudy study = defaultSceneStudy();
  for (size_t d = 0; d < drivers.size(); ++d)
    for (const Item& item : work[d]) {
      if (item.scene) {
        slot[d].push_back(run.scenes.size());
        for (const auto* list : {&study.candidates, &study.gallery})
          for (const SceneSetup& s : *list) {
            report::SceneRecord r;
            r.driver = drivers[d], r.result.setup = s, r.result.label = sceneLabel(s);
            r.result.status = Status::NotRun, r.result.reason = "not reached";
            run.scenes.push_back(std::move(r));
          }
      } else if (!item.spec) {
        slot[d].push_back(run.methods.size());
        report::MethodRecord m;
        m.driver = drivers[d], m.result.setup = item.setup;
        m.result.operation = operationOf(item.setup.kind);
        m.status = Status::NotRun, m.note = "not reached";
        run.methods.push_back(std::move(m));
      } else {
        slot[d].push_back(run.cases.size());
        CaseRecord r;
        r.driver = drivers[d], r.name = item.name, r.what = item.spec->what;
        r.distanceUnit = item.spec->distanceUnit, r.setup = item.setup, r.reason = "not reached";
        run.cases.push_back(std::move(r));
      }
    }
  const size_t frames = study.candidates.size() + study.gallery.size();
  // Marks item k of driver d, whatever its kind, as ended so.
  auto mark = [&](size_t d, size_t k, Status status, const std::string& reason) {
    const Item& item = work[d][k];
    if (item.scene) {
      for (size_t f = 0; f < frames; ++f)
        run.scenes[slot[d][k] + f].result.status = status,
                                run.scenes[slot[d][k] + f].result.reason = reason;
    } else if (!item.spec) {
      run.methods[slot[d][k]].status = status, run.methods[slot[d][k]].note = reason;
    } else {
      run.cases[slot[d][k]].status = status, run.cases[slot[d][k]].reason = reason;
    }
  };
  bool dirty = false;  // results.json lags behind what finished
  auto save = [&] {
    report::writeAtomically(out / "results.json", report::toJson(run).dump(1) + "\n");
    dirty = false;
  };
  save();
  // While items finish, in every phase (cases, methods, the scene), results.json is rewritten
  // at most once a second and at most about a second after an item finished, also while the
  // next one runs long: whole, it grows with every case (megabytes by the end), and writing it
  // per case cost more than the cases; a run killed with SIGKILL keeps what had finished.
  auto lastSave = std::chrono::steady_clock::now();
  auto saveSoon = [&] {
    if (!dirty || std::chrono::steady_clock::now() - lastSave < std::chrono::seconds(1)) return;
    save();
    lastSave = std::chrono::steady_clock::now();
  };
  auto finished = [&] {
    dirty = true;
    saveSoon();
  };

  // Items the driver's skips list (expectations.hpp) are recorded as skipped and not run.
  std::vector<std::vector<bool>> skips(drivers.size());
  size_t done = 0;
  for (size_t d = 0; d < drivers.size(); ++d)
    for (size_t k = 0; k < work[d].size(); ++k) {
      bool listed = false;
      for (const std::string& n : fullNames(work[d][k], drivers[d], sceneLabels))
        listed = listed || expectations[d].listedSkip(n);
      skips[d].push_back(listed);
      if (listed)
        mark(d, k, Status::Skipped, "listed in " + driverFileStem(drivers[d]) + "-skips.txt"),
            ++done;
    }

  Progress progress(total);
  // Ctrl-C or SIGTERM: the worker is stopped at once, the rest is marked interrupted, and
  // results.json, junit.xml and the report are still written.
  struct sigaction stop {};
  stop.sa_handler = [](int) { interrupted = true; };
  sigemptyset(&stop.sa_mask);
  sigaction(SIGINT, &stop, nullptr);
  sigaction(SIGTERM, &stop, nullptr);
  for (size_t d = 0; d < drivers.size() && !interrupted; ++d) {
    const std::string& name = drivers[d];
    const Expectations& expect = expectations[d];
    bool identified = false;
    for (size_t next = 0; next < work[d].size() && !interrupted;) {
      int fds[2];
      if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
      std::fflush(nullptr);
      const pid_t pid = fork();
      if (pid == 0) {  // the worker
        close(fds[0]);
        dieWithParent();
        std::signal(SIGINT, SIG_IGN);  // the parent decides when to stop
        std::signal(SIGTERM, SIG_IGN);
        Worker(fds[1], opt, expect).run(name, work[d], next, skips[d]);
        close(fds[1]);
        _exit(0);
      }
      close(fds[1]);
      LineReader reader(fds[0]);
      constexpr size_t kNone = SIZE_MAX;
      size_t current = kNone;  // the item started and not finished
      std::string line, lost;
      while (true) {
        const auto status = reader.next(
            line, current != kNone ? std::chrono::seconds(opt.timeout) : std::chrono::seconds(3600),
            saveSoon);
        if (status != LineReader::Status::Line) {
          if (status != LineReader::Status::Eof) kill(pid, SIGKILL);
          int exit = 0;
          waitpid(pid, &exit, 0);
          lost = status == LineReader::Status::Timeout ? "timeout" : exitDescription(exit);
          break;
        }
        const json e = json::parse(line);
        const std::string event = e.at("event");
        if (event == "unavailable") {
          run.unavailable.emplace_back(name, e.at("reason"));
          progress.line(fmt::format("{}: {}", name, e.at("reason").get<std::string>()));
          for (size_t k = next; k < work[d].size(); ++k)
            mark(d, k, Status::Skipped, "driver " + e.at("reason").get<std::string>());
          done += work[d].size() - next;
          next = work[d].size();
          continue;
        }
        if (event == "disk-error") {  // a file the worker wrote: the run cannot go on
          kill(pid, SIGKILL);
          waitpid(pid, nullptr, 0);
          throw report::DiskError(e.at("error").get<std::string>());
        }
        if (event == "driver") {
          if (!identified) run.drivers.push_back(report::identityFromJson(e.at("identity")));
          identified = true;
          continue;
        }
        const size_t k = e.at("item");
        const Item& item = work[d][k];
        const std::string label =
            fmt::format("{} {} {}", name, item.name, stageName(item.setup.stage));
        if (event == "start") {
          current = k;
          progress.show(done, label);
          continue;
        }
        current = kNone;
        next = k + 1;
        ++done;
        if (event == "scene") {
          std::vector<SceneResult> results;
          size_t f = slot[d][k];
          if (e.at("records").size() != frames)
            throw std::runtime_error(fmt::format("the scene study sent {} frames, not {}",
                                                 e.at("records").size(), frames));
          for (const json& r : e.at("records")) {
            run.scenes[f] = report::sceneFromJson(r);
            results.push_back(run.scenes[f++].result);
          }
          for (const std::string m : {"mirror", "glass-high"}) {
            std::vector<SceneResult> mine;
            for (const SceneResult& r : results)
              if (r.setup.material == m && !r.setup.seedMap) mine.push_back(r);
            const auto best = cheapestSetup(mine, *budget);
            progress.line(best ? fmt::format("{}: {} cheapest meeting {}: {} ({:.3g}, {:.3f} ms)",
                                             label, m, budget->text(), mine[*best].label,
                                             budget->measure(mine[*best]),
                                             1e3 * mine[*best].frameSeconds)
                               : fmt::format("{}: no {} setup meets {}", label, m, budget->text()));
          }
          for (const SceneResult& r : results) progress.add(r.pixels, failsRun(r.status));
          for (const SceneResult& r : results)
            if (failsRun(r.status) || isExpected(r.status))
              progress.line(
                  fmt::format("{} {}: {}: {}", label, r.label, statusName(r.status), r.headline()));
          finished();
          continue;
        }
        if (event == "method") {
          if (e.contains("skipped")) {
            mark(d, k, Status::Skipped, e.at("skipped").get<std::string>());
            progress.line(
                fmt::format("{}: skipped: {}", label, e.at("skipped").get<std::string>()));
            finished();
            continue;
          }
          report::MethodRecord& record = run.methods[slot[d][k]];
          record = report::methodFromJson(e.at("record"));
          const MethodResult& m = record.result;
          progress.add(m.samples, failsRun(record.status));
          progress.line(fmt::format("{}: {:.1f}M samples/s, p99.9 {:.3g} ULP, {:.3g} deg, {}",
                                    label, m.samplesPerSecond / 1e6, m.ulps.p999, m.degrees.p999,
                                    statusName(record.status)));
          finished();
          continue;
        }
        CaseRecord& record = run.cases[slot[d][k]];
        record = report::caseFromJson(e.at("record"));
        const CaseResult& r = record.result;
        progress.add(r.samples, failsRun(record.status));
        progress.line(fmt::format(
            "{}: {}{}{}", label, statusName(record.status),
            record.reason.empty() ? "" : " (" + record.reason + ")",
            r.samples
                ? fmt::format(" - {} samples, {:.1f}M samples/s, {}", r.samples,
                              r.seconds() > 0 ? r.samples / r.seconds() / 1e6 : 0.0, r.headline())
                : ""));
        finished();
      }
      close(fds[0]);
      if (!identified && next < work[d].size()) {  // died starting the driver: nothing can run
        for (size_t k = next; k < work[d].size(); ++k)
          mark(d, k, Status::Crash, "the driver's process " + lost + " while starting the driver");
        progress.line(fmt::format("{}: crashed while starting: {}", name, lost));
        done += work[d].size() - next;
        break;
      }
      if (interrupted) break;  // the item in progress stays not-run, marked interrupted below
      if (current == kNone) continue;  // the worker finished its items (or stopped between them)
      // The worker died or hung in item `lostItem`: record it, then go on after it.
      const size_t lostItem = current;
      const Item& item = work[d][lostItem];
      const Status status = lost == "timeout" ? Status::Timeout : Status::Crash;
      const std::string reason =
          lost == "timeout"
              ? fmt::format("no answer within {} s; the worker was killed", opt.timeout)
              : "the driver's process " + lost;
      std::string note;
      const Status ended = expect.apply(item.id(name), status, note);
      mark(d, lostItem, ended, reason + (note.empty() ? "" : "; " + note));
      progress.line(fmt::format("{} {} {}: {}: {}", name, item.name, stageName(item.setup.stage),
                                statusName(status), reason));
      save();
      next = lostItem + 1;
      ++done;
    }
  }
  bool failed = false;
  for (CaseRecord& c : run.cases) {
    if (c.status == Status::NotRun && interrupted) c.reason = "interrupted";
    failed = failed || failsRun(c.status);
  }
  for (report::MethodRecord& m : run.methods)
    if (m.status == Status::NotRun && interrupted) m.note = "interrupted";
  for (report::SceneRecord& s : run.scenes)
    if (s.result.status == Status::NotRun && interrupted) s.result.reason = "interrupted";
  for (const report::MethodRecord& m : run.methods) failed = failed || failsRun(m.status);
  for (const report::SceneRecord& s : run.scenes) failed = failed || failsRun(s.result.status);
  run.state = interrupted ? "interrupted" : "complete";
  run.finished = report::nowIso8601();
  const std::optional<std::string> unrendered = report::writeRunOutputs(out, run);
  // A requested driver that could not start fails the run as not supported (exit 3).
  bool missing = false;
  for (const auto& [name, reason] : run.unavailable) {
    fmt::print("envmap-conform run: {} unavailable: {}\n", name, reason);
    missing = missing || !opt.drivers.empty();
  }
  const std::vector<report::Test> tests = report::testsOf(run);
  const std::vector<const report::Test*> failing = report::failuresOf(tests);
  constexpr size_t kListed = 20;
  for (size_t k = 0; k < failing.size() && k < kListed; ++k)
    fmt::print("  {} {}: {}\n", statusName(failing[k]->status), failing[k]->id,
               failing[k]->headline);
  if (failing.size() > kListed)
    fmt::print("  and {} more (failures.csv lists every one)\n", failing.size() - kListed);
  fmt::print("envmap-conform run: {}: {}; results in {}\n",
             interrupted ? "INTERRUPTED"
             : failed    ? "FAIL"
             : missing   ? "NOT SUPPORTED (a requested driver is unavailable)"
                         : "PASS",
             report::countsLine(report::tally(tests)),
             (out / (unrendered ? "results.json" : "report.html")).string());
  return failed || interrupted ? 1 : missing ? kNotSupported : 0;
}

void addRunCommand(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "run",
      "the conformance run: every case on every available driver; writes results.json, "
      "junit.xml and report.html");
  sub->add_option("--driver", opt->drivers,
                  driverHelp("drivers (default: every one offered here; a bare backend takes "
                             "one device, see --device)"))
      ->check(driverNameCheck());
  sub->add_option("--device", opt->device,
                  "with --driver vulkan: the device named so (e.g. swiftshader) or whose name "
                  "contains this");
  sub->add_option("--filter", opt->filters,
                  "globs over item names ('lookup/*', 'methods/reflect/*', 'scene/seed') or full "
                  "names as --list, results and junit print them "
                  "('vulkan.lavapipe.lookup.corners.fragment'); a scene frame's name selects the "
                  "whole scene study (default: all)");
  sub->add_flag("--list", opt->list,
                "print the full name of every item the run would run (after --filter, --stage, "
                "--shard), one a line, and exit");
  sub->add_option("--rerun-failures", opt->rerunFailures,
                  "run again the items that failed in this results.json (with any --filter)")
      ->check(CLI::ExistingFile);
  sub->add_option("--stage", opt->stages, "stages (default: both)")
      ->check(CLI::IsMember(stageNames()));
  sub->add_option("--samples", opt->samples, "samples per random case")
      ->check(wholeIn(1, uint64_t(1) << 32))
      ->capture_default_str();
  sub->add_flag("!--no-methods", opt->methods, "skip the method measurements");
  sub->add_flag("!--no-scenes", opt->scenes, "skip the seed's scene (scene/seed)");
  sub->add_option("--scene-budget", opt->sceneBudget,
                  "the scene's error budget: p50|p99|p99.9|max<=LIMIT deg|texel")
      ->capture_default_str();
  sub->add_option("--method-samples", opt->methodSamples, "samples per method measurement")
      ->check(wholeIn(1024, uint64_t(1) << 28))
      ->capture_default_str();
  sub->add_option("--method-repeats", opt->methodRepeats, "timed runs per method (the median)")
      ->check(wholeIn(1, 100))
      ->capture_default_str();
  sub->add_option("--seed", opt->seed, "seed of the random cases")
      ->check(wholeIn(0, UINT64_MAX))
      ->capture_default_str();
  sub->add_flag("--reverse", opt->reverse,
                "run each driver's items in reverse order (verdicts must not change)");
  sub->add_option("--out", opt->out, "output folder")->capture_default_str();
  sub->add_option("--shard", opt->shard, "I/N: run every N-th item from the I-th (0-based)")
      ->capture_default_str();
  sub->add_option("--fraction", opt->fraction,
                  "N: run every N-th item, as deqp-runner's --fraction (with --fraction-start)")
      ->check(wholeIn(1, 1u << 20));
  sub->add_option("--fraction-start", opt->fractionStart,
                  "K: with --fraction, start at the K-th item (counted from 1)")
      ->check(wholeIn(1, 1u << 20));
  sub->add_option("--goldens", opt->goldens,
                  "folder of <driver>-expected.txt (or -fails.txt), -flakes.txt and -skips.txt "
                  "(default: the goldens/ of the program's source tree)");
  sub->add_option("--timeout", opt->timeout, "seconds an item may take before its worker is killed")
      ->check(wholeIn(1, 86400))
      ->capture_default_str();
  sub->callback([opt] {
    const int status = runAll(*opt);
    if (status != 0) throw RunFailed(status);
  });
}

}  // namespace envmap::cli
