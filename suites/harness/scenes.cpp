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
#include "scene_levels.hpp"
#include "scene_viewer.hpp"

namespace envmap {
namespace {

glm::vec3 xyz(const glm::vec4& v) {
  return {v.x, v.y, v.z};
}

bool isZero(const glm::vec3& v) {
  return v.x == 0.0f && v.y == 0.0f && v.z == 0.0f;
}

Mesh meshOf(const SceneSetup& s) {
  return s.object == SceneObject::Cube ? seedCube() : octasphere(s.level);
}

void put(std::vector<uint8_t>& img, const SceneImages& im, int x, int y,
         const std::array<uint8_t, 3>& c) {
  const size_t row = size_t(im.height - 1 - y);  // top row first; window y = 0 is the bottom
  std::copy(c.begin(), c.end(), img.begin() + ptrdiff_t((row * im.width + x) * 3));
}

// Whether the exact surface's outline passes within `m` pixels of (x, y): then coverage is
// the snapping's to decide, not an error a viewer sees.
bool nearOutline(const SceneGeometry& g, double x, double y, double m, const SceneShading& sh) {
  const bool here = exactSurface(g, x, y, sh).has_value();
  for (const auto& [dx, dy] : {std::pair{m, 0.0}, {-m, 0.0}, {0.0, m}, {0.0, -m}})
    if (exactSurface(g, x + dx, y + dy, sh).has_value() != here) return true;
  return false;
}

// How far the exact surface at this pixel is from where the sweep's methods fail (SceneSweep).
double sweepDistance(SceneSweep sweep, const SceneGeometry& g, double x, double y,
                     const SurfaceHit& hit, const SceneShading& sh) {
  const double c = std::fabs(glm::dot(glm::normalize(eyeRay(g, x, y)), hit.normal));
  switch (sweep) {
    case SceneSweep::Silhouette:
      return std::asin(std::min(1.0, c));  // the ray's angle to the tangent plane
    case SceneSweep::Critical: {
      const double critical = sh.eta > 1.0f ? std::asin(1.0 / sh.eta) : M_PI / 2;
      return std::fabs(std::acos(std::min(1.0, c)) - critical);
    }
    case SceneSweep::CubeEdge: {
      glm::dvec3 a = glm::abs(hit.direction);
      std::sort(&a[0], &a[0] + 3);
      const double len = glm::length(hit.direction);
      return len > 0.0 ? (a[2] - a[1]) / len : NAN;
    }
    case SceneSweep::None:
      break;
  }
  return NAN;
}

// shadingOf, for a setup whose material was checked where it came in (CLI, results.json).
SceneShading shadingOrThrow(const SceneSetup& s) {
  const std::optional<SceneShading> sh = shadingOf(s);
  if (!sh) throw std::invalid_argument("unknown scene material " + s.material);
  return *sh;
}

// A frame that was not judged: skipped, or failed by a driver error.
SceneResult unjudged(const SceneSetup& s, Status status, std::string reason) {
  SceneResult r;
  r.setup = s, r.label = sceneLabel(s), r.status = status, r.reason = std::move(reason);
  return r;
}

Verdict worse(Verdict a, Verdict b) {
  if (a == Verdict::Undefined) return b;
  if (b == Verdict::Undefined) return a;
  return std::max(a, b);
}

}  // namespace

SceneGeometry geometryOf(const SceneSetup& s) {
  return sceneGeometry(s.object, meshOf(s), s.view);
}

SceneResult judgeScene(const SceneSetup& s, const SceneGeometry& g, std::span<const glm::vec4> px,
                       const JudgeOptions& opt, SceneImages* images) {
  const auto start = Clock::now();
  SceneResult r;
  r.setup = s;
  r.label = sceneLabel(s);
  r.triangles = sceneTriangles(s);
  r.drawnTriangles = g.front.triangles();
  const SceneShading sh = shadingOrThrow(s);
  const int W = s.view.width, H = s.view.height;
  const RasterPrecision raster;
  const std::vector<PixelCover> cover = coverFrame(g, raster);
  const double margin = raster.margin(W, H);
  const ProbeSetup lookup = lookupOf(s);
  const JudgeOptions lookupOpt = opt.forSetup(lookup);
  r.texelDegrees = s.seedMap ? 0.0 : setupTexelDegrees(lookup);
  if (images) {
    images->width = W, images->height = H;
    for (auto* img : {&images->frame, &images->oracle, &images->heat})
      img->assign(size_t(W) * H * 3, 0);
  }
  // Rows in contiguous blocks, one per thread, each into its own part; merged in row order,
  // so the result does not depend on the number of threads.
  struct Part {
    SceneResult r;
    std::vector<double> degrees, shading;
    uint64_t wrongFaces = 0;
    std::vector<uint32_t> drawers;  // the triangles whose shading holds a pixel's vector
    SceneQuadCache quads;
  };
  const unsigned threads = std::clamp(std::thread::hardware_concurrency(), 1u, 8u);
  std::vector<Part> parts(threads);
  for (Part& part : parts) {
    part.r.texelDegrees = r.texelDegrees;
    if (s.sweep == SceneSweep::None) continue;
    part.r.series.resize(kSweepSteps);
    for (int k = 0; k < kSweepSteps; ++k) part.r.series[size_t(k)].distance = std::ldexp(1.0, -k);
  }
  // Each triangle's vertex stage, per tier: the same at every pixel it may draw.
  const std::vector<VertexStage> specStages = vertexStages(g, sh, opt.arithmetic.spec),
                                 strictStages = vertexStages(g, sh, opt.arithmetic.strict);
  const SceneFrame frame{g, sh, px, specStages, strictStages, opt, raster};
  auto judgeRows = [&](int y0, int y1, Part& part) {
    SceneResult& r = part.r;
    std::vector<double>& degrees = part.degrees;
    std::vector<double>& shading = part.shading;
    uint64_t& wrongFaces = part.wrongFaces;
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < W; ++x) {
        const size_t p = size_t(y) * W + x;
        const double cx = x + 0.5, cy = y + 0.5;
        const PixelCover& pc = cover[p];
        const glm::vec4 vec = px[2 * p], texel = px[2 * p + 1];
        const bool drawn = vec.w != 0.0f;
        const std::optional<SurfaceHit> hit = exactSurface(g, cx, cy, sh);
        if (images) {
          if (drawn) put(images->frame, *images, x, y, returnedColour(s, texel));
          if (hit) put(images->oracle, *images, x, y, exactColour(s, hit->direction));
        }
        if (!drawn && !hit && pc.count == 0) continue;
        ++r.pixels;
        Verdict v = Verdict::Exact;
        double pixelUnits = 0.0;  // the worst bound units of the pixel's checks
        std::string why;
        // Coverage.
        if (drawn ? pc.count == 0 : !pc.backgroundAllowed) {
          v = Verdict::Fail;
          ++r.coverageFails;
          why = drawn ? "drawn where no triangle may draw" : "left empty inside the object";
        }
        // The vector, against every triangle that may have drawn the pixel.
        const glm::vec3 got = xyz(vec);
        bool lookupFailed = false;
        if (drawn && pc.count > 0 && !pc.crowded) {
          bool strictOk = false, specOk = false;
          double units = INFINITY;  // pixelUnits, below, for the sweeps
          glm::dvec3 centre(0.0);
          // Every triangle that may have drawn it, for a chain's quads; else the first whose
          // strict tier holds the vector settles it.
          part.drawers.clear();
          for (int k = 0; k < pc.count && (!strictOk || s.mipmapped); ++k) {
            const uint32_t t = pc.tris[size_t(k)];
            const VectorSet spec =
                acceptShading(g, specStages[t], t, cx, cy, sh, opt.arithmetic.spec, raster);
            if (k == 0) centre = spec.centre;
            units = std::min(units, spec.boundUnits(got));
            if (!spec.contains(got)) continue;
            specOk = true;
            part.drawers.push_back(t);
            if (!strictOk)
              strictOk =
                  acceptShading(g, strictStages[t], t, cx, cy, sh, opt.arithmetic.strict, raster)
                      .contains(got);
          }
          const Verdict vv = classify(false, strictOk, specOk);
          pixelUnits = std::max(pixelUnits, units);
          if (vv == Verdict::Fail) {
            ++r.vectorFails;
            r.worstVectorUnits = std::max(r.worstVectorUnits, units);
            why = fmt::format(
                "vector ({:.9g}, {:.9g}, {:.9g}) {:.3g} bound units from the "
                "nearest allowed (exact ({:.9g}, {:.9g}, {:.9g}))",
                got.x, got.y, got.z, units, centre.x, centre.y, centre.z);
          }
          v = worse(v, vv == Verdict::Allowed ? Verdict::Exact : vv);
          // The texel, as the lookup of the driver's own vector may return it.
          if (!isZero(got) && std::isfinite(got.x + got.y + got.z)) {
            const glm::vec4 in(got, 0.0f);
            SampleVerdict sv;
            std::optional<MipWindows> levels;
            if (s.mipmapped) {  // the level from the quad's derivatives (scene_levels.hpp)
              if (specOk) levels = sceneLevels(frame, lookup, x, y, part.drawers, part.quads);
              if (!levels) ++r.freeLevels;
              sv = judgeMipOn(lookup, levels ? *levels : anyLevel(lookup, got), &texel, lookupOpt);
            } else {
              sv = judgeSample(lookup, &in, &texel, lookupOpt);
            }
            pixelUnits = std::max(pixelUnits, sv.boundUnits);
            lookupFailed = sv.verdict == Verdict::Fail;
            if (lookupFailed) {
              ++r.lookupFails;
              const int f = int(sv.failure);
              ++r.lookupFailures[f];
              r.lookupFailureWorst[f] = std::max(r.lookupFailureWorst[f], sv.measure);
              if (why.empty())
                why = fmt::format("{}: {}", failureName(sv.failure),
                                  s.mipmapped ? describeSceneMip(lookup, got, texel, levels)
                                              : describeSample(lookup, &in, &texel, lookupOpt));
            }
            v = worse(v, sv.verdict == Verdict::Allowed ? Verdict::Exact : sv.verdict);
          }
        }
        ++r.counts[int(v)];
        if (v == Verdict::Fail && r.worst.size() < 8)
          r.worst.push_back(fmt::format("pixel ({}, {}): {}", x, y, why));

        // The viewer's error, against the exact surface.
        double err = NAN;
        bool wrongFace = false;
        if (hit && hit->direction == glm::dvec3(0.0)) ++r.tirPixels;
        if (drawn && hit) {
          const bool zeroExact = hit->direction == glm::dvec3(0.0), zeroGot = isZero(got);
          if (zeroExact || zeroGot) {
            err = zeroExact && zeroGot ? 0.0 : 180.0;
          } else if (s.seedMap) {
            const std::optional<Texel> face = decodeFaceColour(texel);
            wrongFace = !face || !tiedFaces(glm::vec3(hit->direction)).has(face->face);
            wrongFaces += wrongFace;
            ++r.scored;
          } else if (s.linear) {
            err = footprintDegrees(s, hit->direction, got, texel, lookupFailed);
          } else {
            const glm::vec4 in(glm::vec3(hit->direction), 0.0f);
            err = viewerDegrees(lookup, &in, &texel, lookupOpt);
          }
          if (!zeroExact && !zeroGot)
            shading.push_back(degreesBetween(hit->direction, glm::dvec3(got)));
        } else if (drawn != hit.has_value() && !nearOutline(g, cx, cy, margin, sh)) {
          err = 180.0;  // the tessellation shows background where the surface is, or the reverse
        }
        if (!std::isnan(err)) {
          degrees.push_back(err);
          ++r.scored;
        }
        if (!r.series.empty() && hit && drawn) {
          const double d = sweepDistance(s.sweep, g, cx, cy, *hit, sh);
          if (std::isfinite(d)) {
            const int k =
                std::clamp(int(std::floor(-std::log2(std::max(d, 1e-30)))), 0, kSweepSteps - 1);
            StepResult& st = r.series[size_t(k)];
            ++st.samples;
            ++st.counts[int(v)];
            st.maxBoundUnits = std::max(st.maxBoundUnits, pixelUnits);
            if (!std::isnan(err))
              st.maxDegrees = std::isnan(st.maxDegrees) ? err : std::max(st.maxDegrees, err);
          }
        }
        if (images && (drawn || hit)) {
          const double texels = err >= 180.0 ? 1e9
                                : s.seedMap  ? (wrongFace         ? 2.0
                                                : std::isnan(err) ? 0.0
                                                                  : err)
                                             : err / r.texelDegrees;
          put(images->heat, *images, x, y, heatColour(texels, v == Verdict::Fail));
        }
      }
  };
  std::vector<std::thread> pool;
  for (unsigned k = 0; k < threads; ++k)
    pool.emplace_back(judgeRows, int(H * k / threads), int(H * (k + 1) / threads),
                      std::ref(parts[k]));
  for (std::thread& t : pool) t.join();
  std::vector<double> degrees, shading;
  uint64_t wrongFaces = 0;
  r.series = parts[0].r.series;
  for (StepResult& st : r.series) st = StepResult{st.distance};
  for (Part& part : parts) {
    const SceneResult& q = part.r;
    r.pixels += q.pixels, r.coverageFails += q.coverageFails, r.vectorFails += q.vectorFails;
    r.lookupFails += q.lookupFails, r.scored += q.scored, r.tirPixels += q.tirPixels;
    r.freeLevels += q.freeLevels;
    for (int f = 0; f < kFailureCount; ++f) {
      r.lookupFailures[size_t(f)] += q.lookupFailures[size_t(f)];
      r.lookupFailureWorst[size_t(f)] =
          std::max(r.lookupFailureWorst[size_t(f)], q.lookupFailureWorst[size_t(f)]);
    }
    r.worstVectorUnits = std::max(r.worstVectorUnits, q.worstVectorUnits);
    for (int v = 0; v < kVerdictCount; ++v) r.counts[size_t(v)] += q.counts[size_t(v)];
    for (const std::string& w : q.worst)
      if (r.worst.size() < 8) r.worst.push_back(w);
    for (size_t k = 0; k < r.series.size(); ++k) {
      StepResult& a = r.series[k];
      const StepResult& b = q.series[k];
      a.samples += b.samples;
      for (int v = 0; v < kVerdictCount; ++v) a.counts[size_t(v)] += b.counts[size_t(v)];
      a.maxBoundUnits = std::max(a.maxBoundUnits, b.maxBoundUnits);
      if (!std::isnan(b.maxDegrees))
        a.maxDegrees =
            std::isnan(a.maxDegrees) ? b.maxDegrees : std::max(a.maxDegrees, b.maxDegrees);
    }
    degrees.insert(degrees.end(), part.degrees.begin(), part.degrees.end());
    shading.insert(shading.end(), part.shading.begin(), part.shading.end());
    wrongFaces += part.wrongFaces;
  }
  std::erase_if(r.series, [](const StepResult& st) { return st.samples == 0; });
  r.degrees = orderStats(degrees);
  r.shadingDegrees = orderStats(shading);
  r.wrongFaceRate = s.seedMap ? double(wrongFaces) / double(std::max<uint64_t>(1, r.scored)) : 0.0;
  r.status = r.fails()                                ? Status::Fail
             : r.counts[int(Verdict::QualityWarning)] ? Status::QualityWarning
                                                      : Status::Pass;
  r.judgeSeconds = since(start);
  return r;
}

