// A user's map for the scene: read by envmap-conform-maps (`map dump`) in a child process and
// streamed back (cube_picture.hpp), so that envmap-conform itself never loads OpenImageIO.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "scenes.hpp"

namespace envmap::cli {

// envmap-conform-maps, beside this program.
std::filesystem::path mapsProgram();

struct UserMap {
  SceneMap map;
  std::string format, layout;            // as envmap-conform-maps read it: "exr", "cross-h"
  std::vector<std::string> conversions;  // what was converted, a line each
  double loadSeconds = 0.0;              // reading, converting and streaming
  // What a command prints of it: "<path>: exr cross-h, faces of 256, high dynamic range, read
  // in 0.46 s", then "  converted: ..." a line each.
  std::string describe() const;
};
// The map at `path` (`layout` empty for the file's own, faceSize 0 for the layout's), read in
// two steps so that the caller may start a driver while the other program reads the file:
// start runs it, finish collects the map. The file's problem as InputError (one line naming
// it: exit 2), the program's absence as NotSupported.
struct PendingMap {
  std::string path;
  pid_t pid = -1;
  int out = -1, err = -1;  // its stdout and stderr
  std::chrono::steady_clock::time_point start;
};
PendingMap startUserMap(const std::string& path, const std::string& layout, int faceSize);
UserMap finishUserMap(PendingMap& pending);

}  // namespace envmap::cli
