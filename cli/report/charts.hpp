// Charts for the report, drawn by PLplot into SVG files.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "results.hpp"

namespace envmap::report {

// Speed against accuracy for one operation: a point per (method, driver, stage), throughput on
// x, error on y (log scales; p99.9 ULPs for vectors, texel mismatch rate for lookups), the
// Pareto front (no other point both faster and more accurate) joined by a line.
void speedAccuracyChart(const std::filesystem::path& svg, const std::string& operation,
                        const std::vector<const MethodRecord*>& methods);

// Stability of one sweep: the worst bound units per step against the distance to the failure
// point, a line per (driver, stage), failing steps marked, 1 bound unit drawn across.
void stabilityChart(const std::filesystem::path& svg, const std::string& caseName,
                    const std::string& distanceUnit, const std::vector<const CaseRecord*>& runs);

}  // namespace envmap::report
