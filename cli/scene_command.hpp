// `envmap-conform scene`: the seed's scene drawn by each driver in every candidate setup
// (tessellation, per vertex or per fragment, map size, format, filter), each frame judged per
// pixel, and the cheapest setup that meets an error budget, with its frame time.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "envmap/driver.hpp"
#include "results.hpp"
#include "scenes.hpp"

namespace envmap::cli {

void addSceneCommand(CLI::App& app);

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
// the cheapest meeting `budget`'s are written under out/scenes/<driver stem>/ as PPM.
std::vector<report::SceneRecord> runSceneStudy(Driver& driver, const SceneStudy& study,
                                               const SceneBudget& budget,
                                               const std::filesystem::path& out,
                                               const JudgeOptions& opt, int repeats);

}  // namespace envmap::cli
