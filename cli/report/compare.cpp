#include "compare.hpp"

#include <algorithm>
#include <map>

#include <fmt/format.h>

namespace envmap::report {
namespace {

// Statuses a run counts against the driver (expected failures included: they are failures).
bool bad(Status status) {
  return failsRun(status) || isExpected(status);
}

std::string list(const std::vector<uint64_t>& v) {
  std::string s;
  for (size_t k = 0; k < v.size() && k < 6; ++k) s += fmt::format("{}{}", k ? ", " : "", v[k]);
  return v.size() > 6 ? fmt::format("{} and {} more", s, v.size() - 6) : s;
}

}  // namespace

std::string baselineText(const RunResults& run, const std::string& driver) {
  const auto id = std::find_if(run.drivers.begin(), run.drivers.end(),
                               [&](const DriverIdentity& d) { return d.name == driver; });
  if (id == run.drivers.end())
    throw std::runtime_error(fmt::format("driver {} did not run", driver));
  const nlohmann::json head = {{"schema", "envmap-conform/baseline"},
                               {"version", kBaselineVersion},
                               {"recorded", run.finished},
                               {"driver", identityToJson(*id)},
                               {"options", run.options}};
  std::string text = "{\n";
  for (const auto& [key, value] : head.items())
    text += fmt::format(" \"{}\": {},\n", key, value.dump());
  text += " \"cases\": [\n";
  bool first = true;
  for (const CaseRecord& c : run.cases) {
    // Skipped and unrun cases have nothing to compare (compareWithBaseline ignores them too).
    if (c.driver != driver || c.name.rfind("methods/", 0) == 0 || !wasRun(c.status)) continue;
    const nlohmann::json full = caseToJson(c);  // the baseline keeps what identifies a change
    nlohmann::json j = nlohmann::json::object();
    for (const char* key : {"id", "probe", "stage", "method", "face_size", "seamless", "status",
                            "samples", "counts", "digest", "alternatives"})
      j[key] = full.at(key);
    text += (first ? "  " : ",\n  ") + j.dump();
    first = false;
  }
  return text + "\n ]\n}\n";
}

size_t Comparison::count(const std::string& kind) const {
  return size_t(std::count_if(cases.begin(), cases.end(),
                              [&](const CaseChange& c) { return c.kind == kind; }));
}

std::string Comparison::summary() const {
  std::string s = fmt::format("compared with {} ({}):", baseline, driver);
  for (const char* kind : {"unchanged", "changed", "fixed", "regressed", "new", "missing"})
    s += fmt::format(" {} {}", count(kind), kind);
  if (baselineVersion != runVersion)
    s += fmt::format("\nnote: the baseline's driver is {}, this run's is {}", baselineVersion,
                     runVersion);
  for (const CaseChange& c : cases)
    if (c.kind != "unchanged")
      s += fmt::format("\n  {} {}{}", c.kind, c.id, c.detail.empty() ? "" : ": " + c.detail);
  return s;
}

namespace {

// A baseline is input: each case must hold what the comparison reads, in its types and ranges.
void checkBaselineCases(const nlohmann::json& baseline, const std::string& file) {
  const auto bad = [&](size_t k, const std::string& what) {
    return std::runtime_error(fmt::format("{}: cases[{}]: {}", file, k, what));
  };
  if (!baseline.contains("cases") || !baseline.at("cases").is_array())
    throw std::runtime_error(file + ": 'cases' is missing or not an array");
  const nlohmann::json& cases = baseline.at("cases");
  for (size_t k = 0; k < cases.size(); ++k) {
    const nlohmann::json& c = cases[k];
    if (!c.is_object()) throw bad(k, "not an object");
    for (const char* key : {"id", "status", "digest"})
      if (!c.contains(key) || !c.at(key).is_string())
        throw bad(k, fmt::format("'{}' is not a string", key));
    // What identifies the case's setup: each a value the suite knows.
    auto name = [&](const char* key, auto fromName) {
      if (!c.contains(key) || !c.at(key).is_string() || !fromName(c.at(key).get<std::string>()))
        throw bad(k, fmt::format("'{}' is {}, not a known name", key,
                                 c.contains(key) ? c.at(key).dump().substr(0, 40) : "missing"));
    };
    name("status", statusFromName);
    name("probe", probeFromName);
    name("stage", stageFromName);
    name("method", methodFromName);
    if (!c.contains("face_size") || !c.at("face_size").is_number_unsigned() ||
        c.at("face_size").get<uint64_t>() < 1 || c.at("face_size").get<uint64_t>() > (1u << 14))
      throw bad(k, "'face_size' is not a whole number in 1..16384");
    if (!c.contains("seamless") || !c.at("seamless").is_boolean())
      throw bad(k, "'seamless' is not true or false");
    if (!c.contains("samples") || !c.at("samples").is_number_unsigned())
      throw bad(k, "'samples' is not a whole number >= 0");
    if (!c.contains("counts") || !c.at("counts").is_object())
      throw bad(k, "'counts' is not an object");
    for (const auto& [name, n] : c.at("counts").items())
      if (!n.is_number_unsigned())
        throw bad(k, fmt::format("count '{}' is not a whole number >= 0", name.substr(0, 40)));
    if (!c.contains("alternatives") || !c.at("alternatives").is_array())
      throw bad(k, "'alternatives' is not an array");
    uint64_t last = 0;
    bool first = true;
    for (const nlohmann::json& a : c.at("alternatives")) {
      if (!a.is_number_unsigned())
        throw bad(k,
                  fmt::format("alternative {} is not a sample index >= 0", a.dump().substr(0, 40)));
      if (!first && a.get<uint64_t>() <= last) throw bad(k, "'alternatives' is not ascending");
      last = a.get<uint64_t>(), first = false;
    }
  }
  if (!baseline.contains("driver") || !baseline.at("driver").is_object())
    throw std::runtime_error(file + ": 'driver' is missing or not an object");
}

}  // namespace

Comparison compareWithBaseline(const nlohmann::json& baseline, const std::string& file,
                               const RunResults& run) {
  if (!baseline.is_object() || !baseline.contains("schema") ||
      baseline.at("schema") != "envmap-conform/baseline")
    throw std::runtime_error(file + ": not an envmap-conform baseline");
  if (!baseline.contains("version") || baseline.at("version") != kBaselineVersion)
    throw std::runtime_error(fmt::format(
        "{}: baseline version {} (this build reads {})", file,
        baseline.value("version", nlohmann::json()).dump().substr(0, 20), kBaselineVersion));
  checkBaselineCases(baseline, file);
  Comparison cmp;
  cmp.baseline = file;
  const DriverIdentity base = [&] {
    try {
      return identityFromJson(baseline.at("driver"));
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("{}: driver: {}", file, e.what()));
    }
  }();
  cmp.driver = base.name;
  cmp.baselineVersion = fmt::format("{} {}", base.device, base.driverVersion);
  for (const DriverIdentity& d : run.drivers)
    if (d.name == base.name) cmp.runVersion = fmt::format("{} {}", d.device, d.driverVersion);
  std::map<std::string, const CaseRecord*> now;
  for (const CaseRecord& c : run.cases)
    if (c.driver == base.name && wasRun(c.status)) now[c.id()] = &c;
  for (const auto& b : baseline.at("cases")) {
    const std::string id = b.at("id");
    const auto it = now.find(id);
    if (it == now.end()) {
      cmp.cases.push_back({id, "missing", "in the baseline, not run now"});
      continue;
    }
    const CaseRecord& c = *it->second;
    now.erase(it);
    const Status was = *statusFromName(b.at("status").get<std::string>());
    if (!bad(was) && bad(c.status)) {
      cmp.cases.push_back(
          {id, "regressed", fmt::format("{} -> {}", statusName(was), statusName(c.status))});
      continue;
    }
    if (bad(was) && !bad(c.status)) {
      cmp.cases.push_back(
          {id, "fixed", fmt::format("{} -> {}", statusName(was), statusName(c.status))});
      continue;
    }
    std::vector<std::string> moved;
    // The same id with another setup: the case was redefined, so its numbers say little.
    const nlohmann::json now = caseToJson(c);
    for (const char* key : {"probe", "stage", "method", "face_size", "seamless"})
      if (b.at(key) != now.at(key))
        moved.push_back(fmt::format("{} {} -> {}", key, b.at(key).dump(), now.at(key).dump()));
    if (was != c.status)
      moved.push_back(fmt::format("status {} -> {}", statusName(was), statusName(c.status)));
    if (b.at("samples").get<uint64_t>() != c.result.samples)
      moved.push_back(
          fmt::format("samples {} -> {}", b.at("samples").get<uint64_t>(), c.result.samples));
    for (int v = 0; v < kVerdictCount; ++v) {
      const std::string name(verdictName(Verdict(v)));
      const uint64_t before = b.at("counts").value(name, uint64_t(0)), after = c.result.counts[v];
      if (before != after) moved.push_back(fmt::format("{} {} -> {}", name, before, after));
    }
    const std::vector<uint64_t> was_alt = b.at("alternatives");
    std::vector<uint64_t> added, removed;
    std::set_difference(c.result.alternatives.begin(), c.result.alternatives.end(), was_alt.begin(),
                        was_alt.end(), std::back_inserter(added));
    std::set_difference(was_alt.begin(), was_alt.end(), c.result.alternatives.begin(),
                        c.result.alternatives.end(), std::back_inserter(removed));
    if (!added.empty())
      moved.push_back(fmt::format("now takes an alternative at sample {}", list(added)));
    if (!removed.empty())
      moved.push_back(fmt::format("no longer takes one at sample {}", list(removed)));
    const std::string digest = fmt::format("{:016x}", c.result.digest);
    if (b.at("digest") != digest)
      moved.push_back(
          fmt::format("readback digest {} -> {}", b.at("digest").get<std::string>(), digest));
    // Legal, so no regression by itself: noted, since the samples' bits then depend on where
    // they sat (the suite keeps its batch layout fixed, so the digest stays comparable).
    if (c.result.positionDependent > 0)
      moved.push_back(fmt::format("{} samples position-dependent (a quality warning)",
                                  c.result.positionDependent));
    std::string detail;
    for (const std::string& m : moved) detail += (detail.empty() ? "" : "; ") + m;
    cmp.cases.push_back({id, moved.empty() ? "unchanged" : "changed", detail});
  }
  for (const auto& [id, c] : now) cmp.cases.push_back({id, "new", "not in the baseline"});
  return cmp;
}

nlohmann::json toJson(const Comparison& c) {
  nlohmann::json j = {{"baseline", c.baseline},
                      {"driver", c.driver},
                      {"baseline_version", c.baselineVersion},
                      {"run_version", c.runVersion}};
  j["counts"] = nlohmann::json::object();
  for (const char* kind : {"unchanged", "changed", "fixed", "regressed", "new", "missing"})
    j["counts"][kind] = c.count(kind);
  j["cases"] = nlohmann::json::array();
  for (const CaseChange& ch : c.cases)
    j["cases"].push_back({{"id", ch.id}, {"kind", ch.kind}, {"detail", ch.detail}});
  return j;
}

}  // namespace envmap::report
