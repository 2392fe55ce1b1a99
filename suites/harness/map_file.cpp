#include "map_file.hpp"

#include <cmath>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

namespace envmap {
namespace {

namespace fs = std::filesystem;

constexpr std::array<std::string_view, kMapFormatCount> kFormatNames = {"exr", "hdr", "png",
                                                                        "jpeg"};
constexpr std::array<std::string_view, kFaceCount> kFaceFiles = {"px", "nx", "py",
                                                                 "ny", "pz", "nz"};
// OpenImageIO's names for OpenEXR's envmap attribute (its "textureformat").
constexpr std::string_view kExrCubeFormat = "CubeFace Environment";
constexpr std::string_view kLatLongFormat = "LatLong Environment";
constexpr size_t kMaxPicturePixels = size_t(kFaceCount) * kMaxMapFace * kMaxMapFace;

std::string firstLine(std::string s) {
  s = s.substr(0, s.find('\n'));
  return s.empty() ? "no reason given" : s;
}

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw MapFileError(path + ": " + problem);
}

// Standard error shut while a picture is read: the image libraries print their own messages
// there (libpng: "libpng error: ..."), which OpenImageIO also returns, and which the one line of
// MapFileError says.
class QuietStderr {
 public:
  QuietStderr() {
    std::fflush(stderr);
    saved_ = dup(2);
    const int null = open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null >= 0) dup2(null, 2);
    if (null >= 0) close(null);
  }
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) dup2(saved_, 2), close(saved_);
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_ = -1;
};

// One picture as RGBA float rows from the top, with what reading it converted.
struct Picture {
  int width = 0, height = 0;
  int channels = 4;           // read: 1 grey, 2 grey and alpha, 3 RGB, 4 RGBA
  std::vector<float> raw;     // as read, `channels` floats a pixel
  std::string textureFormat;  // OpenEXR's envmap, as OpenImageIO names it
  std::vector<std::string> conversions;
  glm::vec4 at(int x, int y) const {
    const float* v = &raw[(size_t(y) * width + x) * size_t(channels)];
    switch (channels) {
      case 1:
        return {v[0], v[0], v[0], 1.0f};
      case 2:
        return {v[0], v[0], v[0], v[1]};
      case 3:
        return {v[0], v[1], v[2], 1.0f};
    }
    return {v[0], v[1], v[2], v[3]};
  }
};

std::string channelConversion(int channels) {
  switch (channels) {
    case 1:
      return "1 channel read as grey: R = G = B, A = 1";
    case 2:
      return "2 channels read as grey and alpha: R = G = B";
    case 3:
      return "";  // RGB; alpha 1 is what a map without one means
    case 4:
      return "";
  }
  return fmt::format("{} channels: the first 4 read as RGBA, the rest dropped", channels);
}

Picture readPicture(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(path, "no such file");
  if (fs::is_directory(path, ec)) fail(path, "a folder, not a picture");
  QuietStderr quiet;
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path);
  if (!in) fail(path, "not a picture OpenImageIO can read (" + firstLine(OIIO::geterror()) + ")");
  const OIIO::ImageSpec& spec = in->spec();
  Picture p;
  p.width = spec.width, p.height = spec.height;
  if (p.width <= 0 || p.height <= 0) fail(path, "has no pixels");
  if (size_t(p.width) * size_t(p.height) > kMaxPicturePixels)
    fail(path, fmt::format("is {} x {}: more pixels than a map of {}-texel faces holds ({})",
                           p.width, p.height, kMaxMapFace, kMaxPicturePixels));
  if (spec.depth > 1) fail(path, "a volume, not a picture");
  p.textureFormat = spec.get_string_attribute("textureformat");
  const int channels = spec.nchannels;
  if (channels < 1) fail(path, "has no channels");
  const std::string c = channelConversion(channels);
  if (!c.empty()) p.conversions.push_back(c);
  const OIIO::TypeDesc type = spec.format;
  if (type.basetype == OIIO::TypeDesc::DOUBLE)
    p.conversions.push_back("64-bit float rounded to 32-bit float");
  else if (type.basetype != OIIO::TypeDesc::FLOAT && type.basetype != OIIO::TypeDesc::HALF)
    p.conversions.push_back(
        fmt::format("{}-bit {} codes read as code / {} (as stored, not "
                    "linearized)",
                    type.size() * 8, type.is_signed() ? "signed" : "unsigned",
                    (uint64_t(1) << (type.size() * 8 - type.is_signed())) - 1));
  p.channels = std::min(channels, 4);
  p.raw.resize(size_t(p.width) * p.height * p.channels);
  // A reader that fills in what a cut file lacks still says so (JPEG: "Premature end").
  const bool whole = in->read_image(0, 0, 0, p.channels, OIIO::TypeDesc::FLOAT, p.raw.data());
  const std::string error = in->geterror();
  if (!whole || !error.empty()) fail(path, "cannot be read whole (" + firstLine(error) + ")");
  return p;
}

