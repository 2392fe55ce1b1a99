// `envmap-conform map {make,check}`: map files, handed whole to envmap-conform-maps, the program
// beside this one (maps_main.cpp), so that only it loads OpenImageIO and the libraries its
// plugins pull in; this program starts in milliseconds and its drivers' processes stay lean.
#pragma once

#include <CLI/CLI.hpp>

namespace envmap::cli {

void addMapCommand(CLI::App& app);

}  // namespace envmap::cli
