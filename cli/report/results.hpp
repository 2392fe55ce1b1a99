// A run's results: what `envmap-conform run` writes as results.json (stable, versioned schema)
// and renders as junit.xml and report.html. Each record's fields are listed once, in
// results.cpp, for both writing and reading (json_io.hpp).
//
// results.json, schema "envmap-conform/results", version 1:
//   { "schema", "version", "suite_version": the suite's own (--version),
//     "state": "running" | "complete" | "interrupted",
//     "started", "finished", "options": {...},
//     "drivers": [{"name", "api", "device", "driver_version", "sub_texel_precision_bits",
//                  "mipmap_precision_bits" (0 where the API reports none)}],
//     "unavailable": [{"name", "reason"}],
//     "cases": [{"id", "driver", "name", "what", "probe", "stage", "method", "face_size",
//                "seamless", "status": a status's name (status.hpp), "reason", "samples",
//                "counts": {verdict: n}, "max_bound_units", "max_ulps", "max_texels",
//                "nondeterministic", "position_dependent", "headline": one line on how it fails,
//                "wrap": the cube sampler's wrap mode where not "clamp-to-edge",
//                "format": the cube's texel format where not "rgba32f",
//                "compare": the compare probes' compare function ("less-or-equal" ...),
//                "mip": the mip probe's chain {"levels", "base_level", "max_level", "min_lod",
//                       "max_lod", "linear", "lod_bias" where the sampler has one,
//                       "bilinear" where it filters LINEAR within levels} (mip cases and
//                       methods only),
//                "failures": {a failure class's name (judge.cpp's failureName: "wrong-face" ..
//                             "wrong-compare"): {"count", "worst"}},
//                "histograms": {"ulps": [...], "bound_units": [...]},
//                "timings": {"driver_s", "upload_s", "execute_s", "readback_s", "oracle_s",
//                            "harness_s", "wall_s"},
//                "worst": [{"index", "verdict", "bound_units", "ulps", "detail"}],
//                "distance_unit", "series": [{"distance", "samples", "counts", "max_bound_units",
//                                              "max_ulps", "nan_or_inf"}],
//                "notes": [...], "digest": hex of the readback bits, "alternatives": [sample
//                indices that took another allowed texel or TIR branch], "heat": [[class, face,
//                t bin, s bin, n], ...]}],
//     "methods": [{"driver", "operation", "method", "stage", "samples", "driver_s",
//                  "samples_per_s", "p50_ulps", "p99_ulps", "p999_ulps", "max_ulps",
//                  "p50_bound_units", "p99_bound_units", "p999_bound_units",
//                  "max_bound_units": exact order statistics (nearest rank) over the defined
//                  samples, "mismatch_rate", "fails", "quality_warnings"}],
//     "scenes": [{"driver", "label", "object", "level", "per_vertex", "material", "seed_map",
//                 "map_size", "format", "linear", "mipmapped" (a full chain, trilinear),
//                 "width", "height", "fov_deg", "sweep", "triangles", "drawn_triangles",
//                 "pixels", "counts", "coverage_fails", "vector_fails", "lookup_fails",
//                 "lookup_failures" (where any: by kind, as a case's "failures"),
//                 "free_levels" (a chain's pixels whose level is not judged),
//                 "worst_vector_units", "scored", "texel_deg",
//                 "p50_deg" .. "max_deg" (the viewer's error), "p50_shading_deg" ..
//                 "max_shading_deg", "wrong_face_rate", "tir_pixels", "nondeterministic",
//                 "frame_s", "setup_s", "judge_s", "worst", "status", "reason", "headline",
//                 "images": the frames' path stem under the output folder, "series";
//                 on a user's map (scene --map) also "colour_scored", "colour_frame_s",
//                 "p50_colour_de" .. "max_colour_de": CIEDE2000, colour.hpp}]
//                 (scenes.hpp; absent in files written before the scene)
//     "comparisons": [{"baseline", "driver", "baseline_version", "run_version", "counts",
//                      "cases": [{"id", "kind", "detail"}]}] }   (compare.hpp)
//   Every floating-point field is a JSON number, or one of the strings "inf", "-inf", "nan"
//   where the value is not finite (an unbounded error, a NaN result); readers also take null
//   as "inf".
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "envmap/driver.hpp"
#include "judge.hpp"
#include "methods.hpp"
#include "scenes.hpp"
#include "status.hpp"

