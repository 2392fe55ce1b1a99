// The scene's setups (scenes.hpp): their names and labels, what they cost, the candidates of
// the cheapest-setup search, the error budget and the cheapest setup that meets it, and the
// main job's study.
#include "scenes.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>
#include <tuple>

#include <fmt/format.h>

#include "envmap/colour.hpp"
#include "envmap/materials.hpp"

namespace envmap {

std::string_view sweepName(SceneSweep s) {
  static constexpr std::string_view kNames[] = {"", "silhouette", "critical", "cube-edge"};
  return kNames[int(s)];
}

std::optional<SceneSweep> sweepFromName(std::string_view name) {
  for (SceneSweep s :
       {SceneSweep::None, SceneSweep::Silhouette, SceneSweep::Critical, SceneSweep::CubeEdge})
    if (sweepName(s) == name) return s;
  return std::nullopt;
}

std::string_view sweepUnit(SceneSweep s) {
  static constexpr std::string_view kUnits[] = {
      "", "rad between the eye ray and the surface", "rad from the critical angle",
      "(major - second |component|) / |R| of the exact direction"};
  return kUnits[int(s)];
}

std::optional<SceneShading> shadingOf(const SceneSetup& s) {
  SceneShading sh;
  sh.perVertex = s.perVertex;
  if (s.material == "mirror") return sh;
  const std::optional<Material> air = materialByName("air");
  const std::string_view bubble = "bubble-in-";
  const bool inside = s.material.rfind(bubble, 0) == 0;
  const std::optional<Material> m =
      materialByName(inside ? s.material.substr(bubble.size()) : s.material);
  if (!m || !air) return std::nullopt;
  sh.refract = true;
  sh.eta = float(inside ? eta(*m, *air) : eta(*air, *m));
  return sh;
}

std::string sceneLabel(const SceneSetup& s) {
  const std::string object =
      s.object == SceneObject::Cube ? "cube" : fmt::format("sphere-{}", sceneTriangles(s));
  const std::string map = s.seedMap ? "seed-map"
                                    : fmt::format("{}-{}-{}", s.mapSize, formatName(s.format),
                                                  mapFilterName(s.mipmapped ? MapFilter::Trilinear
                                                                : s.linear  ? MapFilter::Linear
                                                                            : MapFilter::Nearest));
  const std::string sweep =
      s.sweep == SceneSweep::None ? "" : fmt::format("{}-sweep.", sweepName(s.sweep));
  return fmt::format("{}{}.{}.{}.{}", sweep, object, s.perVertex ? "per-vertex" : "per-fragment",
                     s.material, map);
}

size_t sceneTriangles(const SceneSetup& s) {
  return s.object == SceneObject::Cube ? 12 : size_t(8) << (2 * s.level);
}

size_t mapBytes(const SceneSetup& s) {
  if (s.seedMap) return 6 * 3;
  size_t texels = 0;
  for (int l = 0, levels = s.mipmapped ? fullChain(s.mapSize) : 1; l < levels; ++l)
    texels += size_t(std::max(1, s.mapSize >> l)) * std::max(1, s.mapSize >> l);
  return size_t(6) * texels * formatBytes(s.format);
}

std::string_view mapFilterName(MapFilter f) {
  static constexpr std::string_view kNames[] = {"nearest", "linear", "trilinear"};
  return kNames[int(f)];
}

std::optional<MapFilter> mapFilterFromName(std::string_view name) {
  for (MapFilter f : {MapFilter::Nearest, MapFilter::Linear, MapFilter::Trilinear})
    if (mapFilterName(f) == name) return f;
  return std::nullopt;
}

ProbeSetup lookupOf(const SceneSetup& s) {
  ProbeSetup p;
  p.stage = Stage::Fragment;
  p.kind = s.seedMap ? ProbeKind::Faces : s.linear ? ProbeKind::Linear : ProbeKind::Lookup;
  p.faceSize = s.seedMap ? 1 : s.mapSize;
  p.format = s.linear || s.seedMap ? TexelFormat::Rgba32f : s.format;
  p.seamless = true;
  if (s.mipmapped && !s.seedMap) {  // texture() with the quad's derivatives, trilinear
    p.kind = ProbeKind::Mip;
    p.method = Method::Builtin;
    p.mip.levels = fullChain(s.mapSize);
    p.mip.linear = p.mip.bilinear = true;
  }
  return p;
}

std::string SceneResult::headline() const {
  if (status == Status::Skipped) return "skipped: " + reason;
  if (!reason.empty()) return reason;
  std::string error =
      setup.seedMap ? fmt::format("{:.2f} % of pixels show another face", 100.0 * wrongFaceRate)
                    : fmt::format("viewer's error p99.9 {:.3g} deg ({:.3g} texels), max {:.3g} deg",
                                  degrees.p999, degrees.p999 / texelDegrees, degrees.max);
  if (freeLevels)
    error += fmt::format("; the level of {} pixels not judged (their quads' values unbounded)",
                         freeLevels);
  if (colourScored)
    error +=
        fmt::format("; colour dE00 p99 {:.3g}, max {:.3g}", colourDeltaE.p99, colourDeltaE.max);
  if (!fails()) return fmt::format("{} pixels conform; {}", pixels, error);
  std::vector<std::string> parts;
  if (coverageFails) parts.push_back(fmt::format("{} coverage", coverageFails));
  if (vectorFails)
    parts.push_back(fmt::format("{} vectors beyond the bound (worst {:.3g} bound units)",
                                vectorFails, worstVectorUnits));
  if (lookupFails) {
    const std::string kinds = failureParts(lookupFailures, lookupFailureWorst);
    parts.push_back(kinds.empty() ? fmt::format("{} lookups", lookupFails)
                                  : fmt::format("{} lookups ({})", lookupFails, kinds));
  }
  return fmt::format("{} of {} pixels fail: {}; {}", fails(), pixels, fmt::join(parts, ", "),
                     error);
}

std::string SceneBudget::text() const {
  return fmt::format("{}<={:g}{}", quantile, limit, unit == Unit::Texels ? "texel" : unitName());
}

std::string_view SceneBudget::unitName() const {
  return unit == Unit::Degrees ? "deg" : unit == Unit::Texels ? "texels" : "de";
}

double SceneBudget::measure(const SceneResult& r) const {
  const OrderStats& o = unit == Unit::DeltaE ? r.colourDeltaE : r.degrees;
  const double d = quantile == "p50"   ? o.p50
                   : quantile == "p99" ? o.p99
                   : quantile == "max" ? o.max
                                       : o.p999;
  return unit == Unit::Texels ? d / r.texelDegrees : d;
}

bool SceneBudget::meets(const SceneResult& r) const {
  return wasRun(r.status) && !failsRun(r.status) && !r.setup.seedMap &&
         r.setup.sweep == SceneSweep::None && r.scored > 0 &&
         (unit != Unit::DeltaE || r.colourScored > 0) && measure(r) <= limit;
}

std::optional<SceneBudget> parseBudget(std::string_view text, std::string& why) {
  SceneBudget b;
  const size_t le = text.find("<=");
  if (le == std::string_view::npos) {
    why = "expected QUANTILE<=LIMIT UNIT, e.g. p99.9<=0.5deg";
    return std::nullopt;
  }
  b.quantile = std::string(text.substr(0, le));
  if (b.quantile != "p50" && b.quantile != "p99" && b.quantile != "p99.9" && b.quantile != "max") {
    why = "the quantile is p50, p99, p99.9 or max";
    return std::nullopt;
  }
  std::string rest(text.substr(le + 2));
  using Unit = SceneBudget::Unit;
  for (const auto& [unit, u] : {std::pair{"texels", Unit::Texels},
                                {"texel", Unit::Texels},
                                {"deg", Unit::Degrees},
                                {"de", Unit::DeltaE}})
    if (rest.size() > std::strlen(unit) &&
        rest.compare(rest.size() - std::strlen(unit), std::string::npos, unit) == 0) {
      b.unit = u;
      rest.resize(rest.size() - std::strlen(unit));
      char* end = nullptr;
      b.limit = std::strtod(rest.c_str(), &end);
      if (end != rest.c_str() + rest.size() || rest.empty() || !(b.limit >= 0.0) ||
          !std::isfinite(b.limit)) {
        why = fmt::format("the limit '{}' is not a number >= 0", rest);
        return std::nullopt;
      }
      return b;
    }
  why = "the unit is deg, texel or de (CIEDE2000, on a user's map)";
  return std::nullopt;
}

std::vector<SceneSetup> sceneCandidates(const SceneSetup& base, const SceneGrid& grid) {
  std::vector<SceneSetup> out;
  const std::vector<int> cubeLevel{0};
  // The map outermost, so frames in a row share its host image (hostCubeImage keeps two).
  for (int size : grid.mapSizes)
    for (TexelFormat f : grid.formats)
      for (MapFilter filter : grid.filters) {
        const bool linear = filter != MapFilter::Nearest, chain = filter == MapFilter::Trilinear;
        if (size > formatMaxSize(f) ||
            (linear && !grid.linearEveryFormat && f != grid.formats.front()))
          continue;
        for (int level : base.object == SceneObject::Cube ? cubeLevel : grid.levels)
          for (bool perVertex : grid.perVertex) {
            SceneSetup s = base;
            s.level = level, s.perVertex = perVertex, s.seedMap = false, s.mapSize = size;
            s.format = linear && !grid.linearEveryFormat ? TexelFormat::Rgba32f : f;
            s.linear = linear, s.mipmapped = chain;
            out.push_back(s);
          }
      }
  return out;
}

std::optional<size_t> cheapestSetup(const std::vector<SceneResult>& results,
                                    const SceneBudget& budget) {
  std::optional<size_t> best;
  auto cost = [&](size_t i) {
    const SceneSetup& s = results[i].setup;
    return std::make_tuple(sceneTriangles(s), !s.perVertex, mapBytes(s), s.linear, s.mipmapped);
  };
  for (size_t i = 0; i < results.size(); ++i)
    if (budget.meets(results[i]) && (!best || cost(i) < cost(*best))) best = i;
  return best;
}

SceneStudy defaultSceneStudy() {
  SceneStudy study;
  SceneGrid grid;
  grid.levels = {1, 3, 4, 5};
  grid.mapSizes = {64, 256};
  grid.formats = {TexelFormat::Rgba8};
  // A full chain of the smaller map, trilinear: what mipmapping buys where the mirror sphere
  // minifies its map toward the outline.
  SceneGrid chains = grid;
  chains.mapSizes = {64};
  chains.filters = {MapFilter::Trilinear};
  SceneSetup base;
  for (const char* m : {"mirror", "glass-high"}) {
    base.material = m;
    for (const SceneGrid* g : {&grid, &chains})
      for (const SceneSetup& c : sceneCandidates(base, *g)) study.candidates.push_back(c);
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

}  // namespace envmap