// Bilinear within rows y0 .. y1 of the picture (pixel centres at whole numbers, clamped).
glm::vec4 bilinear(const Picture& p, double x, double y, int y0, int y1) {
  x = std::clamp(x, 0.0, double(p.width - 1));
  y = std::clamp(y, double(y0), double(y1));
  const int xa = int(std::floor(x)), ya = int(std::floor(y));
  const int xb = std::min(xa + 1, p.width - 1), yb = std::min(ya + 1, y1);
  const float fx = float(x - xa), fy = float(y - ya);
  const glm::vec4 top = p.at(xa, ya) * (1.0f - fx) + p.at(xb, ya) * fx;
  const glm::vec4 bottom = p.at(xa, yb) * (1.0f - fx) + p.at(xb, yb) * fx;
  return top * (1.0f - fy) + bottom * fy;
}

void checkFaceSize(const std::string& path, int n) {
  if (n > kMaxMapFace)
    fail(path, fmt::format("faces of {}: more than the {} a map may have", n, kMaxMapFace));
}

std::optional<PictureLayout> layoutOfTextureFormat(std::string_view f) {
  if (f == kExrCubeFormat) return PictureLayout::ExrCube;
  if (f == kLatLongFormat) return PictureLayout::LatLong;
  return std::nullopt;
}

std::string shapeOf(PictureLayout l) {
  switch (l) {
    case PictureLayout::CrossH:
      return "a horizontal cross is 4n x 3n";
    case PictureLayout::CrossV:
      return "a vertical cross is 3n x 4n";
    case PictureLayout::ExrCube:
      return "an OpenEXR cube is n x 6n";
    case PictureLayout::LatLong:
      return "a latitude-longitude map is 2n x n";
    case PictureLayout::Faces:
      break;
  }
  return "a face is square";
}

LoadedMap loadFaces(const std::string& pattern) {
  LoadedMap m;
  m.layout = PictureLayout::Faces;
  for (int f = 0; f < kFaceCount; ++f) {
    const std::string path = facePicturePath(pattern, Face(f));
    const Picture p = readPicture(path);
    if (p.width != p.height)
      fail(path, fmt::format("is {} x {}: {}", p.width, p.height, shapeOf(PictureLayout::Faces)));
    if (f == 0) {
      checkFaceSize(path, p.width);
      m.cube = CubePicture(p.width);
      m.pictureWidth = m.pictureHeight = p.width;
      m.conversions = p.conversions;
    } else if (p.width != m.cube.size) {
      fail(path,
           fmt::format("is {} x {}, and {} is {} x {}: the six faces differ in size", p.width,
                       p.height, facePicturePath(pattern, Face::PosX), m.cube.size, m.cube.size));
    }
    for (int y = 0; y < p.height; ++y)
      for (int x = 0; x < p.width; ++x) m.cube.faces[f][size_t(y) * p.width + x] = p.at(x, y);
  }
  return m;
}

}  // namespace

std::string_view mapFormatName(MapFormat f) {
  return kFormatNames[int(f)];
}

std::optional<MapFormat> mapFormatOf(std::string_view path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return tolower(c); });
  if (ext == ".exr") return MapFormat::Exr;
  if (ext == ".hdr") return MapFormat::Hdr;
  if (ext == ".png") return MapFormat::Png;
  if (ext == ".jpg" || ext == ".jpeg") return MapFormat::Jpeg;
  return std::nullopt;
}

