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

#include "cases.hpp"
#include "envmap/driver.hpp"
#include "expectations.hpp"
#include "input.hpp"
#include "junit.hpp"
#include "methods.hpp"
#include "options.hpp"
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

bool selected(const std::string& name, const std::vector<std::string>& filters) {
  if (filters.empty()) return true;
  for (const std::string& f : filters)
    if (matches(f, name)) return true;
  return false;
}

// A progress bar on a terminal, a line per item otherwise.
class Progress {
 public:
  explicit Progress(size_t total) : total_(total), tty_(isatty(STDOUT_FILENO)) {}
  void show(size_t done, const std::string& what) {
    if (!tty_) return;
    constexpr int kWidth = 24;
    const int filled = int(kWidth * done / std::max<size_t>(1, total_));
    fmt::print("\r[{}{}] {}/{} {:<60.60}", std::string(filled, '#'),
               std::string(kWidth - filled, '.'), done, total_, what);
    std::fflush(stdout);
  }
  void line(const std::string& text) {
    if (tty_) fmt::print("\r{:<100}\r", "");
    fmt::print("{}\n", text);
    std::fflush(stdout);
  }

 private:
  size_t total_;
  bool tty_;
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

  // Starts the driver and runs items [from, end).
  void run(const std::string& driverName, const std::vector<Item>& items, size_t from) {
    DriverStart start = createDriver(driverName, {opt_.device});
    if (!start.driver) {
      send({{"event", "unavailable"}, {"reason", start.reason}});
      return;
    }
    Driver& driver = *start.driver;
    send({{"event", "driver"}, {"identity", report::identityToJson(driver.identity())}});
    const JudgeOptions judge = JudgeOptions::forDriver(driver.identity());
    for (size_t k = from; k < items.size(); ++k) {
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
    CaseRecord r;
    r.driver = driver.identity().name;
    r.name = item.name;
    r.what = item.spec->what;
    r.distanceUnit = item.spec->distanceUnit;
    r.setup = item.setup;
    if (auto why = driver.unsupported(item.setup)) {
      r.status = "skipped";
      r.reason = *why;
      return r;
    }
    try {
      r.result = runCase(driver, *item.spec, item.setup.stage, judge, opt_.seed);
      r.status = report::statusOf(r.result);
      if (item.spec->characterize)  // undefined inputs: never failed, flagged if not deterministic
        r.status =
            r.result.nondeterministic || r.result.positionDependent ? "quality-warning" : "pass";
    } catch (const DriverError& e) {
      r.status = "fail";
      r.reason = fmt::format("driver error: {}", e.what());
    }
    if (injected("ENVMAP_INJECT_FAIL", id) || (firstRun && injected("ENVMAP_INJECT_FLAKE", id))) {
      r.status = "fail";
      r.result.notes.push_back("failure injected by a test hook (ENVMAP_INJECT_FAIL / _FLAKE)");
    }
    return r;
  }

  // A case, then, when it fails unexpectedly, once more: a different outcome is a flake.
  CaseRecord runItem(Driver& driver, const Item& item, const std::string& id,
                     const JudgeOptions& judge) {
    CaseRecord r = judged(driver, item, id, judge, true);
    if (r.status == "fail" && !expect_.expected.contains(id)) {
      CaseRecord again = judged(driver, item, id, judge, false);
      if (again.status != "fail") {
        again.status = "flake";
        again.result.notes.push_back(
            fmt::format("failed, then {} when run again{}", report::statusOf(again.result),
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
  const std::pair<size_t, size_t> shardOf = parseShard(opt.shard);
  const size_t shard = shardOf.first, shards = shardOf.second;
  const fs::path out = opt.out;
  checkOutDir(out, "--out");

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
  std::vector<std::vector<Item>> work(drivers.size());
  size_t index = 0, total = 0;
  for (size_t d = 0; d < drivers.size(); ++d) {
    auto consider = [&](Item item) {
      if (selected(item.name, opt.filters) && index++ % shards == shard)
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
    throw InputError(fmt::format("no case matches --filter {}", fmt::join(opt.filters, " ")));
  if (opt.reverse)
    for (std::vector<Item>& items : work) std::reverse(items.begin(), items.end());
  // Every input is checked before anything is written.
  std::vector<Expectations> expectations;
  for (const std::string& name : drivers)
    expectations.push_back(Expectations::load(opt.goldens, name));
  createOutDir(out, "--out");

  // Every case is listed from the start as not run, so a run that stops early says so.
  std::vector<std::vector<size_t>> slot(drivers.size());  // item -> its index in run.cases
  for (size_t d = 0; d < drivers.size(); ++d)
    for (const Item& item : work[d]) {
      slot[d].push_back(run.cases.size());
      if (!item.spec) continue;
      CaseRecord r;
      r.driver = drivers[d], r.name = item.name, r.what = item.spec->what;
      r.distanceUnit = item.spec->distanceUnit, r.setup = item.setup, r.reason = "not reached";
      run.cases.push_back(std::move(r));
    }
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

  Progress progress(total);
  // Ctrl-C or SIGTERM: the worker is stopped at once, the rest is marked interrupted, and
  // results.json, junit.xml and the report are still written.
  struct sigaction stop {};
  stop.sa_handler = [](int) { interrupted = true; };
  sigemptyset(&stop.sa_mask);
  sigaction(SIGINT, &stop, nullptr);
  sigaction(SIGTERM, &stop, nullptr);
  size_t done = 0;
  auto caseRecord = [&](size_t d, size_t k) -> CaseRecord& { return run.cases[slot[d][k]]; };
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
        Worker(fds[1], opt, expect).run(name, work[d], next);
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
            if (work[d][k].spec)
              caseRecord(d, k).status = "skipped",
                            caseRecord(d, k).reason = "driver " + e.at("reason").get<std::string>();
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
          for (const json& r : e.at("records")) {
            run.scenes.push_back(report::sceneFromJson(r));
            results.push_back(run.scenes.back().result);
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
          for (const SceneResult& r : results)
            if (report::failsRun(r.status) || r.status == "expected-fail")
              progress.line(fmt::format("{} {}: {}: {}", label, r.label, r.status, r.headline()));
          finished();
          continue;
        }
        if (event == "method") {
          if (e.contains("skipped")) {
            progress.line(
                fmt::format("{}: skipped: {}", label, e.at("skipped").get<std::string>()));
            continue;
          }
          run.methods.push_back(report::methodFromJson(e.at("record")));
          const MethodResult& m = run.methods.back().result;
          progress.line(fmt::format("{}: {:.1f}M samples/s, p99.9 {:.3g} ULP, {:.3g} deg, {}",
                                    label, m.samplesPerSecond / 1e6, m.ulps.p999, m.degrees.p999,
                                    run.methods.back().status));
          finished();
          continue;
        }
        CaseRecord& record = caseRecord(d, k);
        record = report::caseFromJson(e.at("record"));
        const CaseResult& r = record.result;
        progress.line(fmt::format(
            "{}: {}{}{}", label, record.status,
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
          if (work[d][k].spec)
            caseRecord(d, k).status = "crash",
                          caseRecord(d, k).reason =
                              "the driver's process " + lost + " while starting the driver";
        progress.line(fmt::format("{}: crashed while starting: {}", name, lost));
        done += work[d].size() - next;
        break;
      }
      if (interrupted) break;  // the item in progress stays not-run, marked interrupted below
      if (current == kNone) continue;  // the worker finished its items (or stopped between them)
      // The worker died or hung in item `lostItem`: record it, then go on after it.
      const size_t lostItem = current;
      const Item& item = work[d][lostItem];
      const std::string status = lost == "timeout" ? "timeout" : "crash";
      const std::string reason =
          lost == "timeout"
              ? fmt::format("no answer within {} s; the worker was killed", opt.timeout)
              : "the driver's process " + lost;
      if (item.spec) {
        CaseRecord& record = caseRecord(d, lostItem);
        std::string note;
        record.status = expect.apply(item.id(name), status, note);
        record.reason = reason + (note.empty() ? "" : "; " + note);
      } else {
        CaseRecord r;  // a method lost this way still shows in the cases table
        r.driver = name, r.name = item.name, r.setup = item.setup, r.status = status,
        r.reason = reason;
        run.cases.push_back(std::move(r));
      }
      progress.line(fmt::format("{} {} {}: {}: {}", name, item.name, stageName(item.setup.stage),
                                status, reason));
      save();
      next = lostItem + 1;
      ++done;
    }
  }
  bool failed = false;
  for (CaseRecord& c : run.cases) {
    if (c.status == "not-run" && interrupted) c.reason = "interrupted";
    failed = failed || report::failsRun(c.status);
  }
  for (const report::MethodRecord& m : run.methods) failed = failed || report::failsRun(m.status);
  for (const report::SceneRecord& s : run.scenes)
    failed = failed || report::failsRun(s.result.status);
  run.state = interrupted ? "interrupted" : "complete";
  run.finished = report::nowIso8601();
  save();
  report::writeAtomically(out / "junit.xml", report::junitXml(run));
  const std::optional<std::string> unrendered = report::renderReport(out / "results.json", out);
  if (unrendered)
    fmt::print(stderr, "envmap-conform: no report.html: {} (results.json and junit.xml are kept)\n",
               *unrendered);
  // A requested driver that could not start fails the run as not supported (exit 3).
  bool missing = false;
  for (const auto& [name, reason] : run.unavailable) {
    fmt::print("envmap-conform run: {} unavailable: {}\n", name, reason);
    missing = missing || !opt.drivers.empty();
  }
  fmt::print("envmap-conform run: {} ({} cases, {} methods); results in {}\n",
             interrupted ? "interrupted"
             : failed    ? "FAILED"
             : missing   ? "NOT SUPPORTED: a requested driver is unavailable"
                         : "passed",
             run.cases.size(), run.methods.size(),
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
                  "drivers: gl-osmesa, vulkan (one device, see --device) or vulkan/<device> "
                  "(default: every one offered here)")
      ->check(driverNameCheck());
  sub->add_option("--device", opt->device,
                  "with --driver vulkan: the device named so (e.g. swiftshader) or whose name "
                  "contains this");
  sub->add_option("--filter", opt->filters,
                  "case name globs, e.g. 'lookup/*' or 'methods/reflect/*' (default: all)");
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
  sub->add_option("--goldens", opt->goldens,
                  "folder of <driver>-expected.txt and <driver>-flakes.txt")
      ->capture_default_str();
  sub->add_option("--timeout", opt->timeout, "seconds an item may take before its worker is killed")
      ->check(wholeIn(1, 86400))
      ->capture_default_str();
  sub->callback([opt] {
    const int status = runAll(*opt);
    if (status != 0) throw RunFailed(status);
  });
}

}  // namespace envmap::cli
