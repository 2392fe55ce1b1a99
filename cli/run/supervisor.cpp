#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "child.hpp"
#include "exits.hpp"
#include "expectations.hpp"
#include "methods.hpp"
#include "outcome.hpp"
#include "plan.hpp"
#include "protocol.hpp"
#include "render.hpp"
#include "results.hpp"
#include "run.hpp"
#include "worker.hpp"

namespace envmap::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using report::CaseRecord;
using report::RunResults;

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
    const double s = since(start_);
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

// The parent's side of a run: the records (every item listed from the start as not run, so a
// run that stops early says so), a worker per driver at a time, what comes back, and the saves.
class Supervisor {
 public:
  Supervisor(const Options& opt, const Plan& plan, std::vector<Expectations> expectations)
      : opt_(opt),
        plan_(plan),
        expect_(std::move(expectations)),
        out_(opt.out),
        frames_(plan.study.candidates.size() + plan.study.gallery.size()),
        progress_(plan.total) {
    run_.started = report::nowIso8601();
    run_.options = {{"drivers", opt.drivers},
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
    if (!opt.sceneMap.empty()) run_.options["scene_map"] = opt.sceneMap;
    run_.unavailable = plan.unavailable;
    listEveryItem();
    save();
    skipListed();
  }

  void superviseAll() {
    for (size_t d = 0; d < plan_.drivers.size() && !interrupted; ++d) supervise(d);
  }

  // Writes the outputs and says how the run ended; the exit status.
  int finish() {
    for (CaseRecord& c : run_.cases)
      if (c.status == Status::NotRun && interrupted) c.reason = "interrupted";
    for (report::MethodRecord& m : run_.methods)
      if (m.status == Status::NotRun && interrupted) m.note = "interrupted";
    for (report::SceneRecord& s : run_.scenes)
      if (s.result.status == Status::NotRun && interrupted) s.result.reason = "interrupted";
    run_.state = interrupted ? "interrupted" : "complete";
    run_.finished = report::nowIso8601();
    const std::optional<std::string> unrendered = report::writeRunOutputs(out_, run_);
    // A requested driver that could not start fails the run as not supported (exit 3).
    bool missing = false;
    for (const auto& [name, reason] : run_.unavailable) {
      fmt::print("envmap-conform run: {} unavailable: {}\n", name, reason);
      missing = missing || !opt_.drivers.empty();
    }
    const std::vector<report::Test> tests = report::testsOf(run_);
    const std::vector<const report::Test*> failing = report::failuresOf(tests);
    constexpr size_t kListed = 20;
    for (size_t k = 0; k < failing.size() && k < kListed; ++k)
      fmt::print("  {} {}: {}\n", statusName(failing[k]->status), failing[k]->id,
                 failing[k]->headline);
    if (failing.size() > kListed)
      fmt::print("  and {} more (failures.csv lists every one)\n", failing.size() - kListed);
    const bool failed = !failing.empty();
    fmt::print("envmap-conform run: {}: {}; results in {}\n",
               interrupted ? "INTERRUPTED"
               : failed    ? "FAIL"
               : missing   ? "NOT SUPPORTED (a requested driver is unavailable)"
                           : "PASS",
               report::countsLine(report::tally(tests)),
               (out_ / (unrendered ? "results.json" : "report.html")).string());
    return failed || interrupted ? 1 : missing ? kNotSupported : 0;
  }

 private:
  void listEveryItem() {
    slot_.resize(plan_.drivers.size());
    for (size_t d = 0; d < plan_.drivers.size(); ++d)
      for (const Item& item : plan_.work[d]) switch (item.kind) {
          case ItemKind::Scene:
            slot_[d].push_back(run_.scenes.size());
            for (const auto* list : {&plan_.study.candidates, &plan_.study.gallery})
              for (const SceneSetup& s : *list) {
                report::SceneRecord r;
                r.driver = plan_.drivers[d], r.result.setup = s, r.result.label = sceneLabel(s);
                r.result.status = Status::NotRun, r.result.reason = "not reached";
                run_.scenes.push_back(std::move(r));
              }
            break;
          case ItemKind::Method: {
            slot_[d].push_back(run_.methods.size());
            report::MethodRecord m;
            m.driver = plan_.drivers[d], m.result.setup = item.setup;
            m.result.operation = operationOf(item.setup.kind);
            m.status = Status::NotRun, m.note = "not reached";
            run_.methods.push_back(std::move(m));
            break;
          }
          case ItemKind::Case: {
            slot_[d].push_back(run_.cases.size());
            CaseRecord r;
            r.driver = plan_.drivers[d], r.name = item.name, r.what = item.spec->what;
            r.distanceUnit = item.spec->distanceUnit, r.setup = item.setup;
            r.reason = "not reached";
            run_.cases.push_back(std::move(r));
            break;
          }
        }
  }

  // Items the driver's skips list (expectations.hpp) are recorded as skipped and not run.
  void skipListed() {
    skips_.resize(plan_.drivers.size());
    for (size_t d = 0; d < plan_.drivers.size(); ++d)
      for (size_t k = 0; k < plan_.work[d].size(); ++k) {
        bool listed = false;
        for (const std::string& n : fullNames(plan_, plan_.work[d][k], plan_.drivers[d]))
          listed = listed || expect_[d].listedSkip(n);
        skips_[d].push_back(listed);
        if (listed)
          mark(d, k, Status::Skipped,
               "listed in " + driverFileStem(plan_.drivers[d]) + "-skips.txt"),
              ++done_;
      }
  }

  // Marks item k of driver d, whatever its kind, as ended so.
  void mark(size_t d, size_t k, Status status, const std::string& reason) {
    const size_t at = slot_[d][k];
    switch (plan_.work[d][k].kind) {
      case ItemKind::Scene:
        for (size_t f = 0; f < frames_; ++f)
          run_.scenes[at + f].result.status = status, run_.scenes[at + f].result.reason = reason;
        break;
      case ItemKind::Method:
        run_.methods[at].status = status, run_.methods[at].note = reason;
        break;
      case ItemKind::Case:
        run_.cases[at].status = status, run_.cases[at].reason = reason;
        break;
    }
  }

  void save() {
    report::writeAtomically(out_ / "results.json", report::toJson(run_).dump(1) + "\n");
    dirty_ = false;
    lastSave_ = std::chrono::steady_clock::now();
  }
  // While items finish, in every phase (cases, methods, the scene), results.json is rewritten
  // at most once a second and at most about a second after an item finished, also while the
  // next one runs long: whole, it grows with every case (megabytes by the end), and writing it
  // per case cost more than the cases; a run killed with SIGKILL keeps what had finished.
  void saveSoon() {
    if (dirty_ && std::chrono::steady_clock::now() - lastSave_ >= std::chrono::seconds(1)) save();
  }
  void finished() {
    dirty_ = true;
    saveSoon();
  }

  // Workers for driver d, one at a time, each going on after the item the last one lost.
  void supervise(size_t d) {
    const std::vector<Item>& work = plan_.work[d];
    for (size_t next = 0; next < work.size() && !interrupted;) {
      int fds[2];
      if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
      std::fflush(nullptr);
      const pid_t pid = fork();
      if (pid == 0) {  // the worker
        close(fds[0]);
        dieWithParent();
        std::signal(SIGINT, SIG_IGN);  // the supervisor decides when to stop
        std::signal(SIGTERM, SIG_IGN);
        runWorker(fds[1], opt_, plan_, d, next, skips_[d], expect_[d]);
        close(fds[1]);
        _exit(0);
      }
      close(fds[1]);
      std::string lost;
      const size_t current = listen(d, pid, fds[0], next, lost);
      close(fds[0]);
      if (!identified_.contains(d) && next < work.size()) {  // died starting: nothing can run
        for (size_t k = next; k < work.size(); ++k)
          mark(d, k, Status::Crash, "the driver's process " + lost + " while starting the driver");
        progress_.line(fmt::format("{}: crashed while starting: {}", plan_.drivers[d], lost));
        done_ += work.size() - next;
        break;
      }
      if (interrupted) break;  // the item in progress stays not-run, marked interrupted later
      if (current == kNone) continue;  // the worker finished its items (or stopped between them)
      lose(d, current, lost);
      next = current + 1;
    }
  }

  static constexpr size_t kNone = SIZE_MAX;

  // Reads driver d's worker until it ends; the item it was in when it died or hung (kNone when
  // between items), with how it ended in `lost`. `next` follows the finished items.
  size_t listen(size_t d, pid_t pid, int fd, size_t& next, std::string& lost) {
    LineReader reader(fd);
    size_t current = kNone;  // the item started and not finished
    std::string line;
    while (true) {
      const auto status = reader.next(
          line, current != kNone ? std::chrono::seconds(opt_.timeout) : std::chrono::seconds(3600),
          [this] { saveSoon(); });
      if (status != LineReader::Status::Line) {
        if (status != LineReader::Status::Eof) kill(pid, SIGKILL);
        int exit = 0;
        waitpid(pid, &exit, 0);
        lost = status == LineReader::Status::Timeout ? "timeout" : exitDescription(exit);
        return current;
      }
      const json e = json::parse(line);
      const std::optional<Event> event = eventFromName(e.at("event").get<std::string>());
      if (!event) throw std::runtime_error("a worker sent an unknown event: " + line.substr(0, 80));
      switch (*event) {
        case Event::Unavailable: {
          const std::string reason = e.at("reason");
          run_.unavailable.emplace_back(plan_.drivers[d], reason);
          progress_.line(fmt::format("{}: {}", plan_.drivers[d], reason));
          for (size_t k = next; k < plan_.work[d].size(); ++k)
            mark(d, k, Status::Skipped, "driver " + reason);
          done_ += plan_.work[d].size() - next;
          next = plan_.work[d].size();
          continue;
        }
        case Event::DiskError:  // a file the worker wrote: the run cannot go on
          kill(pid, SIGKILL);
          waitpid(pid, nullptr, 0);
          throw report::DiskError(e.at("error").get<std::string>());
        case Event::Driver:
          if (identified_.insert(d).second)
            run_.drivers.push_back(report::identityFromJson(e.at("identity")));
          continue;
        case Event::Start:
          current = e.at("item");
          progress_.show(done_, label(d, current));
          continue;
        case Event::Case:
        case Event::Method:
        case Event::Scene:
          break;
      }
      const size_t k = e.at("item");
      current = kNone;
      next = k + 1;
      ++done_;
      if (*event == Event::Scene) onScene(d, k, e.at("records"));
      if (*event == Event::Method) onMethod(d, k, e);
      if (*event == Event::Case) onCase(d, k, e.at("record"));
      finished();
    }
  }

  std::string label(size_t d, size_t k) const {
    const Item& item = plan_.work[d][k];
    return fmt::format("{} {} {}", plan_.drivers[d], item.name, stageName(item.setup.stage));
  }

  void onScene(size_t d, size_t k, const json& records) {
    if (records.size() != frames_)
      throw std::runtime_error(
          fmt::format("the scene study sent {} frames, not {}", records.size(), frames_));
    const SceneBudget& budget = plan_.budget;
    std::vector<SceneResult> results;
    size_t f = slot_[d][k];
    for (const json& r : records) {
      run_.scenes[f] = report::sceneFromJson(r);
      results.push_back(run_.scenes[f++].result);
    }
    const std::string at = label(d, k);
    for (const std::string m : {"mirror", "glass-high"}) {
      std::vector<SceneResult> mine;
      for (const SceneResult& r : results)
        if (r.setup.material == m && !r.setup.seedMap) mine.push_back(r);
      const auto best = cheapestSetup(mine, budget);
      progress_.line(best ? fmt::format("{}: {} cheapest meeting {}: {} ({:.3g}, {:.3f} ms)", at, m,
                                        budget.text(), mine[*best].label,
                                        budget.measure(mine[*best]), 1e3 * mine[*best].frameSeconds)
                          : fmt::format("{}: no {} setup meets {}", at, m, budget.text()));
    }
    for (const SceneResult& r : results) progress_.add(r.pixels, failsRun(r.status));
    for (const SceneResult& r : results)
      if (failsRun(r.status) || isExpected(r.status))
        progress_.line(
            fmt::format("{} {}: {}: {}", at, r.label, statusName(r.status), r.headline()));
  }

  void onMethod(size_t d, size_t k, const json& e) {
    if (e.contains("skipped")) {
      mark(d, k, Status::Skipped, e.at("skipped").get<std::string>());
      progress_.line(
          fmt::format("{}: skipped: {}", label(d, k), e.at("skipped").get<std::string>()));
      return;
    }
    report::MethodRecord& record = run_.methods[slot_[d][k]];
    record = report::methodFromJson(e.at("record"));
    const MethodResult& m = record.result;
    progress_.add(m.samples, failsRun(record.status));
    progress_.line(fmt::format("{}: {:.1f}M samples/s, p99.9 {:.3g} ULP, {:.3g} deg, {}",
                               label(d, k), m.samplesPerSecond / 1e6, m.ulps.p999, m.degrees.p999,
                               statusName(record.status)));
  }

  void onCase(size_t d, size_t k, const json& j) {
    CaseRecord& record = run_.cases[slot_[d][k]];
    record = report::caseFromJson(j);
    const CaseResult& r = record.result;
    progress_.add(r.samples, failsRun(record.status));
    progress_.line(fmt::format(
        "{}: {}{}{}", label(d, k), statusName(record.status),
        record.reason.empty() ? "" : " (" + record.reason + ")",
        r.samples ? fmt::format(" - {} samples, {:.1f}M samples/s, {}", r.samples,
                                r.seconds() > 0 ? r.samples / r.seconds() / 1e6 : 0.0, r.headline())
                  : ""));
  }

  // The worker died or hung in item k: record it (as the expectations take it).
  void lose(size_t d, size_t k, const std::string& lost) {
    const Item& item = plan_.work[d][k];
    const Status status = lost == "timeout" ? Status::Timeout : Status::Crash;
    const std::string reason =
        lost == "timeout"
            ? fmt::format("no answer within {} s; the worker was killed", opt_.timeout)
            : "the driver's process " + lost;
    std::string note;
    const Status ended = expect_[d].apply(item.id(plan_.drivers[d]), status, note);
    mark(d, k, ended, reason + (note.empty() ? "" : "; " + note));
    progress_.line(fmt::format("{}: {}: {}", label(d, k), statusName(status), reason));
    save();
    ++done_;
  }

  const Options& opt_;
  const Plan& plan_;
  const std::vector<Expectations> expect_;
  const fs::path out_;
  const size_t frames_;
  RunResults run_;
  std::vector<std::vector<size_t>> slot_;  // item k of driver d -> its record (a scene's first)
  std::vector<std::vector<bool>> skips_;
  std::set<size_t> identified_;  // drivers whose identity came
  bool dirty_ = false;           // results.json lags behind what finished
  std::chrono::steady_clock::time_point lastSave_;
  Progress progress_;
  size_t done_ = 0;
};

}  // namespace

