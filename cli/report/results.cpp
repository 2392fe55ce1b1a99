#include "results.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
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

nlohmann::json seriesToJson(const std::vector<StepResult>& series) {
  nlohmann::json j = nlohmann::json::array();
  for (const StepResult& s : series)
    j.push_back({{"distance", number(s.distance)},
                 {"samples", s.samples},
                 {"counts", counts(s.counts)},
                 {"max_bound_units", number(s.maxBoundUnits)},
                 {"max_ulps", number(s.maxUlps)},
                 {"nan_or_inf", s.nanOrInf},
                 {"max_deg", number(s.maxDegrees)}});
  return j;
}

// The mip probe's chain and level filter (probe.hpp's MipChain).
nlohmann::json mipToJson(const MipChain& m) {
  nlohmann::json j = {{"levels", m.levels},  {"base_level", m.base}, {"max_level", m.max},
                      {"min_lod", m.minLod}, {"max_lod", m.maxLod},  {"linear", m.linear}};
  if (m.bias != 0.0f) j["lod_bias"] = m.bias;  // only where a sampler has one
  if (m.bilinear) j["bilinear"] = true;        // only where levels filter LINEAR
  return j;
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
                      {"status", statusName(c.status)},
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
                        {"setup_s", r.driver.setup},
                        {"oracle_s", r.oracleSeconds},
                        {"harness_s", r.harnessSeconds},
                        {"wall_s", r.wallSeconds}}},
                      {"distance_unit", c.distanceUnit},
                      {"notes", r.notes},
                      {"digest", fmt::format("{:016x}", r.digest)},
                      {"alternatives", r.alternatives}};
  if (mipmapped(c.setup.kind)) j["mip"] = mipToJson(c.setup.mip);
  if (c.setup.wrap != Wrap::ClampToEdge) j["wrap"] = wrapName(c.setup.wrap);  // where set
  if (c.setup.format != TexelFormat::Rgba32f) j["format"] = formatName(c.setup.format);
  if (c.setup.upload != Upload::Storage) j["upload"] = uploadName(c.setup.upload);  // where set
  if (compares(c.setup.kind)) j["compare"] = compareOpName(c.setup.compare);        // the probe's
  if (c.setup.cubeLayers > 0) j["cube_layers"] = c.setup.cubeLayers;  // a cube map array's
  if (c.setup.cubeLayers > 0 && (compares(c.setup.kind) || mipmapped(c.setup.kind)))
    j["array_layer"] = c.setup.arrayLayer;  // the case's layer coordinate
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
  j["series"] = seriesToJson(r.series);
  return j;
}

}  // namespace

std::string testName(const std::string& driver, const std::string& name, std::string_view last) {
  std::string n = fmt::format("{}.{}.{}", driver, name, last);
  for (char& ch : n)
    if (ch == '/') ch = '.';
  return n;
}

std::string CaseRecord::id() const {
  return testName(driver, name, stageName(setup.stage));
}

std::string MethodRecord::name() const {
  return fmt::format("methods/{}/{}", operationOf(result.setup.kind), methodLabel(result.setup));
}

std::string MethodRecord::id() const {
  return testName(driver, name(), stageName(result.setup.stage));
}

Status statusOf(const CaseResult& r) {
  if (r.count(Verdict::Fail) > 0) return Status::Fail;
  if (r.nondeterministic > 0) return Status::Nondeterministic;
  // The same input giving other bits at another batch position is legal (GLSL 4.60 §4.8: "In
  // general, such variance ... is allowed"; neither API ties a lookup's rounding to other
  // invocations): a quality warning, reported with its evidence. Where the shader declared
  // the computation `precise` (§4.8.2), it is a failure.
  if (r.positionDependent > 0)
    return declaresPrecise(r.setup.method) ? Status::PositionDependent : Status::QualityWarning;
  return r.count(Verdict::QualityWarning) > 0 ? Status::QualityWarning : Status::Pass;
}

