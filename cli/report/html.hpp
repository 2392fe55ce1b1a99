// The human report: a self-contained folder with report.html, charts/*.svg (PLplot),
// heat/*.png (OpenImageIO) and cases/*.txt (each notable case's evidence: inputs, what came
// back, what was allowed).
#pragma once

#include <filesystem>

#include "results.hpp"

namespace envmap::report {

void writeReport(const std::filesystem::path& dir, const RunResults& run);

}  // namespace envmap::report
