#include "plan.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <charconv>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "exits.hpp"
#include "map_reader.hpp"
#include "methods.hpp"
#include "outcome.hpp"

namespace envmap::cli {
namespace {

std::pair<size_t, size_t> parseShard(const std::string& s) {
  const size_t slash = s.find('/');
  auto number = [&](std::string_view digits, size_t& out) {
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), out);
    return !digits.empty() && ec == std::errc() && end == digits.data() + digits.size();
  };
  size_t i = 0, n = 0;
  if (slash == std::string::npos || !number(std::string_view(s).substr(0, slash), i) ||
      !number(std::string_view(s).substr(slash + 1), n) || n == 0 || i >= n)
    throw InputError(fmt::format("--shard {}: expected I/N with 0 <= I < N", shown(s)));
  return {i, n};
}

// --shard I/N, or deqp-runner's --fraction N --fraction-start K (K from 1): shard K-1 of N.
std::pair<size_t, size_t> shardOf(const Options& opt) {
  if (opt.fraction && opt.shard != "0/1")
    throw InputError("--fraction and --shard: give one of them");
  if (!opt.fraction && opt.fractionStart != 1)
    throw InputError("--fraction-start needs --fraction");
  if (opt.fraction && opt.fractionStart > opt.fraction)
    throw InputError(fmt::format("--fraction-start {} is more than --fraction {}",
                                 opt.fractionStart, opt.fraction));
  return opt.fraction ? std::pair<size_t, size_t>{opt.fractionStart - 1, opt.fraction}
                      : parseShard(opt.shard);
}

// A filter is a glob over an item's name ("lookup/corners", "methods/reflect/*") or over its
// full names ("vulkan.lavapipe.lookup.corners.fragment", as results, junit and --list print).
bool selected(const Plan& plan, const Item& item, const std::string& driver) {
  if (plan.filters.empty()) return true;
  const std::vector<std::string> names = fullNames(plan, item, driver);
  for (const std::string& f : plan.filters) {
    if (matches(f, item.name)) return true;
    for (const std::string& n : names)
      if (matches(f, n)) return true;
  }
  return false;
}

}  // namespace

bool matches(const std::string& glob, const std::string& name) {
  return fnmatch(glob.c_str(), name.c_str(), 0) == 0;
}

std::string Item::id(const std::string& driver) const {
  return report::testName(driver, name, stageName(setup.stage));
}

std::vector<std::string> fullNames(const Plan& plan, const Item& item, const std::string& driver) {
  if (item.kind != ItemKind::Scene) return {item.id(driver)};
  std::vector<std::string> names;
  for (const std::string& label : plan.sceneLabels)
    names.push_back(report::testName(driver, "scene", label));
  return names;
}

std::optional<Plan> makePlan(const Options& opt, const std::vector<DriverOffer>& offers) {
  const std::pair<size_t, size_t> split = shardOf(opt);
  const size_t shard = split.first, shards = split.second;  // (a lambda below takes them)
  Plan plan;
  plan.cases = defaultCases(opt.samples);
  std::string why;
  const std::optional<SceneBudget> budget = parseBudget(opt.sceneBudget, why);
  if (!budget) throw InputError(fmt::format("--scene-budget {}: {}", shown(opt.sceneBudget), why));
  plan.budget = *budget;
  if (budget->unit == SceneBudget::Unit::DeltaE && opt.sceneMap.empty())
    throw InputError(fmt::format("--scene-budget {}: a colour budget needs --scene-map",
                                 shown(opt.sceneBudget)));
  // The drivers by full name: every one offered here, or each one requested, which must be
  // offered (else exit 3 before anything is written: a missing driver is not a pass).
  for (const std::string& requested : opt.drivers) {
    const std::optional<std::string> name = resolveDriver(requested, {opt.device}, offers, why);
    if (!name) throw NotSupported(fmt::format("driver {}: {}", requested, why));
    if (std::find(plan.drivers.begin(), plan.drivers.end(), *name) == plan.drivers.end())
      plan.drivers.push_back(*name);
  }
  if (opt.drivers.empty())
    for (const DriverOffer& o : offers) {
      if (o.reason.empty())
        plan.drivers.push_back(o.name);
      else
        plan.unavailable.emplace_back(o.name, o.reason);
    }
  plan.study = defaultSceneStudy();
  if (!opt.sceneMap.empty() && opt.scenes) {
    PendingMap pending = startUserMap(opt.sceneMap, opt.sceneMapLayout, 0);
    UserMap user = finishUserMap(pending);
    fmt::print("scene map {}", user.describe());
    plan.map = std::move(user.map);
  }
  if (opt.scenes)
    for (const auto* list : {&plan.study.candidates, &plan.study.gallery})
      for (const SceneSetup& s : *list) plan.sceneLabels.push_back(sceneLabel(s));
  plan.filters = opt.filters;
  if (!opt.rerunFailures.empty()) {
    const report::RunResults before = [&] {
      try {
        return report::readResults(opt.rerunFailures);
      } catch (const std::exception& e) {
        throw InputError(fmt::format("--rerun-failures {}", e.what()));
      }
    }();
    for (const report::Test& t : report::testsOf(before))
      if (failsRun(t.status)) plan.filters.push_back(t.id);
    if (plan.filters.size() == opt.filters.size()) {
      fmt::print("envmap-conform run: nothing to rerun: {} lists no failures\n", opt.rerunFailures);
      return std::nullopt;
    }
  }
  // Per driver in a fixed order: cases by stage, then methods, then the scene. Shards take
  // every N-th item of the whole list.
  plan.work.resize(plan.drivers.size());
  size_t index = 0;
  for (size_t d = 0; d < plan.drivers.size(); ++d) {
    // A variant runs the items it is about (driverVariants()).
    const DriverVariant* variant = variantOf(plan.drivers[d]);
    auto inScope = [&](const Item& item) {
      if (!variant || variant->scope.empty()) return true;
      return std::any_of(variant->scope.begin(), variant->scope.end(),
                         [&](const std::string& glob) { return matches(glob, item.name); });
    };
    auto consider = [&](Item item) {
      if (inScope(item) && selected(plan, item, plan.drivers[d]) && index++ % shards == shard)
        plan.work[d].push_back(std::move(item)), ++plan.total;
    };
    for (const CaseSpec& c : plan.cases)
      for (const std::string& s : opt.stages) {
        ProbeSetup setup = c.setup;
        setup.stage = *stageFromName(s);
        consider({ItemKind::Case, &c, setup, c.name});
      }
    if (opt.methods)
      for (ProbeSetup m : methodSetups())
        for (const std::string& s : opt.stages) {
          m.stage = *stageFromName(s);
          consider({ItemKind::Method, nullptr, m,
                    fmt::format("methods/{}/{}", operationOf(m.kind), methodLabel(m))});
        }
    if (opt.scenes) consider({ItemKind::Scene, nullptr, ProbeSetup{}, "scene/seed"});
  }
  if (plan.total == 0)
    throw InputError(fmt::format("no case matches --filter {}", fmt::join(plan.filters, " ")));
  if (opt.reverse)
    for (std::vector<Item>& items : plan.work) std::reverse(items.begin(), items.end());
  return plan;
}

}  // namespace envmap::cli
