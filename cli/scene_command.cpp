#include "scene_command.hpp"

#include <cstdio>
#include <fstream>
#include <map>
#include <tuple>

#include <fmt/format.h>

#include "envmap/materials.hpp"
#include "input.hpp"
#include "options.hpp"
#include "probe_command.hpp"
#include "render.hpp"
#include "run_command.hpp"

namespace envmap::cli {
namespace {

// A binary PPM (P6): the simplest image file every viewer and OpenImageIO read.
void writePpm(const std::filesystem::path& path, int w, int h, const std::vector<uint8_t>& rgb) {
  std::string file = fmt::format("P6\n{} {}\n255\n", w, h);
  file.append(reinterpret_cast<const char*>(rgb.data()), rgb.size());
  report::writeAtomically(path, file);  // whole or not at all; DiskError with the OS's reason
}

std::string keepImages(const SceneImages& im, const std::filesystem::path& out,
                       const std::string& stem, const std::string& label) {
  const std::filesystem::path dir = out / "scenes" / stem;
  std::filesystem::create_directories(dir);
  const std::string rel = fmt::format("scenes/{}/{}", stem, label);
  writePpm(out / (rel + "-frame.ppm"), im.width, im.height, im.frame);
  writePpm(out / (rel + "-oracle.ppm"), im.width, im.height, im.oracle);
  writePpm(out / (rel + "-heat.ppm"), im.width, im.height, im.heat);
  return rel;
}

struct SceneOptions {
  std::vector<std::string> drivers, materials{"mirror"}, shading{"per-vertex", "per-fragment"},
      formats{"rgba8", "rgb10a2"}, filters{"nearest", "linear"};
  std::string device, object = "sphere", budget = kDefaultBudget, out = "out-scene";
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
  grid.linear = each<bool>(o.filters, "filter", [](const std::string& s) -> std::optional<bool> {
    if (s == "nearest") return false;
    if (s == "linear") return true;
    return std::nullopt;
  });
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

  const std::filesystem::path out = o.out;
  createOutDir(out, "--out");
  report::RunResults run;
  run.started = report::nowIso8601();
  run.options = {{"command", "scene"}, {"scene_budget", budget->text()}};
  bool failed = false, missing = false;
  for (const std::string& name : names) {
    DriverStart start = createDriver(name, {o.device});
    if (!start.driver) {
      // As in run: a requested driver that cannot start is not a pass (exit 3).
      missing = missing || !o.drivers.empty();
      run.unavailable.emplace_back(name, start.reason);
      fmt::print("{}: unavailable: {}\n", name, start.reason);
      continue;
    }
    run.drivers.push_back(start.driver->identity());
    const JudgeOptions judge = JudgeOptions::forDriver(start.driver->identity());
    std::vector<report::SceneRecord> recs =
        runSceneStudy(*start.driver, study, *budget, out, judge, o.repeats);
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
            budget->texels ? "texels" : "deg", 1e3 * mine[*best].frameSeconds);
      else
        fmt::print("  no {} setup meets {}\n", m, budget->text());
    }
    for (report::SceneRecord& r : recs) run.scenes.push_back(std::move(r));
  }
  run.state = "complete";
  run.finished = report::nowIso8601();
  report::writeRunOutputs(out, run);
  fmt::print("envmap-conform scene: results in {}\n", (out / "results.json").string());
  if (failed) throw RunFailed{1};
  if (missing) throw RunFailed{kNotSupported};
}

}  // namespace

