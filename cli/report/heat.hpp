// Heat maps: where on the cube a case's notable samples fall (judge.hpp's FaceHeat), as a PNG
// written with OpenImageIO, the six faces unfolded as a cross:
//          +Y
//     -X   +Z   +X   -Z
//          -Y
// each face with s to the right and t down, as Table 8.19 lays it out.
#pragma once

#include <filesystem>

#include "judge.hpp"

namespace envmap::report {

// Blue: another texel than the reference (allowed); orange: outside the strict tier; red:
// outside the spec tier; brighter where more samples fall. False when nothing to draw.
bool writeHeatMap(const std::filesystem::path& png, const FaceHeat& heat);

// An image file OpenImageIO reads (the scenes' PPM frames) written again as PNG.
void convertToPng(const std::filesystem::path& from, const std::filesystem::path& png);

}  // namespace envmap::report
