// Charts for the report, drawn by PLplot into SVG files.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "results.hpp"

namespace envmap::report {

// The error a method is charted by: its p99.9 viewer error in degrees (results without it:
// p99.9 ULPs).
double chartedError(const MethodResult& m);

// The Pareto front of one operation's points, per driver (a choice among the ways of writing
// it, not a race between drivers): indices, driver by driver, each fastest first, of the points
// no other point of the same driver beats on both throughput and chartedError (ties: the first
// listed stays).
std::vector<size_t> paretoFront(const std::vector<const MethodRecord*>& methods);

// Speed against accuracy for one operation: a point per (method, driver, stage), throughput on
// x, the viewer's error on y (log scales fitted to the data, exact results on a row of their
// own; p99.9, with a bar up to the maximum), each driver's front dashed and its points numbered
// as the report's table numbers them, the numbers kept off the markers and each other.
void speedAccuracyChart(const std::filesystem::path& svg, const std::string& operation,
                        const std::vector<const MethodRecord*>& methods);

// Stability of one sweep: the worst bound units per step against the distance to the failure
// point, a line per (driver, stage), identical lines drawn once and named together, failing
// steps marked, 1 bound unit drawn across.
void stabilityChart(const std::filesystem::path& svg, const std::string& caseName,
                    const std::string& distanceUnit, const std::vector<const CaseRecord*>& runs);

// The viewer's error of one sweep: the worst degrees per step against the distance, the budget
// (one texel of the map) drawn across.
void viewerChart(const std::filesystem::path& svg, const std::string& caseName,
                 const std::string& distanceUnit, const std::vector<const CaseRecord*>& runs,
                 double budgetDegrees);

// The seed's scene, one material: a point per candidate setup and driver, frame time on x, the
// budget's error on y (log scales), each driver's Pareto front joined, the budget drawn across
// and the cheapest setup meeting it ringed.
void sceneChart(const std::filesystem::path& svg, const std::string& material,
                const std::vector<const SceneRecord*>& scenes, const SceneBudget& budget);

}  // namespace envmap::report