int runAll(const Options& opt) {
  if (!opt.list) checkOutDir(opt.out, "--out");
  const std::optional<Plan> plan = makePlan(opt, discoverDrivers());
  if (!plan) return 0;  // nothing to rerun
  if (opt.list) {       // the full names, one a line, as --filter takes them
    for (size_t d = 0; d < plan->drivers.size(); ++d)
      for (const Item& item : plan->work[d])
        for (const std::string& n : fullNames(*plan, item, plan->drivers[d])) fmt::print("{}\n", n);
    return 0;
  }
  // Every input is checked before anything is written.
  std::vector<Expectations> expectations;
  const std::optional<fs::path> goldens = findGoldens(opt.goldens);
  for (const std::string& name : plan->drivers)
    expectations.push_back(goldens ? Expectations::load(*goldens, name) : Expectations{});
  createOutDir(opt.out, "--out");
  Supervisor supervisor(opt, *plan, std::move(expectations));
  // Ctrl-C or SIGTERM: the worker is stopped at once, the rest is marked interrupted, and
  // the outputs are still written.
  struct sigaction stop {};
  stop.sa_handler = [](int) { interrupted = true; };
  sigemptyset(&stop.sa_mask);
  sigaction(SIGINT, &stop, nullptr);
  sigaction(SIGTERM, &stop, nullptr);
  supervisor.superviseAll();
  return supervisor.finish();
}

}  // namespace envmap::cli
