#include "bench_command.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "envmap/driver.hpp"
#include "exits.hpp"
#include "generators.hpp"
#include "input.hpp"
#include "options.hpp"
#include "results.hpp"
#include "stream.hpp"

namespace envmap::cli {
namespace {

struct Options {
  std::vector<std::string> drivers, probes, stages;
  std::vector<std::string> mipMethods{"lod", "grad"}, mipFilters{"nearest", "linear"};
  std::string device, json;
  size_t samples = size_t(4) << 20;
  int repeats = 5;
  unsigned threads = 0;
  uint64_t seed = 1;
  bool serial = false;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// User plus system CPU seconds of the whole process so far, every thread (a software driver's
// too).
double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto sec = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
  return sec(u.ru_utime) + sec(u.ru_stime);
}

double peakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

// The bare program (suites/bench/bare_lookup.cpp) on the same device: NEAREST lookups of the
// 64 x 64 cube through the raw API, OpenGL's fragment stage or Vulkan's compute stage. Its
// median seconds for `samples`, or nothing with `why`.
std::optional<double> bareSeconds(const std::string& driver, const DriverIdentity& id, Stage stage,
                                  size_t samples, int repeats, std::string& why) {
  const bool vulkan = driver.rfind("vulkan", 0) == 0;
  if (stage != (vulkan ? Stage::Compute : Stage::Fragment)) {
    why = vulkan ? "the bare program runs Vulkan's compute stage"
                 : "the bare program runs GL's fragment stage";
    return std::nullopt;
  }
  std::error_code ec;
  const std::filesystem::path bare =
      std::filesystem::read_symlink("/proc/self/exe", ec).parent_path() / "bare_lookup";
  if (ec || !std::filesystem::exists(bare)) {
    why = "bare_lookup was not built";
    return std::nullopt;
  }
  auto quoted = [](const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  std::string env;
  if (vulkan)
    for (const DriverOffer& o : offeredDrivers())
      if (o.name == driver && !o.icd.empty())
        env = "VK_ICD_FILENAMES=" + quoted(o.icd) + " VK_DRIVER_FILES=" + quoted(o.icd) + " ";
  const std::string command =
      fmt::format("{}timeout 300 {} {} {} {} {} 2>&1", env, quoted(bare.string()),
                  vulkan ? "vulkan" : "gl", quoted(id.device), samples, repeats);
  std::string out;
  if (FILE* p = popen(command.c_str(), "r")) {
    char buf[4096];
    for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
    if (pclose(p) != 0) {
      why = "bare_lookup: " + trim(out).substr(0, 200);
      return std::nullopt;
    }
  }
  try {
    return nlohmann::json::parse(out).at("median_s").get<double>();
  } catch (const std::exception&) {
    why = "bare_lookup printed no result";
    return std::nullopt;
  }
}

template <typename T, typename Name>
std::vector<T> parseAll(const std::vector<std::string>& names, Name fromName) {
  std::vector<T> out;
  for (const std::string& n : names) out.push_back(*fromName(n));
  return out;
}

// A row of the table: a probe, and for the mip probe the method that picks the level and the
// filter within a level (the rows mip/lod/nearest .. mip/grad/linear: textureLod or textureGrad,
// NEAREST or LINEAR within each level; LINEAR between levels always).
struct BenchRow {
  ProbeKind kind;
  std::string name;
  Method method = Method::Builtin;
  bool bilinear = false;
};

std::vector<BenchRow> benchRows(const Options& opt) {
  std::vector<BenchRow> rows;
  for (const ProbeKind kind : parseAll<ProbeKind>(opt.probes, probeFromName)) {
    if (!mipmapped(kind)) {
      rows.push_back({kind, std::string(probeName(kind))});
      continue;
    }
    for (const std::string& m : opt.mipMethods)
      for (const std::string& f : opt.mipFilters)
        rows.push_back({kind, fmt::format("{}/{}/{}", probeName(kind), m, f), *methodFromName(m),
                        f == "linear"});
  }
  return rows;
}

void runBench(const Options& opt) {
  if (!opt.json.empty()) checkOutFile(opt.json, "--json");  // before the bench, not after
  std::vector<std::string> drivers = opt.drivers.empty() ? driverNames() : opt.drivers;
  const std::vector<BenchRow> rows = benchRows(opt);
  const auto stages = parseAll<Stage>(opt.stages, stageFromName);
  nlohmann::json records = nlohmann::json::array();
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  fmt::print(
      "{:<10} {:<15} {:<8} {:>9} {:>9} {:>9} {:>9} {:>9} {:>7} {:>7} {:>12} {:>8} {:>6} {:>9} "
      "{:>7}\n",
      "driver", "probe", "stage", "samples", "driver_s", "oracle_s", "harness_s", "total_s",
      "tot÷drv", "cpu_s", "verified/s", "rss_MiB", "fails", "bare_s", "alone÷bare");
  for (const std::string& name : drivers) {
    DriverStart start = createDriver(name, {opt.device});
    if (!start.driver) {
      fmt::print("{:<10} skipped: {}\n", name, start.reason);
      if (!opt.drivers.empty())
        throw NotSupported(fmt::format("driver {}: {}", name, start.reason));
      continue;
    }
    Driver& driver = *start.driver;
    for (const BenchRow& row : rows)
      for (Stage stage : stages) {
        const ProbeKind kind = row.kind;
        StreamPlan plan;
        plan.setup = {kind, stage, 64};
        if (mipmapped(kind)) {  // the full chain, LINEAR between levels
          plan.setup.method = row.method;
          plan.setup.mip = {fullChain(64), 0, 1000, -1000.0f, 1000.0f, true};
          plan.setup.mip.bilinear = row.bilinear;
        }
        if (compares(kind)) plan.setup.format = TexelFormat::D32f;  // LESS_OR_EQUAL
        plan.seed = opt.seed;
        plan.threads = opt.threads;
        plan.serial = opt.serial;
        plan.judge = JudgeOptions::forDriver(driver.identity());
        if (auto why = driver.unsupported(plan.setup)) {
          fmt::print("{:<10} {:<15} {:<8} skipped: {}\n", name, row.name, stageName(stage), *why);
          continue;
        }
        StreamVerifier verifier;
        plan.samples = std::min<size_t>(opt.samples, 2 * kChunkSamples);  // warm-up: compile
        verifier.run(driver, plan);  // the shaders, build the cube map, fault in the buffers
        plan.samples = opt.samples;
        std::vector<double> drv, ora, har, tot, cpu;
        uint64_t fails = 0;
        for (int r = 0; r < opt.repeats; ++r) {
          const double cpu0 = cpuSeconds();
          const CaseResult res = verifier.run(driver, plan);
          cpu.push_back(cpuSeconds() - cpu0);
          drv.push_back(res.driver.total());
          ora.push_back(res.oracleSeconds);
          har.push_back(res.harnessSeconds);
          tot.push_back(res.wallSeconds);
          fails = std::max(fails, res.count(Verdict::Fail));
        }
        nlohmann::json rec = {{"driver", name},
                              {"device", driver.identity().device},
                              {"probe", probeName(kind)},
                              {"row", row.name},
                              {"stage", stageName(stage)},
                              {"samples", opt.samples},
                              {"repeats", opt.repeats},
                              {"serial", opt.serial},
                              {"driver_s", median(drv)},
                              {"oracle_s", median(ora)},
                              {"harness_s", median(har)},
                              {"total_s", median(tot)},
                              {"verified_per_s", double(opt.samples) / median(tot)},
                              {"total_over_driver", median(tot) / median(drv)},
                              {"cpu_s", median(cpu)},
                              {"cores", cores},
                              {"peak_rss_mib", peakRssMiB()},
                              {"fails", fails}};
        // The bare program's time for the same lookups, and the suite's driver path over it:
        // driver.run() alone on inputs made beforehand (in the verified runs above the judging
        // shares the CPU with a software driver, which the bare program does not).
        std::string bareText = "-", ratioText = "-";
        if (kind == ProbeKind::Lookup) {
          std::string why;
          if (const auto bare =
                  bareSeconds(name, driver.identity(), stage, opt.samples, opt.repeats, why)) {
            const std::vector<glm::vec4> in = randomInputs(kind, opt.samples, opt.seed);
            std::vector<glm::vec4> out(opt.samples);
            std::vector<double> alone;
            for (int r = -1; r < opt.repeats; ++r) {
              const double t = driver.run(plan.setup, in, out).total();
              if (r >= 0) alone.push_back(t);
            }
            rec["bare_s"] = *bare;
            rec["driver_alone_s"] = median(alone);
            rec["driver_over_bare"] = median(alone) / *bare;
            bareText = fmt::format("{:.4f}", *bare);
            ratioText = fmt::format("{:.2f}", median(alone) / *bare);
          } else {
            rec["bare_s"] = nullptr;
            rec["bare_why"] = why;
          }
        }
        fmt::print(
            "{:<10} {:<15} {:<8} {:>9} {:>9.4f} {:>9.4f} {:>9.4f} {:>9.4f} {:>7.2f} {:>7.3f} "
            "{:>11.1f}M {:>8.0f} {:>6} {:>9} {:>7}\n",
            name, row.name, stageName(stage), opt.samples, median(drv), median(ora), median(har),
            median(tot), median(tot) / median(drv), median(cpu),
            double(opt.samples) / median(tot) / 1e6, peakRssMiB(), fails, bareText, ratioText);
        std::fflush(stdout);
        records.push_back(rec);
      }
  }
  if (!opt.json.empty()) {  // written whole or not at all
    report::writeAtomically(opt.json, records.dump(2) + "\n");
  }
}

}  // namespace

void addBenchCommand(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  const auto probes = probeNames();
  const auto stages = stageNames();
  opt->probes = probes;
  opt->stages = stages;
  CLI::App* sub = app.add_subcommand(
      "bench", "driver, oracle and harness time and verified samples/s (medians of repeats)");
  sub->add_option("--driver", opt->drivers, driverHelp("drivers (default: every one offered here)"))
      ->check(driverNameCheck());
  sub->add_option("--probe", opt->probes, "probes (default: all)")->check(CLI::IsMember(probes));
  sub->add_option("--stage", opt->stages, "stages (default: both)")->check(CLI::IsMember(stages));
  sub->add_option("--mip-method", opt->mipMethods,
                  "the mip probe's level choice: textureLod, textureGrad (default: both)")
      ->check(CLI::IsMember({"lod", "grad"}));
  sub->add_option("--mip-filter", opt->mipFilters,
                  "the mip probe's filter within a level (default: both; LINEAR between levels)")
      ->check(CLI::IsMember({"nearest", "linear"}));
  sub->add_option(
      "--device", opt->device,
      "with --driver vulkan: the device named so (e.g. swiftshader) or whose name contains this");
  sub->add_option("--samples", opt->samples, "samples per measured run")
      ->check(wholeIn(1, uint64_t(1) << 32))
      ->capture_default_str();
  sub->add_option("--repeats", opt->repeats, "measured runs per case; medians are reported")
      ->check(wholeIn(1, 1000))
      ->capture_default_str();
  sub->add_option("--threads", opt->threads, "judging threads (0: one per core)")
      ->check(wholeIn(0, 256))
      ->capture_default_str();
  sub->add_flag("--serial", opt->serial,
                "judge each chunk before the next one runs, so that the driver and the judging "
                "are each timed alone (by default they overlap, as in a conformance run)");
  sub->add_option("--seed", opt->seed, "sample stream seed")
      ->check(wholeIn(0, UINT64_MAX))
      ->capture_default_str();
  sub->add_option("--json", opt->json, "also write the records to this file (JSON list)")
      ->check(nonEmptyPath("file"));
  sub->callback([opt] { runBench(*opt); });
}

}  // namespace envmap::cli
