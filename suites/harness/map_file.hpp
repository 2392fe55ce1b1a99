// Environment maps in picture files, read and written with OpenImageIO in the layouts of
// picture_layout.hpp: OpenEXR, Radiance HDR, PNG and JPEG.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "cube_picture.hpp"
#include "envmap/cube.hpp"
#include "envmap/picture_layout.hpp"

namespace envmap {

enum class MapFormat : uint8_t { Exr, Hdr, Png, Jpeg };
constexpr int kMapFormatCount = 4;
std::string_view mapFormatName(MapFormat f);  // "exr", "hdr", "png", "jpeg"
// The format a path's extension names (.exr, .hdr, .png, .jpg or .jpeg), or nothing.
std::optional<MapFormat> mapFormatOf(std::string_view path);

// A file that cannot be a map: the message is one line naming the file and the problem.
struct MapFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The largest map read or written: faces of 4096 (6 x 4096^2 texels, 1.5 GiB as RGBA float),
// and pictures of as many pixels.
constexpr int kMaxMapFace = 4096;

// The six pictures of the faces layout: `pattern` with "{face}" replaced by px nx py ny pz nz.
constexpr std::string_view kFacePlaceholder = "{face}";
std::string facePicturePath(std::string_view pattern, Face f);

struct LoadedMap {
  CubePicture cube;
  PictureLayout layout{};
  MapFormat format{};
  int pictureWidth = 0, pictureHeight = 0;  // the (first) picture's size
  // What was converted to put the file's pixels into RGBA float: channels added or dropped,
  // integers read as code / (2^bits - 1), doubles rounded; one line each.
  std::vector<std::string> conversions;
};
// Reads the map at `path` (a pattern with {face} for the faces layout). `layout` nothing: the
// file's own OpenEXR envmap attribute, else {face} in the path, else the picture's shape.
// faceSize 0: the layout's own (for latlong 2n x n, faces of n / 2); exr-cube and latlong are
// resampled bilinearly at each texel centre's direction. MapFileError for anything else.
LoadedMap loadMap(const std::string& path, std::optional<PictureLayout> layout = std::nullopt,
                  int faceSize = 0);

// Writes the map `colour` paints (a function of the direction each pixel shows, not normalized)
// at `path` in `layout`, faces of n (latlong: 2n x n), in the format of path's extension: EXR as
// half float (exr-cube and latlong marked with OpenEXR's envmap attribute), HDR as RGBE, PNG
// and JPEG (quality 95, no chroma subsampling) as 8-bit codes, RGB. Each file is written
// beside its path and renamed into place when whole. MapFileError when it cannot be written.
// Returns what the format could not hold, one line each: channels clipped to 0 .. 1 (PNG,
// JPEG) or below 0 (HDR's RGBE holds none).
using MapPaint = std::function<glm::vec3(const glm::dvec3&)>;
std::vector<std::string> writeMap(const std::string& path, PictureLayout layout, int n,
                                  const MapPaint& colour);

}  // namespace envmap
