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

// JSON has no infinity: an unbounded error is written as null.
nlohmann::json number(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

nlohmann::json caseJson(const CaseRecord& c) {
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
                      {"notes", r.notes}};
  j["worst"] = nlohmann::json::array();
  for (const WorstSample& w : r.worst)
    j["worst"].push_back({{"index", w.index},
                          {"verdict", verdictName(w.verdict.verdict)},
                          {"bound_units", number(w.verdict.boundUnits)},
                          {"ulps", number(w.verdict.ulps)},
                          {"detail", w.detail}});
  j["series"] = nlohmann::json::array();
  for (const StepResult& s : r.series)
    j["series"].push_back({{"distance", s.distance},
                           {"samples", s.samples},
                           {"counts", counts(s.counts)},
                           {"max_bound_units", number(s.maxBoundUnits)},
                           {"max_ulps", number(s.maxUlps)},
                           {"nan_or_inf", s.nanOrInf}});
  return j;
}

}  // namespace

std::string CaseRecord::id() const {
  std::string n = name;
  for (char& ch : n)
    if (ch == '/') ch = '.';
  return fmt::format("{}.{}.{}", driver, n, stageName(setup.stage));
}

std::string statusOf(const CaseResult& r) {
  if (r.count(Verdict::Fail) > 0) return "fail";
  return r.count(Verdict::QualityWarning) > 0 ? "quality-warning" : "pass";
}

nlohmann::json toJson(const RunResults& run) {
  nlohmann::json j = {{"schema", "envmap-conform/results"},
                      {"version", kSchemaVersion},
                      {"state", run.state},
                      {"started", run.started},
                      {"finished", run.finished},
                      {"options", run.options}};
  j["drivers"] = nlohmann::json::array();
  for (const DriverIdentity& d : run.drivers)
    j["drivers"].push_back({{"name", d.name},
                            {"api", d.api},
                            {"device", d.device},
                            {"driver_version", d.driverVersion},
                            {"sub_texel_precision_bits", d.subTexelPrecisionBits}});
  j["unavailable"] = nlohmann::json::array();
  for (const auto& [name, reason] : run.unavailable)
    j["unavailable"].push_back({{"name", name}, {"reason", reason}});
  j["cases"] = nlohmann::json::array();
  for (const CaseRecord& c : run.cases) j["cases"].push_back(caseJson(c));
  j["methods"] = nlohmann::json::array();
  for (const MethodRecord& m : run.methods) {
    const MethodResult& r = m.result;
    j["methods"].push_back({{"driver", m.driver},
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
                            {"quality_warnings", r.qualityWarnings}});
  }
  return j;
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
