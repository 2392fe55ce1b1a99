#include "results.hpp"

#include <fstream>

#include <fmt/format.h>

#include "json_io.hpp"

namespace envmap::report {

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

std::string SceneRecord::id() const {
  return testName(driver, "scene", result.label);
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

Status methodStatus(const MethodResult& m) {
  return m.fails ? Status::Fail : m.qualityWarnings ? Status::QualityWarning : Status::Pass;
}

namespace {

// The field lists of results.json's records (results.hpp has the schema), each a function over
// a JsonWriter or a JsonReader (json_io.hpp): what a record writes is what it reads back.

// A sweep's step (StepResult).
template <typename IO>
void stepFields(IO& io, StepResult& s) {
  io("distance", s.distance);
  io("samples", s.samples);
  io("counts", s.counts);
  io("max_bound_units", s.maxBoundUnits);
  io("max_ulps", s.maxUlps);
  io("nan_or_inf", s.nanOrInf);
  io.optional("max_deg", s.maxDegrees, NAN);  // came with the viewer's error
}
template <typename IO>
void seriesField(IO& io, std::vector<StepResult>& series) {
  io.list("series", series, [](auto& e, StepResult& s) { stepFields(e, s); });
}

// The mip probe's chain and level filter (probe.hpp's MipChain).
template <typename IO>
void mipFields(IO& io, MipChain& m) {
  io.whole("levels", m.levels, 32);
  io.whole("base_level", m.base, 32);
  io.whole("max_level", m.max, 1000);
  io("min_lod", m.minLod);
  io("max_lod", m.maxLod);
  io("linear", m.linear);
  if (io.present(m.bias != 0.0f, "lod_bias")) io("lod_bias", m.bias);  // where a sampler has one
  if (io.present(m.bilinear, "bilinear")) io("bilinear", m.bilinear);  // where levels filter LINEAR
}
template <typename IO>
void mipField(IO& io, const ProbeSetup& setup, MipChain& m) {
  if (io.present(mipmapped(setup.kind), "mip"))  // mip cases and methods only
    io.object("mip", [&](auto& o) { mipFields(o, m); });
}

template <typename IO>
void worstFields(IO& io, WorstSample& w) {
  io("index", w.index);
  io.name("verdict", w.verdict.verdict, verdictName, verdictFromName, "verdict");
  io("bound_units", w.verdict.boundUnits);
  io("ulps", w.verdict.ulps);
  io("detail", w.detail);
}

uint64_t digestFrom(const json& v) {
  const std::string digest = textValue(v, "digest");
  if (digest.empty() || digest.size() > 16 ||
      digest.find_first_not_of("0123456789abcdef") != std::string::npos)
    throw std::runtime_error("'digest' is not 1 to 16 lowercase hex digits");
  return std::stoull(digest, nullptr, 16);
}

template <typename IO>
void caseFields(IO& io, CaseRecord& c) {
  ProbeSetup& p = c.setup;
  CaseResult& r = c.result;
  io.derived("id", [&] { return c.id(); });
  io("driver", c.driver);
  io("name", c.name);
  io.optional("what", c.what, "");
  io.optional("distance_unit", c.distanceUnit, "");
  io.name("status", c.status, statusName, statusFromName, "status");
  io.optional("reason", c.reason, "");
  io.name("probe", p.kind, probeName, probeFromName, "probe");
  io.name("stage", p.stage, stageName, stageFromName, "stage");
  io.name("method", p.method, methodName, methodFromName, "method");
  io.custom(  // the size of the cube the probe uploads
      "face_size", [&] { return json(cubeSize(p.kind, p.faceSize)); },
      [&](const json& v) { p.faceSize = int(sizeValue(v, "face_size", 1u << 20)); });
  io("seamless", p.seamless);
  mipField(io, p, p.mip);
  // The sampler's and the cube's settings, where not the default.
  if (io.present(p.wrap != Wrap::ClampToEdge, "wrap"))
    io.name("wrap", p.wrap, wrapName, wrapFromName, "wrap mode");
  if (io.present(p.upload != Upload::Storage, "upload"))
    io.name("upload", p.upload, uploadName, uploadFromName, "upload path");
  if (io.present(p.format != TexelFormat::Rgba32f, "format"))
    io.name("format", p.format, formatName, formatFromName, "format");
  if (io.present(compares(p.kind), "compare"))  // the compare probes' function
    io.name("compare", p.compare, compareOpName, compareOpFromName, "compare function");
  if (io.present(p.cubeLayers > 0, "cube_layers"))  // a cube map array's
    io.whole("cube_layers", p.cubeLayers, 2048);
  if (io.present(p.cubeLayers > 0 && (compares(p.kind) || mipmapped(p.kind)), "array_layer"))
    io("array_layer", p.arrayLayer);  // the case's layer coordinate
  io("samples", r.samples);
  io("counts", r.counts);
  io("max_bound_units", r.maxBoundUnits);
  io("max_ulps", r.maxUlps);
  io("max_texels", r.maxTexels);
  io.optional("nondeterministic", r.nondeterministic, uint64_t(0));
  io.optional("position_dependent", r.positionDependent, uint64_t(0));
  io.derived("headline", [&] { return r.samples ? r.headline() : std::string(); });
  if (io.present(true, "failures"))
    io.custom(
        "failures", [&] { return failuresToJson(r.failures, r.failureWorst); },
        [&](const json& v) { failuresFrom(v, "failures", r.failures, r.failureWorst); });
  io.object("histograms", [&](auto& h) {
    h.histogram("ulps", r.ulpHistogram);
    h.histogram("bound_units", r.unitHistogram);
  });
  io.object("timings", [&](auto& t) {
    t.derived("driver_s", [&] { return r.driver.total(); });
    t.seconds("upload_s", r.driver.upload);
    t.seconds("execute_s", r.driver.execute);
    t.seconds("readback_s", r.driver.readback);
    if (t.present(true, "setup_s")) t.seconds("setup_s", r.driver.setup);  // came with set-up
    t.seconds("oracle_s", r.oracleSeconds);
    t.seconds("harness_s", r.harnessSeconds);
    t.seconds("wall_s", r.wallSeconds);
  });
  io.list("worst", r.worst, [](auto& e, WorstSample& w) { worstFields(e, w); });
  seriesField(io, r.series);
  io("notes", r.notes);
  if (io.present(true, "digest"))
    io.custom(
        "digest", [&] { return json(fmt::format("{:016x}", r.digest)); },
        [&](const json& v) { r.digest = digestFrom(v); });
  if (io.present(true, "alternatives")) io("alternatives", r.alternatives);
  if (io.present(true, "heat"))
    io.custom(
        "heat", [&] { return heatToJson(r.heat); },
        [&](const json& v) { heatFromJson(v, r.heat); });
}

template <typename IO>
void identityFields(IO& io, DriverIdentity& d) {
  io("name", d.name);
  io("api", d.api);
  io("device", d.device);
  io("driver_version", d.driverVersion);
  io.whole("sub_texel_precision_bits", d.subTexelPrecisionBits, 32);
  if (io.present(true, "mipmap_precision_bits"))  // 0 in files before it
    io.whole("mipmap_precision_bits", d.mipmapPrecisionBits, 32);
}

// Order statistics in results.json: <q>_<series> for q in p50, p99, p999, max. Every method
// has p999 and max of ULPs and bound units (`first`: in the first version); p50 and p99 came
// with exact order statistics, the degrees with the viewer's error, and read as NaN where an
// older file lacks them. A scene has them all.
enum class Required { All, FirstVersion, None };
struct Quantile {
  const char* name;
  double OrderStats::*value;
  bool first;
};
constexpr Quantile kQuantiles[] = {{"p50", &OrderStats::p50, false},
                                   {"p99", &OrderStats::p99, false},
                                   {"p999", &OrderStats::p999, true},
                                   {"max", &OrderStats::max, true}};
template <typename IO>
void quantileFields(IO& io, const char* series, OrderStats& stats, Required required) {
  for (const Quantile& q : kQuantiles) {
    const std::string key = fmt::format("{}_{}", q.name, series);
    if (required == Required::All || (required == Required::FirstVersion && q.first))
      io(key, stats.*q.value);
    else
      io.optional(key, stats.*q.value, NAN);
  }
}

template <typename IO>
void methodFields(IO& io, MethodRecord& rec) {
  MethodResult& r = rec.result;
  ProbeSetup& p = r.setup;
  io("driver", rec.driver);
  io("operation", r.operation);
  io.name("method", p.method, methodName, methodFromName, "method");
  io.name("stage", p.stage, stageName, stageFromName, "stage");
  // probe, seamless, status and note came with the LINEAR methods; older files lack them.
  if (io.present(true, "probe"))
    io.name("probe", p.kind, probeName, probeFromName, "probe");
  else
    p.kind = r.operation == "lookup" ? ProbeKind::Lookup
                                     : named(probeFromName(r.operation), "operation", r.operation);
  if (io.present(true, "seamless")) io("seamless", p.seamless);
  mipField(io, p, p.mip);
  // The face size came with the parameterizations; older files lack it.
  if (io.present(true, "face_size"))
    io.size("face_size", p.faceSize, 1u << 20);
  else
    p.faceSize = 64;
  if (io.present(true, "format")) io.name("format", p.format, formatName, formatFromName, "format");
  io("samples", r.samples);
  io.seconds("driver_s", r.driverSeconds);
  io("samples_per_s", r.samplesPerSecond);
  quantileFields(io, "ulps", r.ulps, Required::FirstVersion);
  quantileFields(io, "bound_units", r.boundUnits, Required::FirstVersion);
  quantileFields(io, "deg", r.degrees, Required::None);
  io.optional("texel_deg", r.texelDegrees, NAN);
  io("mismatch_rate", r.mismatchRate);
  io("fails", r.fails);
  io("quality_warnings", r.qualityWarnings);
  if (io.present(true, "status"))
    io.name("status", rec.status, statusName, statusFromName, "status");
  else
    rec.status = methodStatus(r);
  io.optional("note", rec.note, "");
}

// Where a scene's images are, relative to the results folder and inside it: the renderer
// writes PNGs beside them, so an absolute path or a ".." would write outside the folder.
std::string imagesPath(const json& v) {
  const std::string images = textValue(v, "images");
  const std::filesystem::path p(images);
  bool inside = !p.is_absolute() && !p.has_root_name();
  for (const std::filesystem::path& part : p) inside = inside && part != ".." && part != ".";
  if (!inside)
    throw std::runtime_error(fmt::format("'images' is '{}', not a path inside the results folder",
                                         images.substr(0, 40)));
  return images;
}

template <typename IO>
void sceneFields(IO& io, SceneRecord& rec) {
  SceneResult& r = rec.result;
  SceneSetup& s = r.setup;
  io.derived("id", [&] { return rec.id(); });
  io("driver", rec.driver);
  io.custom(
      "images", [&] { return json(rec.images); },
      [&](const json& v) { rec.images = imagesPath(v); });
  io.optional("note", rec.note, "");
  io.name("object", s.object, objectName, objectFromName, "object");
  io.whole("level", s.level, kMaxSphereLevel);
  io("per_vertex", s.perVertex);
  io.custom(
      "material", [&] { return json(s.material); },
      [&](const json& v) {
        s.material = textValue(v, "material");
        if (!shadingOf(s)) throw std::runtime_error("unknown material " + s.material.substr(0, 40));
      });
  io("seed_map", s.seedMap);
  io.size("map_size", s.mapSize, 1u << 16);
  io.name("format", s.format, formatName, formatFromName, "format");
  io("linear", s.linear);
  io.optional("mipmapped", s.mipmapped, false);
  io.size("width", s.view.width, kTargetWidth);
  io.size("height", s.view.height, kTargetWidth);
  io("fov_deg", s.view.fovYDegrees);
  io.name("sweep", s.sweep, sweepName, sweepFromName, "sweep");
  io("label", r.label);
  io("triangles", r.triangles);
  io("drawn_triangles", r.drawnTriangles);
  io("pixels", r.pixels);
  io("counts", r.counts);
  io("coverage_fails", r.coverageFails);
  io("vector_fails", r.vectorFails);
  io("lookup_fails", r.lookupFails);
  if (io.present(r.lookupFails > 0, "lookup_failures"))  // by kind, where any failed
    io.custom(
        "lookup_failures", [&] { return failuresToJson(r.lookupFailures, r.lookupFailureWorst); },
        [&](const json& v) {
          failuresFrom(v, "lookup_failures", r.lookupFailures, r.lookupFailureWorst);
        });
  io.optional("free_levels", r.freeLevels, uint64_t(0));
  io("worst_vector_units", r.worstVectorUnits);
  io("scored", r.scored);
  io("texel_deg", r.texelDegrees);
  io("wrong_face_rate", r.wrongFaceRate);
  io("tir_pixels", r.tirPixels);
  io("nondeterministic", r.nondeterministic);
  io.seconds("frame_s", r.frameSeconds);
  io.seconds("setup_s", r.setupSeconds);
  io.seconds("judge_s", r.judgeSeconds);
  io("worst", r.worst);
  io.name("status", r.status, statusName, statusFromName, "status");
  io("reason", r.reason);
  io.derived("headline", [&] { return r.headline(); });
  seriesField(io, r.series);
  quantileFields(io, "deg", r.degrees, Required::All);
  quantileFields(io, "shading_deg", r.shadingDegrees, Required::All);
  if (io.present(r.colourScored > 0, "colour_scored")) {  // on a user's map only
    io("colour_scored", r.colourScored);
    io.seconds("colour_frame_s", r.colourFrameSeconds);
    quantileFields(io, "colour_de", r.colourDeltaE, Required::All);
  }
}

// A record's fields written, or read with the record's index in the error.
template <typename R, typename F>
json write(const R& rec, F fields) {
  JsonWriter w;
  fields(w, const_cast<R&>(rec));  // the writer only reads the record
  return std::move(w.j);
}
template <typename R, typename F>
R read(const json& j, F fields) {
  R rec{};
  JsonReader r(j);
  fields(r, rec);
  return rec;
}
template <typename R>
void readList(const json& j, const char* key, std::vector<R>& out, R (*from)(const json&)) {
  const json& list = array(j, key);
  for (size_t k = 0; k < list.size(); ++k) try {
      out.push_back(from(list[k]));
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("{}[{}]: {}", key, k, e.what()));
    }
}

constexpr auto kCase = [](auto& io, CaseRecord& c) { caseFields(io, c); };
constexpr auto kMethod = [](auto& io, MethodRecord& m) { methodFields(io, m); };
constexpr auto kScene = [](auto& io, SceneRecord& s) { sceneFields(io, s); };
constexpr auto kIdentity = [](auto& io, DriverIdentity& d) { identityFields(io, d); };

}  // namespace

json caseToJson(const CaseRecord& c) {
  return write(c, kCase);
}
CaseRecord caseFromJson(const json& j) {
  CaseRecord c = read<CaseRecord>(j, kCase);
  c.result.name = c.name;
  c.result.setup = c.setup;
  return c;
}
json methodToJson(const MethodRecord& m) {
  return write(m, kMethod);
}
MethodRecord methodFromJson(const json& j) {
  return read<MethodRecord>(j, kMethod);
}
json sceneToJson(const SceneRecord& s) {
  return write(s, kScene);
}
SceneRecord sceneFromJson(const json& j) {
  return read<SceneRecord>(j, kScene);
}
json identityToJson(const DriverIdentity& d) {
  return write(d, kIdentity);
}
DriverIdentity identityFromJson(const json& j) {
  return read<DriverIdentity>(j, kIdentity);
}

json toJson(const RunResults& run) {
  json j = {{"schema", "envmap-conform/results"},
            {"version", kSchemaVersion},
            {"suite_version", run.suiteVersion},
            {"state", run.state},
            {"started", run.started},
            {"finished", run.finished},
            {"options", run.options}};
  j["drivers"] = json::array();
  for (const DriverIdentity& d : run.drivers) j["drivers"].push_back(identityToJson(d));
  j["unavailable"] = json::array();
  for (const auto& [name, reason] : run.unavailable)
    j["unavailable"].push_back({{"name", name}, {"reason", reason}});
  j["cases"] = json::array();
  for (const CaseRecord& c : run.cases) j["cases"].push_back(caseToJson(c));
  j["methods"] = json::array();
  for (const MethodRecord& m : run.methods) j["methods"].push_back(methodToJson(m));
  j["scenes"] = json::array();
  for (const SceneRecord& s : run.scenes) j["scenes"].push_back(sceneToJson(s));
  j["comparisons"] = run.comparisons;
  return j;
}

RunResults fromJson(const json& j) {
  if (!j.is_object() || text(j, "schema", "") != "envmap-conform/results")
    throw std::runtime_error("not an envmap-conform results file");
  if (!j.contains("version") || !j.at("version").is_number_integer() ||
      j.at("version").get<int64_t>() != kSchemaVersion)
    throw std::runtime_error(fmt::format("results schema version {} (this build reads {})",
                                         j.value("version", json()).dump().substr(0, 20),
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
  readList(j, "cases", run.cases, caseFromJson);
  readList(j, "methods", run.methods, methodFromJson);
  if (j.contains("scenes")) readList(j, "scenes", run.scenes, sceneFromJson);  // after version 1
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

}  // namespace envmap::report
