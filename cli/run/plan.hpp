// What a run runs, where, in which order: per driver, its items (cases by stage, then methods,
// then the scene study), filtered and sharded, before anything starts or is written.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cases.hpp"
#include "envmap/driver.hpp"
#include "run.hpp"
#include "scene_study.hpp"

namespace envmap::cli {

// One thing to run on one driver.
enum class ItemKind { Case, Method, Scene };
struct Item {
  ItemKind kind;
  const CaseSpec* spec = nullptr;  // a case's spec (Plan::cases), else null
  ProbeSetup setup;                // with the stage
  std::string name;                // the case's name, methods/<operation>/<method>, scene/seed
  std::string id(const std::string& driver) const;  // its test name (report::testName)
};

struct Plan {
  std::vector<CaseSpec> cases;  // the specs the items point into
  SceneStudy study;             // the scene item's frames
  SceneBudget budget;           // --scene-budget, parsed once
  std::optional<SceneMap> map;  // --scene-map, read once before the workers start
  std::vector<std::string> sceneLabels;
  std::vector<std::string> drivers;                              // by full name
  std::vector<std::pair<std::string, std::string>> unavailable;  // offered, cannot start
  std::vector<std::vector<Item>> work;                           // per driver
  std::vector<std::string> filters;  // --filter, and the failures --rerun-failures names
  size_t total = 0;
};

// The plan for `opt` among the drivers `offers` lists. InputError for bad options or a filter
// that matches nothing; NotSupported for a requested driver not offered. Nothing when
// --rerun-failures names a results file with no failure in it (said on stdout).
std::optional<Plan> makePlan(const Options& opt, const std::vector<DriverOffer>& offers);

// The full names an item answers to: its own id, and for the scene study every frame's (a
// frame's name selects the whole study, which runs as one item).
std::vector<std::string> fullNames(const Plan& plan, const Item& item, const std::string& driver);

// fnmatch(3) glob matching.
bool matches(const std::string& glob, const std::string& name);

}  // namespace envmap::cli