nlohmann::json toJson(const RunResults& run) {
  nlohmann::json j = {{"schema", "envmap-conform/results"},
                      {"version", kSchemaVersion},
                      {"suite_version", run.suiteVersion},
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
  j["scenes"] = nlohmann::json::array();
  for (const SceneRecord& s : run.scenes) j["scenes"].push_back(sceneToJson(s));
  j["comparisons"] = run.comparisons;
  return j;
}

namespace {

// Checked reads: a results file is input, so every field is checked for its type and range,
// and an error names the field.
using nlohmann::json;

const json& field(const json& j, const char* key) {
  if (!j.is_object()) throw std::runtime_error(fmt::format("expected an object holding '{}'", key));
  const auto it = j.find(key);
  if (it == j.end()) throw std::runtime_error(fmt::format("'{}' is missing", key));
  return *it;
}

// A whole number in [0, hi]; `what` names it in the error.
uint64_t wholeValue(const json& v, const std::string& what, uint64_t hi = UINT64_MAX) {
  uint64_t n = 0;
  if (v.is_number_unsigned())
    n = v.get<uint64_t>();
  else if (v.is_number_integer() && v.get<int64_t>() >= 0)
    n = uint64_t(v.get<int64_t>());
  else if (v.is_number_float() && v.get<double>() >= 0 && v.get<double>() < 0x1p53 &&
           std::floor(v.get<double>()) == v.get<double>())
    n = uint64_t(v.get<double>());
  else
    throw std::runtime_error(
        fmt::format("'{}' is {}, not a whole number >= 0", what, v.dump().substr(0, 40)));
  if (n > hi) throw std::runtime_error(fmt::format("'{}' is {}, more than {}", what, n, hi));
  return n;
}
uint64_t whole(const json& j, const char* key, uint64_t hi = UINT64_MAX) {
  return wholeValue(field(j, key), key, hi);
}
std::string text(const json& j, const char* key) {
  const json& v = field(j, key);
  if (!v.is_string())
    throw std::runtime_error(fmt::format("'{}' is {}, not a string", key, v.dump().substr(0, 40)));
  return v.get<std::string>();
}
std::string text(const json& j, const char* key, const std::string& otherwise) {
  return j.is_object() && j.contains(key) ? text(j, key) : otherwise;
}

// A whole number >= 1: a size (a face, a frame) that cannot be 0.
uint64_t positive(const json& j, const char* key, uint64_t hi) {
  const uint64_t n = whole(j, key, hi);
  if (n == 0) throw std::runtime_error(fmt::format("'{}' is 0, not a size", key));
  return n;
}

// Where a scene's images are, relative to the results folder and inside it: the renderer
// writes PNGs beside them, so an absolute path or a ".." would write outside the folder.
std::string imagesPath(const json& j) {
  const std::string images = text(j, "images");
  const std::filesystem::path p(images);
  bool inside = !p.is_absolute() && !p.has_root_name();
  for (const std::filesystem::path& part : p) inside = inside && part != ".." && part != ".";
  if (!inside)
    throw std::runtime_error(fmt::format("'images' is '{}', not a path inside the results folder",
                                         images.substr(0, 40)));
  return images;
}

bool flag(const json& j, const char* key) {
  const json& v = field(j, key);
  if (!v.is_boolean()) throw std::runtime_error(fmt::format("'{}' is not true or false", key));
  return v.get<bool>();
}

// Seconds: a finite number >= 0.
double seconds(const json& j, const char* key) {
  const json& v = field(j, key);
  if (!v.is_number() || !(v.get<double>() >= 0.0) || !std::isfinite(v.get<double>()))
    throw std::runtime_error(
        fmt::format("'{}' is {}, not a time in seconds", key, v.dump().substr(0, 40)));
  return v.get<double>();
}

const json& array(const json& j, const char* key) {
  const json& v = field(j, key);
  if (!v.is_array()) throw std::runtime_error(fmt::format("'{}' is not an array", key));
  return v;
}

template <size_t N>
void fixedArray(const json& j, const char* key, std::array<uint64_t, N>& out) {
  const json& v = array(j, key);
  if (v.size() != N)
    throw std::runtime_error(fmt::format("'{}' has {} entries, not {}", key, v.size(), N));
  for (size_t k = 0; k < N; ++k) out[k] = wholeValue(v[k], key);
}

Verdict verdictFromName(const std::string& name) {
  for (int v = 0; v < kVerdictCount; ++v)
    if (verdictName(Verdict(v)) == name) return Verdict(v);
  throw std::runtime_error("unknown verdict '" + name.substr(0, 40) + "'");
}

std::array<uint64_t, kVerdictCount> countsFrom(const json& j) {
  if (!j.is_object()) throw std::runtime_error("'counts' is not an object");
  std::array<uint64_t, kVerdictCount> c{};
  for (const auto& [name, n] : j.items()) c[int(verdictFromName(name))] = wholeValue(n, name);
  return c;
}

// A number, or "inf", "-inf", "nan"; null (how files before these words wrote an unbounded
// error) reads as infinity.
double numberFrom(const json& j) {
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
double numberFrom(const json& j, const char* key) {
  try {
    return numberFrom(field(j, key));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("'{}': {}", key, e.what()));
  }
}

std::vector<StepResult> seriesFrom(const json& j) {
  std::vector<StepResult> out;
  for (const json& s : array(j, "series"))  // max_deg came with the viewer's error
    out.push_back({numberFrom(s, "distance"), whole(s, "samples"), countsFrom(field(s, "counts")),
                   numberFrom(s, "max_bound_units"), numberFrom(s, "max_ulps"),
                   whole(s, "nan_or_inf"), s.contains("max_deg") ? numberFrom(s, "max_deg") : NAN});
  return out;
}

template <typename T>
T required(std::optional<T> v, const std::string& what) {
  if (!v) throw std::runtime_error("unknown " + what.substr(0, 60));
  return *v;
}

MipChain mipFrom(const json& m) {
  return {int(whole(m, "levels", 32)),
          int(whole(m, "base_level", 32)),
          int(whole(m, "max_level", 1000)),
          float(numberFrom(m, "min_lod")),
          float(numberFrom(m, "max_lod")),
          flag(m, "linear"),
          m.contains("lod_bias") ? float(numberFrom(m, "lod_bias")) : 0.0f,
          m.contains("bilinear") && flag(m, "bilinear")};
}

Status statusIn(const json& j) {
  return required(statusFromName(text(j, "status")), "status " + text(j, "status"));
}

CaseRecord caseFromImpl(const json& j) {
  CaseRecord c;
  c.driver = text(j, "driver");
  c.name = text(j, "name");
  c.what = text(j, "what", "");
  c.distanceUnit = text(j, "distance_unit", "");
  c.status = statusIn(j);
  c.reason = text(j, "reason", "");
  c.setup.kind = required(probeFromName(text(j, "probe")), "probe " + text(j, "probe"));
  c.setup.stage = required(stageFromName(text(j, "stage")), "stage " + text(j, "stage"));
  c.setup.method = required(methodFromName(text(j, "method")), "method " + text(j, "method"));
  c.setup.faceSize = int(whole(j, "face_size", 1u << 20));
  if (c.setup.faceSize < 1) throw std::runtime_error("'face_size' is 0");
  c.setup.seamless = flag(j, "seamless");
  if (j.contains("mip")) c.setup.mip = mipFrom(field(j, "mip"));  // the mip probe's
  if (j.contains("wrap")) c.setup.wrap = required(wrapFromName(text(j, "wrap")), "wrap mode");
  if (j.contains("upload"))
    c.setup.upload = required(uploadFromName(text(j, "upload")), "upload path");
  if (j.contains("format"))
    c.setup.format = required(formatFromName(text(j, "format")), "format " + text(j, "format"));
  if (j.contains("compare"))
    c.setup.compare =
        required(compareOpFromName(text(j, "compare")), "compare function " + text(j, "compare"));
  if (j.contains("cube_layers")) c.setup.cubeLayers = int(whole(j, "cube_layers", 2048));
  if (j.contains("array_layer")) c.setup.arrayLayer = float(numberFrom(j, "array_layer"));
  CaseResult& r = c.result;
  r.name = c.name;
  r.setup = c.setup;
  r.samples = whole(j, "samples");
  r.counts = countsFrom(field(j, "counts"));
  r.maxBoundUnits = numberFrom(j, "max_bound_units");
  r.maxUlps = numberFrom(j, "max_ulps");
  r.maxTexels = numberFrom(j, "max_texels");
  r.nondeterministic = j.contains("nondeterministic") ? whole(j, "nondeterministic") : 0;
  r.positionDependent = j.contains("position_dependent") ? whole(j, "position_dependent") : 0;
  if (j.contains("failures")) {
    const json& failures = field(j, "failures");
    if (!failures.is_object()) throw std::runtime_error("'failures' is not an object");
    for (const auto& [name, f] : failures.items()) {
      int k = 1;
      while (k < kFailureCount && failureName(Failure(k)) != name) ++k;
      if (k == kFailureCount)
        throw std::runtime_error("unknown failure kind '" + name.substr(0, 40) + "'");
      r.failures[k] = whole(f, "count");
      r.failureWorst[k] = numberFrom(f, "worst");
    }
  }
  fixedArray(field(j, "histograms"), "ulps", r.ulpHistogram);
  fixedArray(field(j, "histograms"), "bound_units", r.unitHistogram);
  const json& t = field(j, "timings");
  r.driver = {seconds(t, "upload_s"), seconds(t, "execute_s"), seconds(t, "readback_s"),
              t.contains("setup_s") ? seconds(t, "setup_s") : 0.0};  // setup_s: since set-up
  r.oracleSeconds = seconds(t, "oracle_s");
  r.harnessSeconds = seconds(t, "harness_s");
  r.wallSeconds = seconds(t, "wall_s");
  for (const json& w : array(j, "worst"))
    r.worst.push_back(
        {whole(w, "index"),
         {verdictFromName(text(w, "verdict")), numberFrom(w, "bound_units"), numberFrom(w, "ulps")},
         text(w, "detail")});
  r.series = seriesFrom(j);
  for (const json& n : array(j, "notes")) {
    if (!n.is_string()) throw std::runtime_error("'notes' holds a value that is not a string");
    r.notes.push_back(n.get<std::string>());
  }
  const std::string digest = text(j, "digest", "0");
  if (digest.empty() || digest.size() > 16 ||
      digest.find_first_not_of("0123456789abcdef") != std::string::npos)
    throw std::runtime_error("'digest' is not 1 to 16 lowercase hex digits");
  r.digest = std::stoull(digest, nullptr, 16);
  if (j.contains("alternatives"))
    for (const json& a : array(j, "alternatives"))
      r.alternatives.push_back(wholeValue(a, "alternatives"));
  if (j.contains("heat"))
    for (const json& h : array(j, "heat")) {
      if (!h.is_array() || h.size() != 5)
        throw std::runtime_error("a 'heat' entry is not [class, face, t bin, s bin, n]");
      const uint64_t cls = wholeValue(h[0], "heat class", 2),
                     face = wholeValue(h[1], "heat face", 5),
                     tb = wholeValue(h[2], "heat t bin", kHeatBins - 1),
                     sb = wholeValue(h[3], "heat s bin", kHeatBins - 1),
                     n = wholeValue(h[4], "heat count", UINT32_MAX);
      if (r.heat.cells.empty())
        r.heat.cells.assign(size_t(3) * kFaceCount * kHeatBins * kHeatBins, 0);
      r.heat.cells[((cls * kFaceCount + face) * kHeatBins + tb) * kHeatBins + sb] = uint32_t(n);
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
          {"sub_texel_precision_bits", d.subTexelPrecisionBits},
          {"mipmap_precision_bits", d.mipmapPrecisionBits}};
}
DriverIdentity identityFromJson(const nlohmann::json& d) {
  return {text(d, "name"),
          text(d, "api"),
          text(d, "device"),
          text(d, "driver_version"),
          int(whole(d, "sub_texel_precision_bits", 32)),
          d.contains("mipmap_precision_bits") ? int(whole(d, "mipmap_precision_bits", 32)) : 0};
}

// A method's order statistics in results.json: <q>_<series> for q in p50, p99, p999, max.
// Every file has p999 and max of ULPs and bound units (`first`: in the first version); p50 and
// p99 came with exact order statistics, the degrees with the viewer's error, and read as NaN
// where an older file lacks them.
struct StatsField {
  const char* series;
  OrderStats MethodResult::*stats;
  bool first;
};
constexpr StatsField kStatsFields[] = {{"ulps", &MethodResult::ulps, true},
                                       {"bound_units", &MethodResult::boundUnits, true},
                                       {"deg", &MethodResult::degrees, false}};
struct Quantile {
  const char* name;
  double OrderStats::*value;
  bool first;
};
constexpr Quantile kQuantiles[] = {{"p50", &OrderStats::p50, false},
                                   {"p99", &OrderStats::p99, false},
                                   {"p999", &OrderStats::p999, true},
                                   {"max", &OrderStats::max, true}};

nlohmann::json methodToJson(const MethodRecord& m) {
  const MethodResult& r = m.result;
  nlohmann::json j = {{"driver", m.driver},
                      {"status", statusName(m.status)},
                      {"note", m.note},
                      {"operation", r.operation},
                      {"probe", probeName(r.setup.kind)},
                      {"seamless", r.setup.seamless},
                      {"method", methodName(r.setup.method)},
                      {"stage", stageName(r.setup.stage)},
                      {"face_size", r.setup.faceSize},
                      {"format", formatName(r.setup.format)},
                      {"samples", r.samples},
                      {"driver_s", r.driverSeconds},
                      {"samples_per_s", r.samplesPerSecond},
                      {"texel_deg", number(r.texelDegrees)},
                      {"mismatch_rate", r.mismatchRate},
                      {"fails", r.fails},
                      {"quality_warnings", r.qualityWarnings}};
  for (const StatsField& f : kStatsFields)
    for (const Quantile& q : kQuantiles)
      j[fmt::format("{}_{}", q.name, f.series)] = number(r.*f.stats.*q.value);
  if (mipmapped(r.setup.kind)) j["mip"] = mipToJson(r.setup.mip);
  return j;
}

Status methodStatus(const MethodResult& m) {
  return m.fails ? Status::Fail : m.qualityWarnings ? Status::QualityWarning : Status::Pass;
}

MethodRecord methodFromJson(const nlohmann::json& m) {
  MethodRecord rec;
  rec.driver = text(m, "driver");
  MethodResult& r = rec.result;
  r.operation = text(m, "operation");
  r.setup.method = required(methodFromName(text(m, "method")), "method " + text(m, "method"));
  r.setup.stage = required(stageFromName(text(m, "stage")), "stage " + text(m, "stage"));
  r.setup.kind = r.operation == "lookup" ? ProbeKind::Lookup
                                         : required(probeFromName(r.operation), "operation");
  // probe, seamless, status and note came with the LINEAR methods; older files lack them.
  if (m.contains("probe"))
    r.setup.kind = required(probeFromName(text(m, "probe")), "probe " + text(m, "probe"));
  if (m.contains("seamless")) {
    if (!field(m, "seamless").is_boolean())
      throw std::runtime_error("'seamless' is not true or false");
    r.setup.seamless = field(m, "seamless").get<bool>();
  }
  if (m.contains("mip")) r.setup.mip = mipFrom(field(m, "mip"));
  r.samples = whole(m, "samples");
  r.driverSeconds = seconds(m, "driver_s");
  r.samplesPerSecond = numberFrom(m, "samples_per_s");
  for (const StatsField& f : kStatsFields)
    for (const Quantile& q : kQuantiles) {
      const std::string key = fmt::format("{}_{}", q.name, f.series);
      (r.*f.stats).*q.value =
          (f.first && q.first) || m.contains(key) ? numberFrom(m, key.c_str()) : NAN;
    }
  // The face size came with the parameterizations; older files lack it.
  r.setup.faceSize = m.contains("face_size") ? int(whole(m, "face_size", 1u << 20)) : 64;
  if (r.setup.faceSize < 1) throw std::runtime_error("'face_size' is 0");
  if (m.contains("format"))
    r.setup.format = required(formatFromName(text(m, "format")), "format " + text(m, "format"));
  r.texelDegrees = m.contains("texel_deg") ? numberFrom(m, "texel_deg") : NAN;
  r.mismatchRate = numberFrom(m, "mismatch_rate");
  r.fails = whole(m, "fails");
  r.qualityWarnings = whole(m, "quality_warnings");
  rec.status = m.contains("status") ? statusIn(m) : methodStatus(r);
  rec.note = m.contains("note") ? text(m, "note") : "";
  return rec;
}

// A scene's order statistics, as "<quantile>_<series>" fields.
constexpr std::pair<const char*, OrderStats SceneResult::*> kSceneStats[] = {
    {"deg", &SceneResult::degrees}, {"shading_deg", &SceneResult::shadingDegrees}};

nlohmann::json sceneToJson(const SceneRecord& rec) {
  const SceneResult& r = rec.result;
  const SceneSetup& s = r.setup;
  nlohmann::json j = {{"driver", rec.driver},
                      {"label", r.label},
                      {"object", objectName(s.object)},
                      {"level", s.level},
                      {"per_vertex", s.perVertex},
                      {"material", s.material},
                      {"seed_map", s.seedMap},
                      {"map_size", s.mapSize},
                      {"format", formatName(s.format)},
                      {"linear", s.linear},
                      {"width", s.view.width},
                      {"height", s.view.height},
                      {"fov_deg", s.view.fovYDegrees},
                      {"triangles", r.triangles},
                      {"drawn_triangles", r.drawnTriangles},
                      {"pixels", r.pixels},
                      {"counts", counts(r.counts)},
                      {"coverage_fails", r.coverageFails},
                      {"vector_fails", r.vectorFails},
                      {"lookup_fails", r.lookupFails},
                      {"worst_vector_units", number(r.worstVectorUnits)},
                      {"scored", r.scored},
                      {"texel_deg", number(r.texelDegrees)},
                      {"wrong_face_rate", r.wrongFaceRate},
                      {"tir_pixels", r.tirPixels},
                      {"nondeterministic", r.nondeterministic},
                      {"frame_s", r.frameSeconds},
                      {"setup_s", r.setupSeconds},
                      {"judge_s", r.judgeSeconds},
                      {"worst", r.worst},
                      {"status", statusName(r.status)},
                      {"reason", r.reason},
                      {"headline", r.headline()},
                      {"images", rec.images},
                      {"id", rec.id()},
                      {"note", rec.note},
                      {"sweep", sweepName(s.sweep)},
                      {"series", seriesToJson(r.series)}};
  for (const auto& [series, stats] : kSceneStats)
    for (const Quantile& q : kQuantiles)
      j[fmt::format("{}_{}", q.name, series)] = number(r.*stats.*q.value);
  if (r.colourScored > 0) {  // on a user's map only
    j["colour_scored"] = r.colourScored;
    j["colour_frame_s"] = r.colourFrameSeconds;
    for (const Quantile& q : kQuantiles)
      j[fmt::format("{}_colour_de", q.name)] = number(r.colourDeltaE.*q.value);
  }
  return j;
}

std::string SceneRecord::id() const {
  return testName(driver, "scene", result.label);
}

SceneRecord sceneFromJson(const nlohmann::json& j) {
  SceneRecord rec;
  rec.driver = text(j, "driver");
  rec.images = imagesPath(j);
  rec.note = text(j, "note", "");
  SceneResult& r = rec.result;
  SceneSetup& s = r.setup;
  s.object = required(objectFromName(text(j, "object")), "object " + text(j, "object"));
  s.level = int(whole(j, "level", kMaxSphereLevel));
  s.perVertex = flag(j, "per_vertex");
  s.material = text(j, "material");
  if (!shadingOf(s)) throw std::runtime_error("unknown material " + s.material.substr(0, 40));
  s.seedMap = flag(j, "seed_map");
  s.mapSize = int(positive(j, "map_size", 1u << 16));
  s.format = required(formatFromName(text(j, "format")), "format " + text(j, "format"));
  s.linear = flag(j, "linear");
  s.view.width = int(positive(j, "width", kTargetWidth));
  s.view.height = int(positive(j, "height", kTargetWidth));
  s.view.fovYDegrees = numberFrom(j, "fov_deg");
  r.label = text(j, "label");
  r.triangles = whole(j, "triangles");
  r.drawnTriangles = whole(j, "drawn_triangles");
  r.pixels = whole(j, "pixels");
  r.counts = countsFrom(field(j, "counts"));
  r.coverageFails = whole(j, "coverage_fails");
  r.vectorFails = whole(j, "vector_fails");
  r.lookupFails = whole(j, "lookup_fails");
  r.worstVectorUnits = numberFrom(j, "worst_vector_units");
  r.scored = whole(j, "scored");
  r.texelDegrees = numberFrom(j, "texel_deg");
  r.wrongFaceRate = numberFrom(j, "wrong_face_rate");
  r.tirPixels = whole(j, "tir_pixels");
  r.nondeterministic = whole(j, "nondeterministic");
  r.frameSeconds = seconds(j, "frame_s");
  r.setupSeconds = seconds(j, "setup_s");
  r.judgeSeconds = seconds(j, "judge_s");
  for (const json& w : array(j, "worst")) {
    if (!w.is_string()) throw std::runtime_error("'worst' holds a non-string");
    r.worst.push_back(w.get<std::string>());
  }
  r.status = statusIn(j);
  r.reason = text(j, "reason");
  s.sweep = required(sweepFromName(text(j, "sweep")), "sweep " + text(j, "sweep"));
  r.series = seriesFrom(j);
  for (const auto& [series, stats] : kSceneStats)
    for (const Quantile& q : kQuantiles)
      (r.*stats).*q.value = numberFrom(j, fmt::format("{}_{}", q.name, series).c_str());
  if (j.contains("colour_scored")) {
    r.colourScored = whole(j, "colour_scored");
    r.colourFrameSeconds = seconds(j, "colour_frame_s");
    for (const Quantile& q : kQuantiles)
      r.colourDeltaE.*q.value = numberFrom(j, fmt::format("{}_colour_de", q.name).c_str());
  }
  return rec;
}

RunResults fromJson(const nlohmann::json& j) {
  if (!j.is_object() || text(j, "schema", "") != "envmap-conform/results")
    throw std::runtime_error("not an envmap-conform results file");
  if (!j.contains("version") || !j.at("version").is_number_integer() ||
      j.at("version").get<int64_t>() != kSchemaVersion)
    throw std::runtime_error(fmt::format("results schema version {} (this build reads {})",
                                         j.value("version", nlohmann::json()).dump().substr(0, 20),
                                         kSchemaVersion));
  RunResults run;
  run.state = text(j, "state");
  if (run.state != "running" && run.state != "complete" && run.state != "interrupted")
    throw std::runtime_error("'state' is not running, complete or interrupted");
  run.suiteVersion = text(j, "suite_version", "");
  run.started = text(j, "started", "");
  run.finished = text(j, "finished", "");
  if (j.contains("options")) {
    run.options = field(j, "options");
    if (!run.options.is_object()) throw std::runtime_error("'options' is not an object");
  }
  for (const auto& d : array(j, "drivers")) run.drivers.push_back(identityFromJson(d));
  for (const auto& u : array(j, "unavailable"))
    run.unavailable.emplace_back(text(u, "name"), text(u, "reason"));
  const json& cases = array(j, "cases");
  for (size_t k = 0; k < cases.size(); ++k) try {
      run.cases.push_back(caseFromJson(cases[k]));
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("cases[{}]: {}", k, e.what()));
    }
  const json& methods = array(j, "methods");
  for (size_t k = 0; k < methods.size(); ++k) try {
      run.methods.push_back(methodFromJson(methods[k]));
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("methods[{}]: {}", k, e.what()));
    }
  if (j.contains("scenes")) {  // the scenes came after version 1's first files
    const json& scenes = array(j, "scenes");
    for (size_t k = 0; k < scenes.size(); ++k) try {
        run.scenes.push_back(sceneFromJson(scenes[k]));
      } catch (const std::exception& e) {
        throw std::runtime_error(fmt::format("scenes[{}]: {}", k, e.what()));
      }
  }
  if (j.contains("comparisons")) {
    run.comparisons = field(j, "comparisons");
    if (!run.comparisons.is_array()) throw std::runtime_error("'comparisons' is not an array");
    for (const json& c : run.comparisons) {  // compare.hpp's toJson
      text(c, "baseline"), text(c, "driver"), text(c, "baseline_version"), text(c, "run_version");
      if (!field(c, "counts").is_object())
        throw std::runtime_error("comparisons: 'counts' is not an object");
      for (const auto& [kind, n] : field(c, "counts").items()) wholeValue(n, kind);
      for (const json& ch : array(c, "cases")) text(ch, "id"), text(ch, "kind"), text(ch, "detail");
    }
  }
  return run;
}

RunResults readResults(const std::filesystem::path& path) {
  if (std::filesystem::is_directory(path))
    throw std::runtime_error(fmt::format("{}: is a directory, not a results file", path.string()));
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open", path.string()));
  try {
    return fromJson(nlohmann::json::parse(in));
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: {}", path.string(), e.what()));
  }
}

void writeAtomically(const std::filesystem::path& path, const std::string& text) {
  const std::string tmp = path.string() + ".tmp";
  // Nothing half-written stays behind: the temporary goes, and the error says why (the OS's
  // reason: no space left, read-only file system, permission denied).
  auto fail = [&](const char* what, int err, bool remove) {
    if (remove) ::unlink(tmp.c_str());
    throw DiskError(
        fmt::format("{}: cannot {}: {}", remove ? tmp : path.string(), what, std::strerror(err)));
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("create", errno, false);
  for (size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      fail("write", err, true);
    }
    done += size_t(n);
  }
  if (::close(fd) != 0) fail("write", errno, true);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("rename its temporary", errno, true);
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
