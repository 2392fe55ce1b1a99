// Baselines (goldens) and comparisons: what changed when a driver was rebuilt.
//
// A baseline, schema "envmap-conform/baseline" version 1, one case per line so that diffs read
// as changes: the driver identity, the run options (samples, seed, filters, stages), and per
// case its id, parameters, status, verdict counts, the digest of its raw readback bits and
// the samples where the driver took an allowed alternative (another texel, the other side of
// total internal reflection), so a change within tolerance is still visible.
//
// Comparing a run with a baseline classifies each of the baseline driver's cases:
//   unchanged   same status, counts, digest and alternatives
//   changed     the bits moved within tolerance: which counts, alternatives, digest
//   fixed       failed in the baseline, passes now
//   regressed   passed in the baseline, fails now
//   new         in the run, not in the baseline;  missing: in the baseline, not run now
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "results.hpp"

namespace envmap::report {

constexpr int kBaselineVersion = 1;

// The baseline of `driver`'s cases in `run` (methods are timings, not baselines).
std::string baselineText(const RunResults& run, const std::string& driver);

struct CaseChange {
  std::string id, kind, detail;
};

struct Comparison {
  std::string baseline;                     // the file compared against
  std::string driver;                       // the baseline's driver
  std::string baselineVersion, runVersion;  // the two driver versions (stated when they differ)
  std::vector<CaseChange> cases;
  size_t count(const std::string& kind) const;
  bool regressed() const { return count("regressed") > 0; }
  std::string summary() const;  // one line per kind, then the changes
};

// `baseline` as read from its file; throws std::runtime_error naming what is wrong.
Comparison compareWithBaseline(const nlohmann::json& baseline, const std::string& file,
                               const RunResults& run);

nlohmann::json toJson(const Comparison& c);

}  // namespace envmap::report