std::shared_ptr<const CubeImage> SceneMap::at(int n, bool chain) const {
  const int levels = chain ? fullChain(n) : 1;
  for (const auto& m : made_)
    if (m->size == n && m->levels == levels) return m;
  if (!chain) {
    made_.push_back(resampleCube(source, n));
  } else {
    auto img = std::make_shared<CubeImage>(*at(n));
    img->levels = levels;
    for (int l = 1; l < levels; ++l) {
      const std::shared_ptr<const CubeImage> level = at(std::max(1, n >> l));
      img->rgba32f.insert(img->rgba32f.end(), level->rgba32f.begin(), level->rgba32f.end());
    }
    made_.push_back(img);
  }
  return made_.back();
}

void judgeColour(const SceneSetup& s, const SceneGeometry& g, std::span<const glm::vec4> px,
                 const SceneMap& map, SceneResult& r, SceneImages* images) {
  const auto start = Clock::now();
  const SceneShading sh = shadingOrThrow(s);
  const int W = s.view.width, H = s.view.height;
  if (images)
    for (auto* img : {&images->colour, &images->reference}) img->assign(size_t(W) * H * 3, 0);
  auto shown = [&](const glm::vec4& v) {
    const glm::dvec3 c = displayColour(glm::dvec3(v), map.highDynamicRange);
    auto code = [](double x) {
      return uint8_t(std::lround(std::clamp(srgbEncode(x), 0.0, 1.0) * 255.0));
    };
    return std::array<uint8_t, 3>{code(c.r), code(c.g), code(c.b)};
  };
  std::vector<double> de;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t p = size_t(y) * W + x;
      const bool drawn = px[2 * p].w != 0.0f;
      const std::optional<SurfaceHit> hit = exactSurface(g, x + 0.5, y + 0.5, sh);
      const bool seen = hit && hit->direction != glm::dvec3(0.0);
      const glm::vec4 ref = seen ? sampleCube(*map.source, hit->direction) : glm::vec4(0.0f);
      if (images) {
        if (drawn) put(images->colour, *images, x, y, shown(px[2 * p + 1]));
        if (seen) put(images->reference, *images, x, y, shown(ref));
      }
      if (drawn && seen)
        de.push_back(
            viewerDeltaE(glm::dvec3(px[2 * p + 1]), glm::dvec3(ref), map.highDynamicRange));
    }
  r.colourScored = de.size();
  r.colourDeltaE = orderStats(de);
  r.judgeSeconds += since(start);
}

