#include "results.hpp"

#include <chrono>
#include <ctime>
#include <fstream>

#include <fmt/format.h>

namespace envmap::report {
namespace {

nlohmann::json counts(const std::array<uint64_t, kVerdictCount>& c) {
  nlohmann::json j = nlohmann::json::object();
  for (int v = 0; v < kVerdictCount; ++v) j[std::string(verdictName(Verdict(v)))] = c[v];
  return j;
}

// JSON has no infinity or NaN: they are written as the strings "inf", "-inf" and "nan", the
// words the console prints (results.hpp).
nlohmann::json number(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

nlohmann::json caseJsonImpl(const CaseRecord& c) {
  const CaseResult& r = c.result;
  nlohmann::json j = {{"id", c.id()},
                      {"driver", c.driver},
                      {"name", c.name},
                      {"what", c.what},
                      {"probe", probeName(c.setup.kind)},
                      {"stage", stageName(c.setup.stage)},
                      {"method", methodName(c.setup.method)},
                      {"face_size", cubeSize(c.setup.kind, c.setup.faceSize)},
                      {"seamless", c.setup.seamless},
                      {"status", c.status},
                      {"reason", c.reason},
                      {"samples", r.samples},
                      {"counts", counts(r.counts)},
                      {"max_bound_units", number(r.maxBoundUnits)},
                      {"max_ulps", number(r.maxUlps)},
                      {"max_texels", number(r.maxTexels)},
                      {"nondeterministic", r.nondeterministic},
                      {"position_dependent", r.positionDependent},
                      {"headline", r.samples ? r.headline() : ""},
                      {"histograms", {{"ulps", r.ulpHistogram}, {"bound_units", r.unitHistogram}}},
                      {"timings",
                       {{"driver_s", r.driver.total()},
                        {"upload_s", r.driver.upload},
                        {"execute_s", r.driver.execute},
                        {"readback_s", r.driver.readback},
                        {"oracle_s", r.oracleSeconds},
                        {"harness_s", r.harnessSeconds},
                        {"wall_s", r.wallSeconds}}},
                      {"distance_unit", c.distanceUnit},
                      {"notes", r.notes},
                      {"digest", fmt::format("{:016x}", r.digest)},
                      {"alternatives", r.alternatives}};
  j["heat"] = nlohmann::json::array();
  for (int cls = 0; cls < 3 && !r.heat.cells.empty(); ++cls)
    for (int f = 0; f < kFaceCount; ++f)
      for (int tb = 0; tb < kHeatBins; ++tb)
        for (int sb = 0; sb < kHeatBins; ++sb)
          if (const uint32_t n = r.heat.at(cls, f, tb, sb))
            j["heat"].push_back({cls, f, tb, sb, n});
  j["failures"] = nlohmann::json::object();
  for (int f = 1; f < kFailureCount; ++f)
    if (r.failures[f])
      j["failures"][std::string(failureName(Failure(f)))] = {{"count", r.failures[f]},
                                                             {"worst", number(r.failureWorst[f])}};
  j["worst"] = nlohmann::json::array();
  for (const WorstSample& w : r.worst)
    j["worst"].push_back({{"index", w.index},
                          {"verdict", verdictName(w.verdict.verdict)},
                          {"bound_units", number(w.verdict.boundUnits)},
                          {"ulps", number(w.verdict.ulps)},
                          {"detail", w.detail}});
  j["series"] = nlohmann::json::array();
  for (const StepResult& s : r.series)
    j["series"].push_back({{"distance", number(s.distance)},
                           {"samples", s.samples},
                           {"counts", counts(s.counts)},
                           {"max_bound_units", number(s.maxBoundUnits)},
                           {"max_ulps", number(s.maxUlps)},
                           {"nan_or_inf", s.nanOrInf}});
  return j;
}

}  // namespace

std::string CaseRecord::id() const {
  std::string n = fmt::format("{}.{}.{}", driver, name, stageName(setup.stage));
  for (char& ch : n)
    if (ch == '/') ch = '.';
  return n;
}

std::string statusOf(const CaseResult& r) {
  if (r.count(Verdict::Fail) > 0) return "fail";
  if (r.nondeterministic > 0) return "nondeterministic";
  if (r.positionDependent > 0) return "position-dependent";
  return r.count(Verdict::QualityWarning) > 0 ? "quality-warning" : "pass";
}

bool failsRun(const std::string& status) {
  return status == "fail" || status == "crash" || status == "timeout" ||
         status == "unexpected-pass" || status == "nondeterministic" ||
         status == "position-dependent";
}

nlohmann::json toJson(const RunResults& run) {
  nlohmann::json j = {{"schema", "envmap-conform/results"},
                      {"version", kSchemaVersion},
                      {"state", run.state},
                      {"started", run.started},
                      {"finished", run.finished},
                      {"options", run.options}};
  j["drivers"] = nlohmann::json::array();
  for (const DriverIdentity& d : run.drivers) j["drivers"].push_back(identityToJson(d));
  j["unavailable"] = nlohmann::json::array();
  for (const auto& [name, reason] : run.unavailable)
    j["unavailable"].push_back({{"name", name}, {"reason", reason}});
  j["cases"] = nlohmann::json::array();
  for (const CaseRecord& c : run.cases) j["cases"].push_back(caseToJson(c));
  j["methods"] = nlohmann::json::array();
  for (const MethodRecord& m : run.methods) j["methods"].push_back(methodToJson(m));
  j["comparisons"] = run.comparisons;
  return j;
}

namespace {

Verdict verdictFromName(const std::string& name) {
  for (int v = 0; v < kVerdictCount; ++v)
    if (verdictName(Verdict(v)) == name) return Verdict(v);
  throw std::runtime_error("unknown verdict '" + name + "'");
}

std::array<uint64_t, kVerdictCount> countsFrom(const nlohmann::json& j) {
  std::array<uint64_t, kVerdictCount> c{};
  for (const auto& [name, n] : j.items()) c[int(verdictFromName(name))] = n.get<uint64_t>();
  return c;
}

// A number, or "inf", "-inf", "nan"; null (how files before these words wrote an unbounded
// error) reads as infinity.
double numberFrom(const nlohmann::json& j) {
  if (j.is_null()) return INFINITY;
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const std::string& w = j.get_ref<const std::string&>();
    if (w == "inf") return INFINITY;
    if (w == "-inf") return -INFINITY;
    if (w == "nan") return NAN;
  }
  throw std::runtime_error(
      fmt::format("{} is not a number, \"inf\", \"-inf\" or \"nan\"", j.dump().substr(0, 40)));
}

template <typename T>
T required(std::optional<T> v, const std::string& what) {
  if (!v) throw std::runtime_error("unknown " + what);
  return *v;
}

CaseRecord caseFromImpl(const nlohmann::json& j) {
  CaseRecord c;
  c.driver = j.at("driver");
  c.name = j.at("name");
  c.what = j.value("what", "");
  c.distanceUnit = j.value("distance_unit", "");
  c.status = j.at("status");
  c.reason = j.value("reason", "");
  c.setup.kind =
      required(probeFromName(j.at("probe").get<std::string>()), "probe " + j.at("probe").dump());
  c.setup.stage =
      required(stageFromName(j.at("stage").get<std::string>()), "stage " + j.at("stage").dump());
  c.setup.method = required(methodFromName(j.at("method").get<std::string>()),
                            "method " + j.at("method").dump());
  c.setup.faceSize = j.at("face_size");
  c.setup.seamless = j.at("seamless");
  CaseResult& r = c.result;
  r.name = c.name;
  r.setup = c.setup;
  r.samples = j.at("samples");
  r.counts = countsFrom(j.at("counts"));
  r.maxBoundUnits = numberFrom(j.at("max_bound_units"));
  r.maxUlps = numberFrom(j.at("max_ulps"));
  r.maxTexels = numberFrom(j.at("max_texels"));
  r.nondeterministic = j.value("nondeterministic", uint64_t(0));
  r.positionDependent = j.value("position_dependent", uint64_t(0));
  const nlohmann::json failures = j.value("failures", nlohmann::json::object());
  for (const auto& [name, f] : failures.items()) {
    int k = 1;
    while (k < kFailureCount && failureName(Failure(k)) != name) ++k;
    if (k == kFailureCount) throw std::runtime_error("unknown failure kind '" + name + "'");
    r.failures[k] = f.at("count").get<uint64_t>();
    r.failureWorst[k] = numberFrom(f.at("worst"));
  }
  j.at("histograms").at("ulps").get_to(r.ulpHistogram);
  j.at("histograms").at("bound_units").get_to(r.unitHistogram);
  const auto& t = j.at("timings");
  r.driver = {t.at("upload_s"), t.at("execute_s"), t.at("readback_s")};
  r.oracleSeconds = t.at("oracle_s");
  r.harnessSeconds = t.at("harness_s");
  r.wallSeconds = t.at("wall_s");
  for (const auto& w : j.at("worst"))
    r.worst.push_back({w.at("index"),
                       {verdictFromName(w.at("verdict")), numberFrom(w.at("bound_units")),
                        numberFrom(w.at("ulps"))},
                       w.at("detail")});
  for (const auto& s : j.at("series"))
    r.series.push_back({numberFrom(s.at("distance")), s.at("samples"), countsFrom(s.at("counts")),
                        numberFrom(s.at("max_bound_units")), numberFrom(s.at("max_ulps")),
                        s.at("nan_or_inf")});
  j.at("notes").get_to(r.notes);
  r.digest = std::stoull(j.value("digest", std::string("0")), nullptr, 16);
  j.value("alternatives", nlohmann::json::array()).get_to(r.alternatives);
  for (const auto& h : j.value("heat", nlohmann::json::array())) {
    if (r.heat.cells.empty())
      r.heat.cells.assign(size_t(3) * kFaceCount * kHeatBins * kHeatBins, 0);
    r.heat.cells[((h[0].get<int>() * kFaceCount + h[1].get<int>()) * kHeatBins + h[2].get<int>()) *
                     kHeatBins +
                 h[3].get<int>()] = h[4];
  }
  return c;
}

}  // namespace

nlohmann::json caseToJson(const CaseRecord& c) {
  return caseJsonImpl(c);
}
CaseRecord caseFromJson(const nlohmann::json& j) {
  return caseFromImpl(j);
}

nlohmann::json identityToJson(const DriverIdentity& d) {
  return {{"name", d.name},
          {"api", d.api},
          {"device", d.device},
          {"driver_version", d.driverVersion},
          {"sub_texel_precision_bits", d.subTexelPrecisionBits}};
}
DriverIdentity identityFromJson(const nlohmann::json& d) {
  return {d.at("name"), d.at("api"), d.at("device"), d.at("driver_version"),
          d.at("sub_texel_precision_bits")};
}

nlohmann::json methodToJson(const MethodRecord& m) {
  const MethodResult& r = m.result;
  return {{"driver", m.driver},
          {"operation", r.operation},
          {"method", methodName(r.setup.method)},
          {"stage", stageName(r.setup.stage)},
          {"samples", r.samples},
          {"driver_s", r.driverSeconds},
          {"samples_per_s", r.samplesPerSecond},
          {"max_ulps", number(r.maxUlps)},
          {"p999_ulps", number(r.p999Ulps)},
          {"max_bound_units", number(r.maxBoundUnits)},
          {"p999_bound_units", number(r.p999BoundUnits)},
          {"mismatch_rate", r.mismatchRate},
          {"fails", r.fails},
          {"quality_warnings", r.qualityWarnings}};
}

MethodRecord methodFromJson(const nlohmann::json& m) {
  MethodRecord rec;
  rec.driver = m.at("driver");
  MethodResult& r = rec.result;
  r.operation = m.at("operation");
  r.setup.method = required(methodFromName(m.at("method").get<std::string>()), "method");
  r.setup.stage = required(stageFromName(m.at("stage").get<std::string>()), "stage");
  r.setup.kind = r.operation == "lookup" ? ProbeKind::Lookup
                                         : required(probeFromName(r.operation), "operation");
  r.samples = m.at("samples");
  r.driverSeconds = m.at("driver_s");
  r.samplesPerSecond = m.at("samples_per_s");
  r.maxUlps = numberFrom(m.at("max_ulps"));
  r.p999Ulps = numberFrom(m.at("p999_ulps"));
  r.maxBoundUnits = numberFrom(m.at("max_bound_units"));
  r.p999BoundUnits = numberFrom(m.at("p999_bound_units"));
  r.mismatchRate = m.at("mismatch_rate");
  r.fails = m.at("fails");
  r.qualityWarnings = m.at("quality_warnings");
  return rec;
}

RunResults fromJson(const nlohmann::json& j) {
  if (j.value("schema", "") != "envmap-conform/results")
    throw std::runtime_error("not an envmap-conform results file");
  if (j.value("version", 0) != kSchemaVersion)
    throw std::runtime_error(fmt::format("results schema version {} (this build reads {})",
                                         j.value("version", 0), kSchemaVersion));
  RunResults run;
  run.state = j.at("state");
  run.started = j.value("started", "");
  run.finished = j.value("finished", "");
  run.options = j.value("options", nlohmann::json::object());
  for (const auto& d : j.at("drivers")) run.drivers.push_back(identityFromJson(d));
  for (const auto& u : j.at("unavailable"))
    run.unavailable.emplace_back(u.at("name"), u.at("reason"));
  for (const auto& c : j.at("cases")) run.cases.push_back(caseFromJson(c));
  for (const auto& m : j.at("methods")) run.methods.push_back(methodFromJson(m));
  run.comparisons = j.value("comparisons", nlohmann::json::array());
  return run;
}

RunResults readResults(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open", path.string()));
  try {
    return fromJson(nlohmann::json::parse(in));
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: {}", path.string(), e.what()));
  }
}

void writeAtomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out.flush()) throw std::runtime_error(fmt::format("{}: cannot write", tmp.string()));
  }
  std::filesystem::rename(tmp, path);
}

std::string nowIso8601() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace envmap::report
