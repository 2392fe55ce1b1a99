#include "baseline_command.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <set>

#include <fmt/format.h>

#include "compare.hpp"
#include "envmap/driver.hpp"
#include "exits.hpp"
#include "input.hpp"
#include "junit.hpp"
#include "options.hpp"
#include "render.hpp"
#include "results.hpp"
#include "run.hpp"

namespace envmap::cli {
namespace {

namespace fs = std::filesystem;
using report::RunResults;

// A results file or a baseline that cannot be read is bad input (exit 2).
template <typename Fn>
auto readOrFail(Fn&& read) {
  try {
    return read();
  } catch (const std::exception& e) {
    throw InputError(e.what());
  }
}

void writeRun(const fs::path& dir, const RunResults& run) {
  createOutDir(dir, "--out");
  report::writeRunOutputs(dir, run);
}

struct RecordOptions {
  Options run;
  std::string from, outFile;
};

// A folder removed when it goes out of scope, whatever happened.
struct Scratch {
  fs::path dir;
  ~Scratch() {
    std::error_code ec;
    if (!dir.empty()) fs::remove_all(dir, ec);
  }
};

void record(RecordOptions o) {
  checkOutFile(o.outFile, "--out");
  if (!o.from.empty()) checkInFile(o.from, "--from");
  fs::path results = o.from;
  Scratch scratch;
  if (results.empty()) {  // run the cases now, beside the baseline
    o.run.methods = false;
    scratch.dir = fs::absolute(o.outFile).parent_path() / fmt::format(".baseline-run-{}", getpid());
    o.run.out = scratch.dir.string();
    runAll(o.run);
    results = scratch.dir / "results.json";
  }
  const RunResults run = readOrFail([&] { return report::readResults(results); });
  // A baseline is what a driver does, not where its process died.
  size_t lost = 0;
  for (const report::CaseRecord& c : run.cases)
    lost += c.status == Status::Crash || c.status == Status::Timeout || c.status == Status::NotRun;
  if (run.state != "complete" || lost > 0)
    throw RecordRefused(fmt::format(
        "{}: the run is {} with {} case(s) crashed, timed out or not run: no baseline written",
        results.string(), run.state, lost));
  // A backend's name ("vulkan") stands for the first of its drivers that ran.
  std::string driver = o.run.drivers.front();
  for (const DriverIdentity& d : run.drivers)
    if (driver.find('/') == std::string::npos && d.name.rfind(driver + "/", 0) == 0) {
      driver = d.name;
      break;
    }
  const std::string text = readOrFail([&] { return report::baselineText(run, driver); });
  report::writeAtomically(o.outFile, text);
  if (o.from.empty()) fs::remove_all(o.run.out);
  fmt::print("baseline of {} ({} cases) written to {}\n", driver,
             std::count_if(run.cases.begin(), run.cases.end(),
                           [&](const auto& c) { return c.driver == driver; }),
             o.outFile);
}

struct CompareOptions {
  std::string baseline, results = "out/results.json";
};

void compare(const CompareOptions& o) {
  RunResults run = readOrFail([&] { return report::readResults(o.results); });
  checkInFile(o.baseline, "--baseline");
  const nlohmann::json baseline = readOrFail([&] {
    std::ifstream in(o.baseline);
    if (!in) throw std::runtime_error(o.baseline + ": cannot open");
    try {
      return nlohmann::json::parse(in);
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("{}: {}", o.baseline, e.what()));
    }
  });
  const report::Comparison cmp =
      readOrFail([&] { return report::compareWithBaseline(baseline, o.baseline, run); });
  fmt::print("{}\n", cmp.summary());
  // Into the results and the report beside them (a comparison against the same file replaces
  // an earlier one).
  nlohmann::json kept = nlohmann::json::array();
  for (const auto& c : run.comparisons)
    if (c.at("baseline") != o.baseline) kept.push_back(c);
  kept.push_back(report::toJson(cmp));
  run.comparisons = kept;
  const fs::path folder = fs::path(o.results).parent_path();
  writeRun(folder.empty() ? fs::path(".") : folder, run);
  if (cmp.regressed()) throw RunFailed(1);
}

struct MergeOptions {
  std::vector<std::string> inputs;
  std::string out = "out";
};

void merge(const MergeOptions& o) {
  checkOutDir(o.out, "--out");
  RunResults merged;
  std::set<std::string> ids;
  std::vector<std::pair<fs::path, std::string>> sceneImages;  // input folder, images path
  bool complete = true;
  for (const std::string& file : o.inputs) {
    RunResults part = readOrFail([&] { return report::readResults(file); });
    complete = complete && part.state == "complete";
    if (merged.started.empty() || part.started < merged.started) merged.started = part.started;
    merged.finished = std::max(merged.finished, part.finished);
    if (merged.options.empty()) merged.options = part.options;
    merged.options["merged_from"].push_back(file);
    for (const DriverIdentity& d : part.drivers) {
      const auto same = std::find_if(merged.drivers.begin(), merged.drivers.end(),
                                     [&](const DriverIdentity& m) { return m.name == d.name; });
      if (same == merged.drivers.end())
        merged.drivers.push_back(d);
      else if (same->driverVersion != d.driverVersion || same->device != d.device)
        throw InputError(fmt::format("{}: driver {} is {} {}, another shard's is {} {}", file,
                                     d.name, d.device, d.driverVersion, same->device,
                                     same->driverVersion));
    }
    for (const auto& u : part.unavailable)
      if (std::find(merged.unavailable.begin(), merged.unavailable.end(), u) ==
          merged.unavailable.end())
        merged.unavailable.push_back(u);
    for (report::CaseRecord& c : part.cases) {
      if (!ids.insert(c.id()).second)
        throw InputError(fmt::format("{}: case {} is in another input too", file, c.id()));
      merged.cases.push_back(std::move(c));
    }
    for (report::MethodRecord& m : part.methods) merged.methods.push_back(std::move(m));
    for (report::SceneRecord& sc : part.scenes) {
      if (!ids.insert(sc.id()).second)
        throw InputError(fmt::format("{}: scene {} is in another input too", file, sc.id()));
      sceneImages.emplace_back(fs::path(file).parent_path(), sc.images);
      merged.scenes.push_back(std::move(sc));
    }
  }
  // Each scene's images come along from its input's folder (the report converts them).
  for (const auto& [from, images] : sceneImages) {
    if (images.empty()) continue;
    for (const char* image :
         {"-frame.ppm", "-oracle.ppm", "-heat.ppm", "-frame.png", "-oracle.png", "-heat.png"}) {
      const fs::path source = from / (images + image), target = fs::path(o.out) / (images + image);
      if (!fs::exists(source)) continue;
      fs::create_directories(target.parent_path());
      if (!fs::exists(target) || !fs::equivalent(source, target))
        fs::copy_file(source, target, fs::copy_options::overwrite_existing);
    }
  }
  merged.state = complete ? "complete" : "interrupted";
  writeRun(o.out, merged);
  fmt::print("merged {} results ({} cases, {} methods, {} scenes) into {}\n", o.inputs.size(),
             merged.cases.size(), merged.methods.size(), merged.scenes.size(),
             (fs::path(o.out) / "results.json").string());
}

}  // namespace