namespace envmap::report {

constexpr int kSchemaVersion = 1;

// A test's full name: "<driver>.<name>.<last>" with every / as . (what expectations, junit,
// results.csv and --filter use).
std::string testName(const std::string& driver, const std::string& name, std::string_view last);

struct CaseRecord {
  std::string driver, name, what, distanceUnit;
  ProbeSetup setup;
  // pass, quality-warning, fail, skipped, not-run; nondeterministic, position-dependent (bits
  // changed when the case ran again, or ran again in reverse order); crash, timeout (the
  // driver's process died or hung); expected-fail, unexpected-pass, flake (expectations.hpp)
  Status status = Status::NotRun;
  std::string reason;  // why skipped or not run
  CaseResult result;
  std::string id() const;  // "vulkan.lavapipe.lookup.face-edges.fragment": unique, a file name
};

struct MethodRecord {
  std::string driver;
  MethodResult result;
  // pass, quality-warning or fail by its samples, then as the driver's expectations take it
  // (expected-fail, unexpected-pass), like a case's.
  Status status = Status::Pass;
  std::string note;          // what the expectations said, if anything
  std::string name() const;  // "methods/lookup/linear": as --filter takes it
  std::string id() const;    // "vulkan.lavapipe.methods.lookup.linear.compute"
};

struct SceneRecord {
  std::string driver;
  SceneResult result;
  // Where its images are, relative to the output folder: <images>-frame.ppm, -oracle.ppm and
  // -heat.ppm (the report shows them as PNG); empty when none were kept.
  std::string images;
  std::string note;  // what the driver's expectations said of it, if anything
  // "vulkan.swiftshader.scene.<label>": the test name its expectations use.
  std::string id() const;
};

// The suite's version (--version), written into every results.json.
constexpr const char* kSuiteVersion = ENVMAP_VERSION;

struct RunResults {
  std::string suiteVersion = kSuiteVersion;  // the suite that wrote it; empty in older files
  std::string state = "running", started, finished;
  nlohmann::json options = nlohmann::json::object();
  std::vector<DriverIdentity> drivers;
  std::vector<std::pair<std::string, std::string>> unavailable;  // driver name, reason
  std::vector<CaseRecord> cases;
  std::vector<MethodRecord> methods;
  std::vector<SceneRecord> scenes;
  nlohmann::json comparisons = nlohmann::json::array();  // compare.hpp, one per baseline
};

// pass (no fail, no quality warning), quality-warning, fail, nondeterministic or
// position-dependent, from a judged result.
Status statusOf(const CaseResult& r);

// A method's status by its samples, before the expectations: fail, quality-warning or pass.
Status methodStatus(const MethodResult& m);

nlohmann::json toJson(const RunResults& run);
nlohmann::json caseToJson(const CaseRecord& c);
CaseRecord caseFromJson(const nlohmann::json& j);
nlohmann::json methodToJson(const MethodRecord& m);
MethodRecord methodFromJson(const nlohmann::json& j);
nlohmann::json sceneToJson(const SceneRecord& s);
SceneRecord sceneFromJson(const nlohmann::json& j);
nlohmann::json identityToJson(const DriverIdentity& d);
DriverIdentity identityFromJson(const nlohmann::json& j);
// The inverse of toJson (for compare and merge); throws std::runtime_error naming what is wrong.
RunResults fromJson(const nlohmann::json& j);
RunResults readResults(const std::filesystem::path& path);

// A file the suite writes could not be written: the path and the OS's reason.
struct DiskError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Writes `text` to a temporary file beside `path`, then renames it over `path`: a reader sees
// the old file or the new one, never half of one.
void writeAtomically(const std::filesystem::path& path, const std::string& text);

std::string nowIso8601();

}  // namespace envmap::report
