#include "worker.hpp"

#include <sys/prctl.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "case_run.hpp"
#include "methods.hpp"
#include "protocol.hpp"
#include "results.hpp"

namespace envmap::cli {
namespace {

using nlohmann::json;
using report::CaseRecord;

bool injected(const char* hook, const std::string& id) {
  const char* glob = std::getenv(hook);
  return glob && matches(glob, id);
}

class Worker {
 public:
  Worker(int fd, const Options& opt, const Plan& plan, const Expectations& expect)
      : fd_(fd), opt_(opt), plan_(plan), expect_(expect) {}

  void send(Event e, json j) {
    j["event"] = eventName(e);
    const std::string line = j.dump() + "\n";
    for (size_t off = 0; off < line.size();) {
      const ssize_t n = write(fd_, line.data() + off, line.size() - off);
      if (n <= 0) _exit(3);  // the supervisor is gone
      off += size_t(n);
    }
  }

  void run(size_t d, size_t from, const std::vector<bool>& skip) {
    const std::string& driverName = plan_.drivers[d];
    const std::vector<Item>& items = plan_.work[d];
    DriverStart start = createDriver(driverName, {opt_.device});
    if (!start.driver) {
      send(Event::Unavailable, {{"reason", start.reason}});
      return;
    }
    Driver& driver = *start.driver;
    send(Event::Driver, {{"identity", report::identityToJson(driver.identity())}});
    const JudgeOptions judge = JudgeOptions::forDriver(driver.identity());
    for (size_t k = from; k < items.size(); ++k) {
      if (skip[k]) continue;  // listed in the driver's skips: already recorded so
      const Item& item = items[k];
      const std::string id = item.id(driverName);
      send(Event::Start, {{"item", k}});
      if (injected("ENVMAP_INJECT_CRASH", id)) {
        std::signal(SIGSEGV, SIG_DFL);  // a crash as a driver's would be, whoever handles SEGV
        std::raise(SIGSEGV);
      }
      while (injected("ENVMAP_INJECT_HANG", id)) std::this_thread::sleep_for(std::chrono::hours(1));
      switch (item.kind) {
        case ItemKind::Scene:
          if (!scene(driver, judge, k)) return;
          break;
        case ItemKind::Method:
          method(driver, item, id, judge, k);
          break;
        case ItemKind::Case:
          send(Event::Case,
               {{"item", k}, {"record", report::caseToJson(runItem(driver, item, id, judge))}});
          break;
      }
    }
    start.driver.reset();  // before exit: Mesa tears down in its own atexit handlers
  }

 private:
  // False when a file could not be written: the run cannot go on.
  bool scene(Driver& driver, const JudgeOptions& judge, size_t k) {
    const SceneBudget& budget = plan_.budget;
    json records = json::array();
    try {
      for (report::SceneRecord& r : runSceneStudy(driver, plan_.study, budget, opt_.out, judge, 3,
                                                  plan_.map ? &*plan_.map : nullptr)) {
        r.result.status = expect_.apply(r.id(), r.result.status, r.note);
        records.push_back(report::sceneToJson(r));
      }
    } catch (const report::DiskError& e) {  // the scene's images: not the driver's fault
      send(Event::DiskError, {{"item", k}, {"error", e.what()}});
      return false;
    }
    send(Event::Scene, {{"item", k}, {"records", records}});
    return true;
  }

  void method(Driver& driver, const Item& item, const std::string& id, const JudgeOptions& judge,
              size_t k) {
    json j = {{"item", k}};
    if (auto why = driver.unsupported(item.setup)) {
      j["skipped"] = *why;
    } else {
      report::MethodRecord m{
          driver.identity().name,
          measureMethod(driver, item.setup, opt_.methodSamples, opt_.methodRepeats, judge),
          Status::Pass, ""};
      m.status = expect_.apply(id, report::methodStatus(m.result), m.note);
      j["record"] = report::methodToJson(m);
    }
    send(Event::Method, j);
  }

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
  const Plan& plan_;
  const Expectations& expect_;
};

}  // namespace

void runWorker(int fd, const Options& opt, const Plan& plan, size_t d, size_t from,
               const std::vector<bool>& skip, const Expectations& expect) {
  Worker(fd, opt, plan, expect).run(d, from, skip);
}

void dieWithParent() {
  const pid_t parent = getppid();
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(3);  // the parent died before the line above
}

}  // namespace envmap::cli