void addBaselineCommands(CLI::App& app) {
  CLI::App* baseline = app.add_subcommand("baseline", "goldens: record a driver's baseline");
  baseline->require_subcommand(1);
  auto rec = std::make_shared<RecordOptions>();
  CLI::App* r = baseline->add_subcommand(
      "record",
      "record a driver's baseline: per case its status, counts, readback digest and alternatives");
  rec->run.drivers.resize(1);
  r->add_option("--driver", rec->run.drivers.front(), driverHelp("the driver"))
      ->required()
      ->check(driverNameCheck());
  r->add_option("--out", rec->outFile, "the baseline file to write (JSON, one case per line)")
      ->required();
  r->add_option("--from", rec->from,
                "an existing results.json to record from (default: run the cases now)");
  r->add_option("--filter", rec->run.filters, "case name globs (default: all)");
  r->add_option("--samples", rec->run.samples, "samples per random case")
      ->check(wholeIn(1, uint64_t(1) << 32))
      ->capture_default_str();
  r->add_option("--seed", rec->run.seed, "seed of the random cases")
      ->check(wholeIn(0, UINT64_MAX))
      ->capture_default_str();
  r->add_option(
      "--device", rec->run.device,
      "with --driver vulkan: the device named so (e.g. swiftshader) or whose name contains this");
  r->callback([rec] { record(*rec); });

  auto cmp = std::make_shared<CompareOptions>();
  CLI::App* c = app.add_subcommand(
      "compare",
      "compare a run with a baseline: unchanged, changed within tolerance, fixed, regressed, new, "
      "missing; exit 1 on a regression");
  c->add_option("--baseline", cmp->baseline, "the baseline file")->required();
  c->add_option("results", cmp->results,
                "the run's results.json; the comparison is written into it and its report")
      ->capture_default_str();
  c->callback([cmp] { compare(*cmp); });

  auto mg = std::make_shared<MergeOptions>();
  CLI::App* m = app.add_subcommand(
      "merge", "combine results.json files (shards of one run) into one run and report");
  m->add_option("inputs", mg->inputs, "results.json files")->required();
  m->add_option("--out", mg->out, "output folder")->capture_default_str();
  m->callback([mg] { merge(*mg); });
}

}  // namespace envmap::cli