SceneDraw sceneDraw(const SceneSetup& s, const SceneGeometry& g, std::vector<glm::vec4>& vertices) {
  const SceneShading sh = shadingOrThrow(s);
  vertices.clear();
  vertices.reserve(g.front.positions.size() * 2);
  for (size_t v = 0; v < g.front.positions.size(); ++v) {
    vertices.emplace_back(g.front.positions[v], 1.0f);
    vertices.emplace_back(g.front.normals[v], 0.0f);
  }
  SceneDraw draw;
  draw.lookup = lookupOf(s);
  draw.perVertex = s.perVertex;
  draw.refract = sh.refract;
  draw.eta = sh.eta;
  draw.width = s.view.width, draw.height = s.view.height;
  draw.modelView = g.camera.modelView, draw.projection = g.camera.projection;
  draw.vertices = vertices;
  return draw;
}

SceneResult runScene(Driver& driver, const SceneSetup& s, const JudgeOptions& opt, int repeats,
                     SceneImages* images, const SceneMap* map) {
  const SceneGeometry g = geometryOf(s);
  std::vector<glm::vec4> vertices;
  const SceneDraw draw = sceneDraw(s, g, vertices);
  if (auto why = driver.unsupportedScene(draw)) return unjudged(s, Status::Skipped, *why);
  driver.freshState();  // its own cube and sampler, like every case
  const size_t n = size_t(draw.width) * draw.height * 2;
  std::vector<glm::vec4> first(n), again(n);
  std::vector<double> frames;
  double setup = 0.0;
  uint64_t changed = 0;
  for (int k = 0; k < std::max(1, repeats); ++k) {
    DriverTimings t;
    try {
      t = driver.renderScene(draw, k == 0 ? first : again);
    } catch (const DriverError& e) {  // the frame fails; the study goes on with the next
      return unjudged(s, Status::Fail, fmt::format("driver error: {}", e.what()));
    }
    if (k == 0) setup = t.setup;
    frames.push_back(t.execute);
    if (k > 0)
      for (size_t i = 0; i < n; ++i)
        changed += std::memcmp(&first[i], &again[i], sizeof(glm::vec4)) != 0;
  }
  SceneResult r = judgeScene(s, g, first, opt, images);
  std::nth_element(frames.begin(), frames.begin() + ptrdiff_t(frames.size() / 2), frames.end());
  r.frameSeconds = frames[frames.size() / 2];
  r.setupSeconds = setup;
  r.nondeterministic = changed;
  if (changed && r.status != Status::Fail) r.status = Status::QualityWarning;
  if (map && !s.seedMap && s.sweep == SceneSweep::None) {
    // The same draw with the map's colours in place of the texel ids: what a viewer sees.
    SceneDraw coloured = draw;
    coloured.lookup.format = s.format;
    coloured.lookup.content = map->at(s.mapSize, s.mipmapped);
    if (auto why = driver.unsupportedScene(coloured)) {
      r.status = Status::Skipped, r.reason = "colour frame: " + *why;
      return r;
    }
    try {
      const DriverTimings t = driver.renderScene(coloured, first);
      r.colourFrameSeconds = t.execute;
    } catch (const DriverError& e) {
      return unjudged(s, Status::Fail,
                      fmt::format("driver error in the colour frame: {}", e.what()));
    }
    judgeColour(s, g, first, *map, r, images);
  }
  return r;
}

}  // namespace envmap
