// The seed's scene end to end: a frame drawn by a driver with the seed's shaders, judged pixel
// by pixel against the exact scene (oracles/include/envmap/scene.hpp), the error a viewer
// sees, and the search for the cheapest setup that meets an error budget.
#pragma once

#include "status.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cube_picture.hpp"
#include "envmap/driver.hpp"
#include "envmap/scene.hpp"
#include "judge.hpp"
#include "methods.hpp"

namespace envmap {

// A sweep inside one frame: its pixels binned by their distance to where methods fail, in
// steps of 2^-k (SceneResult::series), measured at the exact surface: toward the outline (the
// eye ray's angle to the surface, radians), toward the critical angle (radians between the
// incidence angle and it), toward a cube edge ((major - second largest |component|) / |R| of
// the exact direction).
enum class SceneSweep : uint8_t { None, Silhouette, Critical, CubeEdge };
std::string_view sweepName(SceneSweep s);  // "", "silhouette", "critical", "cube-edge"
std::optional<SceneSweep> sweepFromName(std::string_view name);
std::string_view sweepUnit(SceneSweep s);
constexpr int kSweepSteps = 20;

// One way to draw the scene: the object and its tessellation, where R or T is computed, the
// material, and the environment map.
struct SceneSetup {
  SceneObject object = SceneObject::Sphere;
  int level = 3;          // the sphere's tessellation: 8 * 4^level triangles (the cube: 12)
  bool perVertex = true;  // the seed's shaders; else per fragment
  // "mirror" (reflect), a material of materials.hpp seen from air (refract into it, e.g.
  // "glass-high", "water", "diamond"), or "bubble-in-<material>": an air bubble inside it, so
  // eta > 1 and rays beyond the critical angle refract nowhere.
  std::string material = "mirror";
  bool seedMap = false;  // the seed's 1x1 six-colour cube; else a texel-id cube of mapSize
  int mapSize = 256;
  TexelFormat format = TexelFormat::Rgba8;
  bool linear = false;  // LINEAR (seamless), else NEAREST
  // With linear: a full mip chain of the map (RGBA32F texel ids that carry the level), LINEAR
  // between levels too (trilinear), the level from the fragment quad's derivatives.
  bool mipmapped = false;
  SceneView view;
  SceneSweep sweep = SceneSweep::None;
  bool operator==(const SceneSetup&) const = default;
};
// Whether refract() and with which eta, or nothing for an unknown material name.
std::optional<SceneShading> shadingOf(const SceneSetup& s);
// "sphere-512.per-vertex.mirror.256-rgba8-nearest", "...64-rgba32f-trilinear" (a chain),
// "cube.per-fragment.water.seed-map", a
// sweep's name first ("silhouette-sweep.sphere-512..."): unique per setup but for the view, and
// a file name.
std::string sceneLabel(const SceneSetup& s);
size_t sceneTriangles(const SceneSetup& s);  // of the whole mesh
// The map's bytes: 6 size^2 texels of the format, every level's for a chain (the seed's map:
// 6 RGB texels).
size_t mapBytes(const SceneSetup& s);
// The probe whose cube map and filter the scene samples (SceneDraw::lookup).
ProbeSetup lookupOf(const SceneSetup& s);

// A user's map (scene --map): the picture read from its file, whether it is high dynamic range
// (colour.hpp's display colour), and the map at each candidate's size, made on first use.
struct SceneMap {
  std::shared_ptr<const CubeImage> source;  // RGBA32F colours, face after face
  bool highDynamicRange = false;
  std::string name;  // the file, for the report
  // The map at face size n (resampleCube), or with `chain` its full mip chain, each level made
  // from the map the same way (a box filter where the level divides the map's faces).
  std::shared_ptr<const CubeImage> at(int n, bool chain = false) const;

