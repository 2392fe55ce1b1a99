// `envmap-conform scene`: the seed's scene drawn by each driver in every candidate setup
// (tessellation, per vertex or per fragment, map size, format, filter), each frame judged per
// pixel, and the cheapest setup that meets an error budget, with its frame time.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace envmap::cli {

void addSceneCommand(CLI::App& app);

}  // namespace envmap::cli
