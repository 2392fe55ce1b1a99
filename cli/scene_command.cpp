#include "scene_command.hpp"

#include <cstdio>
#include <fstream>
#include <map>
#include <tuple>

#include <fmt/format.h>

#include "envmap/materials.hpp"
#include "exits.hpp"
#include "input.hpp"
#include "map_reader.hpp"
#include "options.hpp"
#include "render.hpp"
#include "scene_study.hpp"

namespace envmap::cli {
namespace {

struct SceneOptions {
  std::vector<std::string> drivers, materials{"mirror"}, shading{"per-vertex", "per-fragment"},
      formats{"rgba8", "rgb10a2"}, filters{"nearest", "linear"};
  std::string device, object = "sphere", budget = kDefaultBudget, out = "out-scene";
  std::string map, mapLayout;  // a user's map (its file), its layout (empty: the file's own)
  int mapFaceSize = 0;
  std::vector<int> levels{0, 1, 2, 3, 4, 5}, sizes{32, 64, 128, 256, 512};
  int width = 128, height = 128, repeats = 3;
  double fov = 45.0;
};

template <typename T, typename F>
std::vector<T> each(const std::vector<std::string>& words, const char* what, F parse) {
  std::vector<T> out;
  for (const std::string& w : words) {
    const std::optional<T> v = parse(w);
    if (!v) throw InputError(fmt::format("--{} {}: unknown", what, shown(w)));
    out.push_back(*v);
  }
  return out;
}

void runCommand(const SceneOptions& o) {
  std::string why;
  const std::optional<SceneBudget> budget = parseBudget(o.budget, why);
  if (!budget) throw InputError(fmt::format("--budget {}: {}", shown(o.budget), why));
  if (budget->unit == SceneBudget::Unit::DeltaE && o.map.empty())
    throw InputError(fmt::format("--budget {}: a colour budget needs --map", shown(o.budget)));
  SceneSetup base;
  base.object = *objectFromName(o.object);
  base.view.width = o.width, base.view.height = o.height, base.view.fovYDegrees = o.fov;
  SceneGrid grid;
  grid.levels = o.levels;
  grid.mapSizes = o.sizes;
  grid.perVertex =
      each<bool>(o.shading, "shading", [](const std::string& s) -> std::optional<bool> {
        if (s == "per-vertex") return true;
        if (s == "per-fragment") return false;
        return std::nullopt;
      });
  grid.formats = each<TexelFormat>(o.formats, "format", formatFromName);
  grid.filters = each<MapFilter>(o.filters, "filter",
                                 [](const std::string& s) { return mapFilterFromName(s); });
  grid.linearEveryFormat = !o.map.empty();
  SceneStudy study;
  for (const std::string& m : o.materials) {
    base.material = m;
    if (!shadingOf(base))
      throw InputError(
          fmt::format("--material {}: not mirror, a material ({}) or "
                      "bubble-in-<material>",
                      shown(m), "air, glass-low, glass-high, water, sapphire, diamond"));
    for (const SceneSetup& c : sceneCandidates(base, grid)) study.candidates.push_back(c);
  }
  if (study.candidates.empty()) throw InputError("no candidate setup: check --sizes and --formats");

  const std::vector<DriverOffer> offers = offeredDrivers();
  std::vector<std::string> names;
  for (const std::string& requested : o.drivers) {
    const std::optional<std::string> name = resolveDriver(requested, {o.device}, offers, why);
    if (!name) throw NotSupported(fmt::format("driver {}: {}", requested, why));
    names.push_back(*name);
  }
  if (o.drivers.empty())
    for (const DriverOffer& d : offers)
      if (d.reason.empty()) names.push_back(d.name);

  // The map is read by the other program while the first driver starts (map_reader.hpp).
  std::optional<PendingMap> pending;
  if (!o.map.empty()) pending = startUserMap(o.map, o.mapLayout, o.mapFaceSize);
  std::optional<UserMap> user;
  const std::filesystem::path out = o.out;
  const bool outExisted = std::filesystem::exists(out);
  auto collectMap = [&] {
    if (!pending || user) return;
    try {
      user = finishUserMap(*pending);
    } catch (...) {  // nothing half-written: the folder made for this run goes again
      std::error_code ec;
      if (!outExisted) std::filesystem::remove(out, ec);
      throw;
    }
    fmt::print("map {}", user->describe());
  };
  createOutDir(out, "--out");
  report::RunResults run;
  run.started = report::nowIso8601();
  run.options = {{"command", "scene"}, {"scene_budget", budget->text()}};
  if (pending) run.options["scene_map"] = o.map;
  bool failed = false, missing = false;
  for (const std::string& name : names) {
    DriverStart start = createDriver(name, {o.device});
    collectMap();
    if (!start.driver) {
      // As in run: a requested driver that cannot start is not a pass (exit 3).
      missing = missing || !o.drivers.empty();
      run.unavailable.emplace_back(name, start.reason);
      fmt::print("{}: unavailable: {}\n", name, start.reason);
      continue;
    }
    run.drivers.push_back(start.driver->identity());
    const JudgeOptions judge = JudgeOptions::forDriver(start.driver->identity());
    std::vector<report::SceneRecord> recs = runSceneStudy(*start.driver, study, *budget, out, judge,
                                                          o.repeats, user ? &user->map : nullptr);
    fmt::print("{}:\n", name);
    std::vector<SceneResult> results;
    for (const report::SceneRecord& r : recs) {
      const SceneResult& s = r.result;
      results.push_back(s);
      failed = failed || s.status == Status::Fail;
      fmt::print("  {:<58} {:>6} tris {:>9.3f} ms  {}\n", s.label, s.triangles,
                 1e3 * s.frameSeconds, s.headline());
    }
    for (const std::string& m : o.materials) {
      std::vector<SceneResult> mine;
      for (const SceneResult& s : results)
        if (s.setup.material == m) mine.push_back(s);
      const std::optional<size_t> best = cheapestSetup(mine, *budget);
      if (best)
        fmt::print(
            "  cheapest {} setup meeting {}: {} ({} triangles, {:.3g} {}, frame {:.3f} ms)\n", m,
            budget->text(), mine[*best].label, mine[*best].triangles, budget->measure(mine[*best]),
            budget->unitName(), 1e3 * mine[*best].frameSeconds);
      else
        fmt::print("  no {} setup meets {}\n", m, budget->text());
    }
    for (report::SceneRecord& r : recs) run.scenes.push_back(std::move(r));
  }
  collectMap();  // a bad file is exit 2 even where no driver started
  run.state = "complete";
  run.finished = report::nowIso8601();
  report::writeRunOutputs(out, run);
  fmt::print("envmap-conform scene: results in {}\n", (out / "results.json").string());
  if (failed) throw RunFailed{1};
  if (missing) throw RunFailed{kNotSupported};
}

}  // namespace

void addSceneCommand(CLI::App& app) {
  auto opt = std::make_shared<SceneOptions>();
  CLI::App* sub = app.add_subcommand(
      "scene",
      "the seed's scene per driver: every candidate setup judged per pixel, and the "
      "cheapest that meets an error budget");
  sub->add_option("--driver", opt->drivers, driverHelp("drivers (default: every one offered here)"))
      ->check(driverNameCheck());
  sub->add_option("--device", opt->device, "Vulkan device name substring");
  sub->add_option("--object", opt->object, "sphere or cube")
      ->check(CLI::IsMember({"sphere", "cube"}));
  sub->add_option("--material", opt->materials,
                  "mirror, a material seen from air (glass-high, water, diamond, ...) or "
                  "bubble-in-<material> (default: mirror)");
  sub->add_option("--levels", opt->levels, "sphere tessellation levels: 8 * 4^level triangles")
      ->check(wholeIn(0, kMaxSphereLevel))
      ->delimiter(',');
  sub->add_option("--shading", opt->shading, "per-vertex, per-fragment")->delimiter(',');
  sub->add_option("--sizes", opt->sizes, "cube map face sizes")
      ->check(wholeIn(1, 2048))
      ->delimiter(',');
  sub->add_option("--formats", opt->formats,
                  "texel formats (NEAREST): rgba8, rgb10a2, rgba16f, rgba32f")
      ->delimiter(',');
  sub->add_option("--filters", opt->filters, "nearest, linear, trilinear (a full mip chain)")
      ->delimiter(',');
  sub->add_option("--width", opt->width, "frame width")->check(wholeIn(1, kTargetWidth));
  sub->add_option("--height", opt->height, "frame height")->check(wholeIn(1, kTargetWidth));
  sub->add_option("--fov", opt->fov, "vertical field of view, degrees")
      ->check(numberIn(1.0, 150.0));
  sub->add_option("--budget", opt->budget,
                  "error budget: p50|p99|p99.9|max<=LIMIT deg|texel|de (de: CIEDE2000 on --map; "
                  "default p99<=1deg, with --map p99<=1de)");
  addMapOptions(sub, "--map", opt->map, opt->mapLayout);
  sub->add_option("--map-face-size", opt->mapFaceSize,
                  "the reference cube's faces read from it (0: the layout's own)")
      ->check(wholeIn(0, 4096));
  sub->add_option("--repeats", opt->repeats, "timed frames per setup (the median)")
      ->check(wholeIn(1, 100));
  sub->add_option("--out", opt->out, "output folder (default out-scene)")
      ->check(nonEmptyPath("folder"));
  sub->callback([opt, sub] {
    if (!opt->map.empty()) {  // what a map's colours call for, unless asked otherwise
      if (sub->count("--budget") == 0) opt->budget = "p99<=1de";
      if (sub->count("--formats") == 0) opt->formats = {"rgba8", "rgb10a2", "rgba16f"};
    }
    runCommand(*opt);
  });
}

}  // namespace envmap::cli
