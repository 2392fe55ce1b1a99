// Maps the suite paints itself, so that the default run and the tests need no downloads: the
// orientation map (map_check.hpp), an analytic sky and a studio with sharp windows, each a
// colour (linear, high dynamic range) for every direction.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "map_file.hpp"

namespace envmap {

//   orientation  (d/|d| + 1) / 2: every texel tells the direction it was painted for
//   sky          a clear sky: blue from the horizon (0.55, 0.7, 0.9) to the zenith (0.1, 0.25,
//                0.65), a sun of 0.27 degrees' radius (the real sun's) and radiance 2000 at
//                elevation 35 degrees, a grey-brown ground (0.12, 0.1, 0.08) below a sharp
//                horizon: a map whose brightest texels are a few, small and far above 1
//   studio       dark walls (0.02 .. 0.05), three windows of radiance 25 with sharp edges (+Z,
//                -X, +X), a ceiling panel of 60 and a floor of checks: edges a filter blurs
enum class MapContent : uint8_t { Orientation, Sky, Studio };
constexpr int kMapContentCount = 3;
std::string_view contentName(MapContent c);  // "orientation", "sky", "studio"
std::optional<MapContent> contentFromName(std::string_view name);
std::vector<std::string> contentNames();

MapPaint mapContent(MapContent c);

}  // namespace envmap
