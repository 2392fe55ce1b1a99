// Rendering report.html from a written results.json, by running envmap-conform-report (the
// program beside this one; see render_main.cpp).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "results.hpp"

namespace envmap::report {

// Seconds the renderer may take before it is killed.
constexpr int kRenderTimeoutSeconds = 120;

// Renders the report; on failure (renderer missing, failed, killed, or past the time limit) the
// reason in one line. Never throws for the renderer's own failures: the caller keeps its
// results.json and junit.xml and says the report is missing.
std::optional<std::string> renderReport(const std::filesystem::path& resultsJson,
                                        const std::filesystem::path& outDir,
                                        int timeoutSeconds = kRenderTimeoutSeconds);

// Every output of a run, the one writer the commands share: results.json, junit.xml,
// results.csv and failures.csv (deqp-runner's formats, outcome.hpp), then report.html. The
// report's failure comes back as renderReport's does (and is printed to stderr); a file that
// cannot be written throws DiskError.
std::optional<std::string> writeRunOutputs(const std::filesystem::path& dir, const RunResults& run);

}  // namespace envmap::report
