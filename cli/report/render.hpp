// Rendering report.html from a written results.json, by running envmap-conform-report (the
// program beside this one; see render_main.cpp).
#pragma once

#include <filesystem>

namespace envmap::report {

// Throws std::runtime_error when the renderer is missing or fails.
void renderReport(const std::filesystem::path& resultsJson, const std::filesystem::path& outDir);

}  // namespace envmap::report
