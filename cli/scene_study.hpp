// Running a scene study (scenes.hpp's SceneStudy: the main job's on each driver, `scene/seed`,
// or `scene`'s own grid): each frame judged per pixel, its record for results.json, the images
// of the kept frames written as PPM for the report.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "envmap/driver.hpp"
#include "results.hpp"
#include "scenes.hpp"

namespace envmap::cli {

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