std::string facePicturePath(std::string_view pattern, Face f) {
  std::string p(pattern);
  const size_t at = p.find(kFacePlaceholder);
  if (at != std::string::npos) p.replace(at, kFacePlaceholder.size(), kFaceFiles[int(f)]);
  return p;
}

LoadedMap loadMap(const std::string& path, std::optional<PictureLayout> layout, int faceSize) {
  if (faceSize < 0 || faceSize > kMaxMapFace)
    throw MapFileError(fmt::format("a face size of {}: it must be 1 .. {}", faceSize, kMaxMapFace));
  const bool pattern = path.find(kFacePlaceholder) != std::string::npos;
  if (layout == PictureLayout::Faces && !pattern)
    fail(path, fmt::format("the faces layout reads six files: the path needs {} (px nx py ny "
                           "pz nz)",
                           kFacePlaceholder));
  if (pattern && layout && layout != PictureLayout::Faces)
    fail(path, fmt::format("{} in the path names six faces, not one {} picture", kFacePlaceholder,
                           layoutName(*layout)));
  const std::optional<MapFormat> format = mapFormatOf(path);
  if (!format) fail(path, "not a map file: the suite reads .exr, .hdr, .png, .jpg and .jpeg");
  LoadedMap m;
  if (pattern) {
    m = loadFaces(path);
  } else {
    Picture p = readPicture(path);
    const std::optional<PictureLayout> own = layoutOfTextureFormat(p.textureFormat);
    if (layout && own && *layout != *own)
      fail(path, fmt::format("its envmap attribute says {}, not {}", layoutName(*own),
                             layoutName(*layout)));
    m.layout = layout ? *layout
               : own  ? *own
                      : layoutFromShape(p.width, p.height).value_or(PictureLayout::Faces);
    if (m.layout == PictureLayout::Faces)
      fail(path, fmt::format("is {} x {}: no layout has that shape (a cross is 4:3 or 3:4, an "
                             "OpenEXR cube 1:6, a latitude-longitude map 2:1; six faces are "
                             "named with {})",
                             p.width, p.height, kFacePlaceholder));
    const std::optional<int> n = layoutFaceSize(m.layout, p.width, p.height);
    if (!n) fail(path, fmt::format("is {} x {}: {}", p.width, p.height, shapeOf(m.layout)));
    m.pictureWidth = p.width, m.pictureHeight = p.height;
    m.conversions = std::move(p.conversions);
    if (holdsTexels(m.layout) && faceSize > 0 && faceSize != *n)
      fail(path, fmt::format("a {} holds its faces of {} as they are, not faces of {}",
                             layoutName(m.layout), *n, faceSize));
    const int size = faceSize > 0                         ? faceSize
                     : m.layout == PictureLayout::LatLong ? std::max(1, *n / 2)
                                                          : *n;
    checkFaceSize(path, size);
    m.cube = CubePicture(size);
    for (int f = 0; f < kFaceCount; ++f)
      for (int j = 0; j < size; ++j)
        for (int i = 0; i < size; ++i) {
          const Texel t{Face(f), i, j};
          glm::vec4& to = m.cube.at(t);
          if (holdsTexels(m.layout)) {
            const PicturePixel px = crossPixel(m.layout, t, size);
            to = p.at(px.x, px.y);
            continue;
          }
          const glm::dvec3 d = texelCentreDirection(t, size);
          if (m.layout == PictureLayout::ExrCube) {
            const PicturePoint q = exrCubePoint(d, *n);
            const int face = std::min(int(q.y) / *n, kFaceCount - 1);
            to = bilinear(p, q.x, q.y, face * *n, face * *n + *n - 1);
          } else {
            const PicturePoint q = latLongPoint(d, p.width, p.height);
            to = bilinear(p, q.x, q.y, 0, p.height - 1);
          }
        }
  }
  if (faceSize > 0 && m.layout == PictureLayout::Faces && faceSize != m.cube.size)
    fail(path, fmt::format("faces of {}, not the {} asked for", m.cube.size, faceSize));
  m.format = *format;
  return m;
}