SceneStudy defaultSceneStudy() {
  SceneStudy study;
  SceneGrid grid;
  grid.levels = {1, 3, 4, 5};
  grid.mapSizes = {64, 256};
  grid.formats = {TexelFormat::Rgba8};
  SceneSetup base;
  for (const char* m : {"mirror", "glass-high"}) {
    base.material = m;
    for (const SceneSetup& c : sceneCandidates(base, grid)) study.candidates.push_back(c);
  }
  // The seed's own map: the cube and a coarse sphere, per vertex and per fragment, the cube
  // also refracting; an air bubble in water, past its critical angle near the outline.
  for (const char* m : {"mirror", "glass-high", "bubble-in-water"})
    for (SceneObject object : {SceneObject::Cube, SceneObject::Sphere})
      for (bool perVertex : {true, false}) {
        SceneSetup s;
        s.object = object, s.level = 2, s.perVertex = perVertex, s.material = m, s.seedMap = true;
        study.gallery.push_back(s);
      }
  // The rest of the seed's table, the sphere per vertex: air, the low end of glass, water,
  // sapphire, diamond.
  for (const char* m : {"air", "glass-low", "water", "sapphire", "diamond"}) {
    SceneSetup s;
    s.level = 2, s.material = m, s.seedMap = true;
    study.gallery.push_back(s);
  }
  // The sweeps: toward the outline (a mirror), toward the critical angle (a bubble, whose rim
  // refracts nowhere) and across cube edges inside the cube's triangles, all per vertex.
  for (const auto& [sweep, object, material] :
       {std::tuple{SceneSweep::Silhouette, SceneObject::Sphere, "mirror"},
        {SceneSweep::Critical, SceneObject::Sphere, "bubble-in-water"},
        {SceneSweep::CubeEdge, SceneObject::Cube, "mirror"}}) {
    SceneSetup s;
    s.sweep = sweep, s.object = object, s.level = 3, s.material = material;
    s.view.width = s.view.height = 192;
    study.gallery.push_back(s);
  }
  return study;
}

std::vector<report::SceneRecord> runSceneStudy(Driver& driver, const SceneStudy& study,
                                               const SceneBudget& budget,
                                               const std::filesystem::path& out,
                                               const JudgeOptions& opt, int repeats) {
  const std::string stem = driverFileStem(driver.identity().name);
  std::vector<report::SceneRecord> recs;
  std::vector<SceneImages> images;
  auto run = [&](const SceneSetup& s, bool keep) {
    SceneImages im;
    report::SceneRecord r{driver.identity().name, runScene(driver, s, opt, repeats, &im), "", ""};
    if (keep && r.result.status != Status::Skipped)
      r.images = keepImages(im, out, stem, r.result.label);
    recs.push_back(std::move(r));
    images.push_back(std::move(im));
  };
  const int largest = [&] {
    int m = 0;
    for (const SceneSetup& c : study.candidates) m = std::max(m, c.mapSize);
    return m;
  }();
  for (const SceneSetup& c : study.candidates)
    run(c, c.mapSize == largest && !c.linear && c.level % 2 == 1);
  // The cheapest per material keeps its images too.
  std::map<std::string, std::vector<size_t>> byMaterial;
  for (size_t i = 0; i < recs.size(); ++i) byMaterial[recs[i].result.setup.material].push_back(i);
  for (const auto& [material, idx] : byMaterial) {
    std::vector<SceneResult> mine;
    for (size_t i : idx) mine.push_back(recs[i].result);
    if (const auto best = cheapestSetup(mine, budget); best && recs[idx[*best]].images.empty())
      recs[idx[*best]].images = keepImages(images[idx[*best]], out, stem, mine[*best].label);
  }
  for (const SceneSetup& g : study.gallery) run(g, true);
  return recs;
}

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
  sub->add_option("--filters", opt->filters, "nearest, linear")->delimiter(',');
  sub->add_option("--width", opt->width, "frame width")->check(wholeIn(1, kTargetWidth));
  sub->add_option("--height", opt->height, "frame height")->check(wholeIn(1, kTargetWidth));
  sub->add_option("--fov", opt->fov, "vertical field of view, degrees")
      ->check(numberIn(1.0, 150.0));
  sub->add_option("--budget", opt->budget,
                  "error budget: p50|p99|p99.9|max<=LIMIT deg|texel (default p99<=1deg)");
  sub->add_option("--repeats", opt->repeats, "timed frames per setup (the median)")
      ->check(wholeIn(1, 100));
  sub->add_option("--out", opt->out, "output folder (default out-scene)")
      ->check(nonEmptyPath("folder"));
  sub->callback([opt] { runCommand(*opt); });
}

}  // namespace envmap::cli
