// The scene study the main job runs on each driver (`scene/seed`) and `scene` runs with its own
// grid: the seed's sphere as a mirror and as glass over the tessellations and maps it searches,
// the seed-map frames it shows, the sweeps; each frame judged per pixel, the images of the
// kept frames written as PPM for the report.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "envmap/driver.hpp"
#include "results.hpp"
#include "scenes.hpp"

namespace envmap::cli {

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

// Runs `study` on `driver` and returns its records; the gallery's images and, per material,
// the cheapest meeting `budget`'s are written under out/scenes/<driver stem>/ as PPM. With a
// user's map, each candidate is also drawn with its colours (runScene).
std::vector<report::SceneRecord> runSceneStudy(Driver& driver, const SceneStudy& study,
                                               const SceneBudget& budget,
                                               const std::filesystem::path& out,
                                               const JudgeOptions& opt, int repeats,
                                               const SceneMap* map = nullptr);

// The images of a frame under out/scenes/<stem>/<label>-{frame,oracle,heat}.ppm (and, on a
// user's map, -colour and -reference); the path stem
// relative to `out` (what SceneRecord::images holds).
std::string keepImages(const SceneImages& im, const std::filesystem::path& out,
                       const std::string& stem, const std::string& label);

}  // namespace envmap::cli
