#include "scene_study.hpp"

#include <map>

#include <fmt/format.h>

namespace envmap::cli {
namespace {

// A binary PPM (P6): the simplest image file every viewer and OpenImageIO read.
void writePpm(const std::filesystem::path& path, int w, int h, const std::vector<uint8_t>& rgb) {
  std::string file = fmt::format("P6\n{} {}\n255\n", w, h);
  file.append(reinterpret_cast<const char*>(rgb.data()), rgb.size());
  report::writeAtomically(path, file);  // whole or not at all; DiskError with the OS's reason
}

}  // namespace

std::string keepImages(const SceneImages& im, const std::filesystem::path& out,
                       const std::string& stem, const std::string& label) {
  const std::filesystem::path dir = out / "scenes" / stem;
  std::filesystem::create_directories(dir);
  const std::string rel = fmt::format("scenes/{}/{}", stem, label);
  writePpm(out / (rel + "-frame.ppm"), im.width, im.height, im.frame);
  writePpm(out / (rel + "-oracle.ppm"), im.width, im.height, im.oracle);
  writePpm(out / (rel + "-heat.ppm"), im.width, im.height, im.heat);
  if (!im.colour.empty()) {
    writePpm(out / (rel + "-colour.ppm"), im.width, im.height, im.colour);
    writePpm(out / (rel + "-reference.ppm"), im.width, im.height, im.reference);
  }
  return rel;
}

std::vector<report::SceneRecord> runSceneStudy(Driver& driver, const SceneStudy& study,
                                               const SceneBudget& budget,
                                               const std::filesystem::path& out,
                                               const JudgeOptions& opt, int repeats,
                                               const SceneMap* map) {
  const std::string stem = driverFileStem(driver.identity().name);
  std::vector<report::SceneRecord> recs;
  std::vector<SceneImages> images;
  auto run = [&](const SceneSetup& s, bool keep) {
    SceneImages im;
    report::SceneRecord r{driver.identity().name, runScene(driver, s, opt, repeats, &im, map), "",
                          ""};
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

}  // namespace envmap::cli