std::vector<std::string> writeMap(const std::string& path, PictureLayout layout, int n,
                                  const MapPaint& colour) {
  const std::optional<MapFormat> format = mapFormatOf(path);
  if (!format) fail(path, "not a map file: the suite writes .exr, .hdr, .png, .jpg and .jpeg");
  if (n < 1 || n > kMaxMapFace)
    fail(path, fmt::format("faces of {}: they must be 1 .. {}", n, kMaxMapFace));
  const bool pattern = path.find(kFacePlaceholder) != std::string::npos;
  if ((layout == PictureLayout::Faces) != pattern)
    fail(path,
         layout == PictureLayout::Faces
             ? fmt::format("the faces layout writes six files: the path needs {}", kFacePlaceholder)
             : fmt::format("{} names six faces, not one {} picture", kFacePlaceholder,
                           layoutName(layout)));
  const PictureSize size = layoutPictureSize(layout, n);
  const int pictures = layout == PictureLayout::Faces ? kFaceCount : 1;
  std::vector<std::pair<std::string, std::string>> written;  // (part file, path)
  const bool codes = *format == MapFormat::Png || *format == MapFormat::Jpeg;
  size_t above = 0, below = 0;  // channels the format cannot hold
  try {
    for (int k = 0; k < pictures; ++k) {
      const std::string to = layout == PictureLayout::Faces ? facePicturePath(path, Face(k)) : path;
      const fs::path target(to);
      const std::string part =
          (target.parent_path() / ("." + target.filename().string() + ".part")).string();
      std::vector<float> rgb(size_t(size.width) * size.height * 3, 0.0f);
      for (int y = 0; y < size.height; ++y)
        for (int x = 0; x < size.width; ++x)
          if (const auto d = pictureDirection(layout, x, y, size.width, size.height, Face(k))) {
            const glm::vec3 c = colour(*d);
            float* v = &rgb[(size_t(y) * size.width + x) * 3];
            v[0] = c.r, v[1] = c.g, v[2] = c.b;
            for (int k = 0; k < 3; ++k) above += codes && v[k] > 1.0f, below += v[k] < 0.0f;
          }
      static constexpr std::array<std::string_view, kMapFormatCount> kWriters = {"openexr", "hdr",
                                                                                 "png", "jpeg"};
      std::unique_ptr<OIIO::ImageOutput> out =
          OIIO::ImageOutput::create(std::string(kWriters[int(*format)]));
      if (!out) fail(to, "OpenImageIO has no writer for it (" + firstLine(OIIO::geterror()) + ")");
      const OIIO::TypeDesc type = *format == MapFormat::Exr   ? OIIO::TypeDesc::HALF
                                  : *format == MapFormat::Hdr ? OIIO::TypeDesc::FLOAT
                                                              : OIIO::TypeDesc::UINT8;
      OIIO::ImageSpec spec(size.width, size.height, 3, type);
      if (*format == MapFormat::Jpeg) {
        spec.attribute("Compression", "jpeg:95");
        spec.attribute("jpeg:subsampling", "4:4:4");
      }
      if (*format == MapFormat::Exr && layout == PictureLayout::ExrCube)
        spec.attribute("textureformat", std::string(kExrCubeFormat));
      if (*format == MapFormat::Exr && layout == PictureLayout::LatLong)
        spec.attribute("textureformat", std::string(kLatLongFormat));
      written.emplace_back(part, to);
      if (!out->open(part, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, rgb.data()) ||
          !out->close())
        fail(to, "cannot be written (" + firstLine(out->geterror()) + ")");
    }
  } catch (...) {
    std::error_code ec;
    for (const auto& w : written) fs::remove(w.first, ec);
    throw;
  }
  for (const auto& [part, to] : written) {
    std::error_code ec;
    fs::rename(part, to, ec);
    if (ec) fail(to, "cannot be put in place (" + ec.message() + ")");
  }
  std::vector<std::string> notes;
  if (above > 0)
    notes.push_back(fmt::format("{} channel values above 1 clipped to 1 ({} holds codes of 0 .. 1)",
                                above, mapFormatName(*format)));
  if (below > 0)
    notes.push_back(fmt::format("{} channel values below 0 clipped to 0 ({} holds none)", below,
                                mapFormatName(*format)));
  return notes;
}

}  // namespace envmap