 private:
  mutable std::vector<std::shared_ptr<const CubeImage>> made_;
};

// Pictures of one frame, RGB8, top row first: what the driver drew (the environment's colour
// at the texel it returned), what the exact surface shows, and where they differ; on a user's
// map also the colour frame the driver drew with it and the reference (display colours).
struct SceneImages {
  int width = 0, height = 0;
  std::vector<uint8_t> frame, oracle, heat, colour, reference;
};
// The environment's picture: each face the seed's colour, in a checkerboard of 8 x 8 cells, so
// the images read as a room; at face coordinates (s, t) in [0, 1].
std::array<uint8_t, 3> environmentColour(Face f, double s, double t);

struct SceneResult {
  SceneSetup setup;
  std::string label;
  size_t triangles = 0, drawnTriangles = 0;  // the mesh's, and those facing the eye
  uint64_t pixels = 0;                       // judged: drawn by the driver or by the oracle
  std::array<uint64_t, kVerdictCount> counts{};
  // Failing pixels by what failed: drawn where nothing may draw (or left empty where
  // something must), a vector outside what the shading allows, a texel the lookup of the
  // driver's own vector may not return.
  uint64_t coverageFails = 0, vectorFails = 0, lookupFails = 0;
  // The failing lookups by what went wrong (judge.hpp Failure), each kind's worst measure.
  std::array<uint64_t, kFailureCount> lookupFailures{};
  std::array<double, kFailureCount> lookupFailureWorst{};
  // A mip chain's pixels whose level is not judged (scene_levels.hpp: a value of the quad is no
  // single ball); their texel is judged against the levels the readback names.
  uint64_t freeLevels = 0;
  double worstVectorUnits = 0.0;  // the largest bound units of a failing vector
  // The viewer's error, over pixels the exact surface and the driver both show or where they
  // differ beyond snapping (those count 180): degrees between the exact surface's direction
  // and the direction the returned colour stands for (judge.hpp viewerDegrees); 180 for the
  // other side of the critical angle. Not scored: LINEAR footprints across a face edge, the
  // seed's map (wrongFaceRate instead).
  OrderStats degrees;
  uint64_t scored = 0;
  double texelDegrees = 0.0;  // one texel of the map, so degrees / texelDegrees are texels
  // The shading alone: degrees between the driver's vector and the exact surface's.
  OrderStats shadingDegrees;
  double wrongFaceRate = 0.0;     // of scored pixels, another face than the exact surface's
  uint64_t tirPixels = 0;         // where the exact surface refracts nowhere
  uint64_t nondeterministic = 0;  // pixels whose bits changed between the timed frames
  double frameSeconds = 0.0;      // the draw, median of the timed frames
  double setupSeconds = 0.0;      // the first frame's set-up (shaders, cube upload)
  double judgeSeconds = 0.0;
  std::vector<std::string> worst;  // a few failing pixels, described
  std::vector<StepResult> series;  // a sweep's steps, farthest first (SceneSweep)
  // On a user's map: CIEDE2000 (colour.hpp) between the colour frame the driver drew with the
  // map at this setup's size, format and filter and the map itself at the exact surface's
  // direction (sampleCube), over the pixels both show where the surface reflects or refracts.
  OrderStats colourDeltaE;
  uint64_t colourScored = 0;
  double colourFrameSeconds = 0.0;
  Status status = Status::Pass;  // pass, quality-warning, fail, skipped
  std::string reason;            // why skipped
  std::string headline() const;
  uint64_t fails() const { return counts[int(Verdict::Fail)]; }
};

// Draws the frame `repeats` times (timed; the first is judged, the others compared bit for
// bit), judges every pixel, and fills `images` if given.
// With a map, also draws the colour frame (once) and fills the colour error.
SceneResult runScene(Driver& driver, const SceneSetup& s, const JudgeOptions& opt, int repeats,
                     SceneImages* images = nullptr, const SceneMap* map = nullptr);
// The colour error of a colour frame drawn for s (pixels as renderScene returns them) into r.
void judgeColour(const SceneSetup& s, const SceneGeometry& g, std::span<const glm::vec4> px,
                 const SceneMap& map, SceneResult& r, SceneImages* images = nullptr);
// The judging alone, of a frame drawn for s (as renderScene returns it): for the tests.
SceneResult judgeScene(const SceneSetup& s, const SceneGeometry& g, std::span<const glm::vec4> px,
                       const JudgeOptions& opt, SceneImages* images = nullptr);
SceneGeometry geometryOf(const SceneSetup& s);
// The draw of s's front triangles, its vertices kept in `vertices`.
SceneDraw sceneDraw(const SceneSetup& s, const SceneGeometry& g, std::vector<glm::vec4>& vertices);

// An error budget: "p99.9<=0.5deg", "p99<=1texel", "max<=2deg", "p99<=1de" (p50, p99, p99.9 or
// max; deg or texel, a texel of each candidate's own map, of the viewer's angular error; de,
// CIEDE2000, of the colour error on a user's map).
struct SceneBudget {
  enum class Unit : uint8_t { Degrees, Texels, DeltaE };
  std::string quantile = "p99.9";
  double limit = 0.5;
  Unit unit = Unit::Degrees;
  std::string text() const;
  std::string_view unitName() const;           // "deg", "texels", "de"
  double measure(const SceneResult& r) const;  // the result's error in the budget's terms
  // A candidate (not the seed's map, not a sweep) that passes, and measure <= limit.
  bool meets(const SceneResult& r) const;
};
std::optional<SceneBudget> parseBudget(std::string_view text, std::string& why);

// How a candidate's map is filtered: one level NEAREST or LINEAR, or a full chain trilinear.
enum class MapFilter : uint8_t { Nearest, Linear, Trilinear };
std::string_view mapFilterName(MapFilter f);  // "nearest", "linear", "trilinear"
std::optional<MapFilter> mapFilterFromName(std::string_view name);

// The candidates to search: every combination, each format only where it holds the size.
struct SceneGrid {
  std::vector<int> levels{0, 1, 2, 3, 4, 5};
  std::vector<bool> perVertex{true, false};
  std::vector<int> mapSizes{32, 64, 128, 256, 512};
  std::vector<TexelFormat> formats{TexelFormat::Rgba8, TexelFormat::Rgb10a2};
  std::vector<MapFilter> filters{MapFilter::Nearest, MapFilter::Linear};
  // LINEAR and chains in every format (the colour frame filters the format itself), else in
  // the first only, as RGBA32F (the texel ids' blend is what the angular error reads; a chain's
  // ids carry the level).
  bool linearEveryFormat = false;
};
std::vector<SceneSetup> sceneCandidates(const SceneSetup& base, const SceneGrid& grid);
// The cheapest of `results` that meets the budget: fewest triangles, then per vertex before
// per fragment, then the fewest map bytes, then NEAREST before LINEAR before a chain; nothing
// when none does.
std::optional<size_t> cheapestSetup(const std::vector<SceneResult>& results,
                                    const SceneBudget& budget);

// The budget the main job's report applies, and its default scene: the seed's sphere as a
// mirror and as glass, the tessellations and maps it searches, and the seed-map frames it shows.
constexpr const char* kDefaultBudget = "p99<=1deg";
struct SceneStudy {
  std::vector<SceneSetup> candidates;
  // Frames whose images are kept besides the cheapest's: the tessellation series at one map
  // (where interpolation errs) and the seed's own six-colour map.
  std::vector<SceneSetup> gallery;
};
SceneStudy defaultSceneStudy();

}  // namespace envmap
